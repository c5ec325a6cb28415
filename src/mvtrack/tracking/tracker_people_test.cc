// People tracked from their boxes (tracking.measurement.box_from_floor): a CMC-like room, whose four
// cameras hang at its two ends and look along it, and people of different heights walking
// back and forth in file along that axis, where a box's centre alone tells little depth.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr int kFrames = 240;  // a minute at 4 fps
constexpr double kFps = 4.0;

struct Person {
  double height_m = 1.7;
  std::vector<Eigen::Vector3d> centres;  // the body's centre, half its height up
};

// The room's four cameras at its two ends, looking along it at `target`, and its people.
struct PeopleScene {
  std::vector<Camera> cameras;
  SceneConfig config = test::MakeScene({{"person", false}}, kFps);
  std::vector<Person> people;
  std::vector<CameraDetections> detections;
  explicit PeopleScene(const Eigen::Vector3d& target) {
    for (const Eigen::Vector3d& c : {Eigen::Vector3d(0.2, 3.0, 2.2), Eigen::Vector3d(0.2, 1.2, 2.2),
                                     Eigen::Vector3d(7.6, 3.3, 2.2), Eigen::Vector3d(7.6, 0.4, 2.2)})
      cameras.push_back(test::LookAtCamera("cam" + std::to_string(cameras.size()), c, target));
    config.classes[0].size_m = Eigen::Vector3d(0.5, 0.4, 1.7);
  }
};

// Five people 1.5-1.8 m tall walk to and fro along x (2.6-5.2 m) at up to 0.6-1.1 m/s in lanes
// 0.3 m apart, so that in every camera they pass one behind the other many times. Their boxes:
// from the floor to the top of the head, the height scattered by 5 % (a detector's, CMC),
// the centre by 3 % of the height, one box in ten missed.
struct Room : PeopleScene {
  Room() : PeopleScene(Eigen::Vector3d(3.9, 1.7, 0.8)) {
    const double heights[] = {1.5, 1.8, 1.6, 1.75, 1.55};
    const double speeds[] = {0.6, 1.1, 0.8, 0.95, 0.7};
    for (int i = 0; i < 5; ++i) {
      Person p;
      p.height_m = heights[i];
      const double y = 1.1 + 0.3 * i;
      for (int f = 0; f < kFrames; ++f) {
        // To and fro between 2.6 and 5.2 m (turning smoothly), each from their own phase.
        const double x = 3.9 + 1.3 * std::sin(speeds[i] / 1.3 * f / kFps + 1.3 * i);
        p.centres.emplace_back(x, y, 0.5 * p.height_m);
      }
      people.push_back(p);
    }
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::bernoulli_distribution missed(0.1);
    detections.resize(cameras.size());
    for (size_t c = 0; c < cameras.size(); ++c) {
      const int cls = detections[c].InternClass("person");
      detections[c].frames.resize(kFrames);
      for (int f = 0; f < kFrames; ++f) {
        for (const Person& p : people) {
          const Eigen::Vector3d& q = p.centres[f];
          const auto centre = cameras[c].ProjectWorld(q);
          const auto box = PredictFloorBoxHeight(cameras[c], q);
          if (!centre || !box || missed(rng)) continue;
          const double height_px = std::exp(box->log_height_px + 0.05 * noise(rng));
          Detection d;
          d.class_id = cls;
          d.x_centre_px = centre->x() + 0.03 * height_px * noise(rng);
          d.y_centre_px = centre->y() + 0.03 * height_px * noise(rng);
          d.height_px = height_px;
          d.width_px = 0.3 * height_px;
          d.confidence = 0.9;
          if (d.y_centre_px - 0.5 * d.height_px < 0.0 || !cameras[c].InImage(Eigen::Vector2d(d.x_centre_px, d.y_centre_px + 0.5 * d.height_px))) continue;
          detections[c].frames[f].push_back(d);
        }
      }
    }
  }
};

// The people preset's tracking options that matter here, its boxes read by the class height
// (false) or each track's own (true).
TrackerOptions PeopleOptions(bool box_from_floor) {
  TrackerOptions o;
  o.input.min_confidence = 0.3;
  o.measurement.sigma_px = 2.0;
  o.measurement.box_sigma_fraction = 0.08;
  o.measurement.confidence_widens_gate = false;
  o.association.gate_chi2 = 20.0;
  o.measurement.estimate_noise = false;
  o.motion.model = MotionKind::kConstantVelocity;
  o.motion.move_acceleration_noise_m_per_s2 = 0.5;
  o.initiation.position_sigma_m = 0.2;
  o.motion.initial_velocity_sigma_m_per_s = 1.0;
  // With hypotheses: scored with the configured detection probability and clutter, as the
  // figures below were measured.
  o.hypotheses.from_sequence = false;
  // Filtered with the configured accelerations, as the figures below were measured (the
  // scene's objects follow smooth paths, not white accelerations).
  o.motion.acceleration_from_sequence = false;
  o.initiation.ray_distance_m = 0.3;
  o.initiation.max_reprojection_px = 60.0;
  o.initiation.min_distance_m = o.initiation.relaxed_distance_m = 0.5;
  o.duplicates.merge_distance_m = 0.3;
  o.ending.max_single_camera_s = 1.0;
  o.measurement.height_prior_sigma_m = 0.1;
  o.measurement.single_camera_depth = SingleCameraDepth::kHeightPrior;
  o.measurement.box_height_log_sigma = box_from_floor ? 0.1 : 0.2;
  o.measurement.box_from_floor = box_from_floor;
  if (box_from_floor) o.motion.move_vertical_acceleration_noise_m_per_s2 = 0.1;
  return o;
}

struct Score {
  double rms_m = 0.0;           // of the matched points
  int frames_on_one_track = 0;  // per person, the frames of the track matched most often, summed
};

// Each frame, people and track points are matched one to one, nearest pairs first, within
// 0.5 m (lanes are 0.3 m apart: a point near two people goes to one).
Score ScoreAgainstTruth(const std::vector<Person>& people, const TrackerResult& r) {
  struct Point {
    size_t track;
    Eigen::Vector3d position;
  };
  std::vector<std::vector<Point>> by_frame(kFrames);
  for (size_t t = 0; t < r.tracklets.size(); ++t)
    for (const TrajectoryPoint& q : r.tracklets[t].points) by_frame[q.frame].push_back({t, q.position_in_world});
  std::vector<std::vector<int>> frames_on(people.size(), std::vector<int>(r.tracklets.size(), 0));
  double sum2 = 0.0;
  int n = 0;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<std::tuple<double, size_t, size_t>> pairs;
    for (size_t p = 0; p < people.size(); ++p)
      for (size_t k = 0; k < by_frame[f].size(); ++k) {
        const double e = (by_frame[f][k].position - people[p].centres[f]).norm();
        if (e < 0.5) pairs.emplace_back(e, p, k);
      }
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> person_used(people.size(), 0), point_used(by_frame[f].size(), 0);
    for (const auto& [e, p, k] : pairs) {
      if (person_used[p] || point_used[k]) continue;
      person_used[p] = point_used[k] = 1;
      sum2 += e * e;
      ++n;
      ++frames_on[p][by_frame[f][k].track];
    }
  }
  Score score;
  score.rms_m = std::sqrt(sum2 / std::max(1, n));
  for (const std::vector<int>& on : frames_on)
    score.frames_on_one_track += on.empty() ? 0 : *std::max_element(on.begin(), on.end());
  return score;
}

TEST(TrackerPeople, BoxHeightsFromTheFloorFixDepthAndKeepIdentities) {
  const Room room;
  const TrackerResult by_class = TrackObjects(room.cameras, room.detections, room.config, PeopleOptions(false));
  const TrackerResult own = TrackObjects(room.cameras, room.detections, room.config, PeopleOptions(true));
  EXPECT_EQ(by_class.report.box_heights_used, 0);
  EXPECT_GT(own.report.box_heights_used, 5 * kFrames);
  const Score a = ScoreAgainstTruth(room.people, by_class), b = ScoreAgainstTruth(room.people, own);
  std::printf("RMS %.3f -> %.3f m, frames on one track %d -> %d of %d\n", a.rms_m, b.rms_m, a.frames_on_one_track,
              b.frames_on_one_track, 5 * kFrames);
  EXPECT_LT(b.rms_m, 0.8 * a.rms_m);
  EXPECT_GE(b.frames_on_one_track, a.frames_on_one_track);
  EXPECT_GT(b.frames_on_one_track, 0.98 * 5 * kFrames);
  // Each track learns its own person's height: the tallest and the shortest apart.
  double z_tall = 0.0, z_short = 0.0;
  for (const Tracklet& t : own.tracklets)
    for (const TrajectoryPoint& q : t.points) {
      if ((q.position_in_world - room.people[1].centres[q.frame]).norm() < 0.3) z_tall = q.position_in_world.z();
      if ((q.position_in_world - room.people[0].centres[q.frame]).norm() < 0.3) z_short = q.position_in_world.z();
    }
  EXPECT_GT(z_tall - z_short, 0.5 * (0.9 - 0.75));
}

// Six people of one height walk to and fro along x in lanes 0.45 m apart, passing each other
// in every camera; where two boxes overlap (IoU > 0.2) the detector gives one box around both,
// as CMC2's Faster R-CNN often does in a crowd, and a quarter of the boxes are missed. The
// box centres scatter by 6 % of the height (a crowd's sloppier boxes).
struct Passing : PeopleScene {
  Passing() : PeopleScene(Eigen::Vector3d(3.9, 1.9, 0.8)) {
    const int n = 6;
    const double lane = 0.45, centre_noise = 0.06, miss = 0.25, iou = 0.2;
    const double speeds[] = {0.9, 1.1, 0.7, 1.0, 0.8, 1.2};
    for (int i = 0; i < n; ++i) {
      Person p;
      for (int f = 0; f < kFrames; ++f)
        p.centres.emplace_back(3.9 + 1.3 * std::sin(speeds[i] / 1.3 * f / kFps + 1.7 * i),
                               1.9 + lane * (i - 0.5 * (n - 1)), 0.85);
      people.push_back(p);
    }
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::bernoulli_distribution missed(miss);
    detections.resize(cameras.size());
    struct Box {
      double depth, x0, y0, x1, y1;
    };
    for (size_t c = 0; c < cameras.size(); ++c) {
      const int cls = detections[c].InternClass("person");
      detections[c].frames.resize(kFrames);
      for (int f = 0; f < kFrames; ++f) {
        std::vector<Box> boxes;
        for (const Person& p : people) {
          const Eigen::Vector3d& q = p.centres[f];
          const auto centre = cameras[c].ProjectWorld(q);
          const auto box = PredictFloorBoxHeight(cameras[c], q);
          if (!centre || !box) continue;
          const double h = std::exp(box->log_height_px), w = 0.3 * h;
          boxes.push_back({cameras[c].Depth(q), centre->x() - 0.5 * w, centre->y() - 0.5 * h, centre->x() + 0.5 * w,
                           centre->y() + 0.5 * h});
        }
        std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.depth < b.depth; });
        std::vector<Box> seen;
        for (const Box& b : boxes) {
          bool merged = false;
          for (Box& k : seen) {
            const double iw = std::min(k.x1, b.x1) - std::max(k.x0, b.x0);
            const double ih = std::min(k.y1, b.y1) - std::max(k.y0, b.y0);
            const double inter = std::max(0.0, iw) * std::max(0.0, ih);
            const double uni = (k.x1 - k.x0) * (k.y1 - k.y0) + (b.x1 - b.x0) * (b.y1 - b.y0) - inter;
            if (inter > iou * uni) {
              k = {k.depth, std::min(k.x0, b.x0), std::min(k.y0, b.y0), std::max(k.x1, b.x1), std::max(k.y1, b.y1)};
              merged = true;
              break;
            }
          }
          if (!merged) seen.push_back(b);
        }
        for (const Box& b : seen) {
          if (missed(rng)) continue;
          const double h = (b.y1 - b.y0) * std::exp(0.05 * noise(rng));
          Detection d;
          d.class_id = cls;
          d.x_centre_px = 0.5 * (b.x0 + b.x1) + centre_noise * h * noise(rng);
          d.y_centre_px = 0.5 * (b.y0 + b.y1) + centre_noise * h * noise(rng);
          d.height_px = h;
          d.width_px = b.x1 - b.x0;
          d.confidence = 0.9;
          const Eigen::Vector2d bottom(d.x_centre_px, d.y_centre_px + 0.5 * h);
          if (d.y_centre_px - 0.5 * h < 0.0 || !cameras[c].InImage(bottom))
            continue;
          detections[c].frames[f].push_back(d);
        }
      }
    }
  }
};

TEST(TrackerPeople, TwoPeopleCannotStandInOnePlace) {
  const Passing scene;
  TrackerOptions o = PeopleOptions(true);
  o.hypotheses.count = 32;
  o.measurement.cut_box_probability = 0.12;
  const TrackerResult anywhere = TrackObjects(scene.cameras, scene.detections, scene.config, o);
  o.hypotheses.exclusion_distance_m = 0.4;
  const TrackerResult apart = TrackObjects(scene.cameras, scene.detections, scene.config, o);
  const Score a = ScoreAgainstTruth(scene.people, anywhere), b = ScoreAgainstTruth(scene.people, apart);
  std::printf("frames on one track %d -> %d of %d, RMS %.3f -> %.3f m\n", a.frames_on_one_track,
              b.frames_on_one_track, 6 * kFrames, a.rms_m, b.rms_m);
  // Measured: 920 -> 1040 frames, RMS 0.092 m in both.
  EXPECT_GT(b.frames_on_one_track, a.frames_on_one_track + 60);
  EXPECT_LT(b.rms_m, 1.05 * a.rms_m);
}

TEST(TrackerPeople, BoxFromFloorNeedsBoxHeightsAndAppliesToTheCentre) {
  TrackerOptions o = PeopleOptions(true);
  EXPECT_NO_THROW(o.Check());
  o.measurement.box_height_log_sigma = 0.0;
  EXPECT_THROW(o.Check(), OptionError);
  // A track of a box's bottom has no height of its own: there the option is off.
  o.measurement.point = MeasuredPoint::kBottom;
  EXPECT_FALSE(o.measurement.BoxFromFloor());
  EXPECT_NO_THROW(o.Check());
  o = PeopleOptions(true);
  o.motion.move_vertical_acceleration_noise_m_per_s2 = -0.1;
  EXPECT_THROW(o.Check(), OptionError);
}

}  // namespace
}  // namespace mvtrack
