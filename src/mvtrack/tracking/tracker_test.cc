#include "mvtrack/tracking/tracker.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

constexpr int kFrames = 300;

struct Scene {
  std::vector<Camera> cameras = test::RingCameras(5);
  SceneConfig config = test::MakeScene({{"cereal", true}, {"plate", false}, {"cup", false}});
  std::vector<test::SyntheticObject> objects;
  Scene() {
    objects.push_back({"cereal", test::RestMoveRest({0.5, -1.2, 0.8}, {1.0, -0.2, 0.8}, 100, 140, kFrames)});
    objects.push_back({"plate", test::RestMoveRest({0.6, -0.5, 0.75}, {0.6, -0.5, 0.75}, 0, 1, kFrames)});
    objects.push_back({"plate", test::RestMoveRest({1.0, -0.5, 0.75}, {1.0, -0.5, 0.75}, 0, 1, kFrames)});
    objects.push_back({"cup", test::RestMoveRest({0.9, -1.3, 0.8}, {0.9, -1.3, 0.8}, 0, 1, kFrames)});
  }
};

// RMS distance of a tracklet to the nearest object of its class over frames [from, to).
double RmsToObject(const Tracklet& t, const test::SyntheticObject& o, int from, int to) {
  double sum = 0;
  int n = 0;
  for (const TrajectoryPoint& p : t.points) {
    if (p.frame < from || p.frame >= to) continue;
    sum += (p.position_in_world - o.positions[p.frame]).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) : std::numeric_limits<double>::infinity();
}

const test::SyntheticObject& Nearest(const Scene& s, const Tracklet& t) {
  const test::SyntheticObject* best = &s.objects[0];
  double best_d = 1e9;
  for (const auto& o : s.objects) {
    if (o.class_name != t.class_name) continue;
    const double d = (o.positions[t.points.front().frame] - t.points.front().position_in_world).norm();
    if (d < best_d) best_d = d, best = &o;
  }
  return *best;
}

TEST(Tracker, FindsAndFollowsEveryObject) {
  const Scene s;
  const auto dets = test::ProjectObjects(s.cameras, s.objects, kFrames, 1.0, 11);
  const TrackerResult r = TrackObjects(s.cameras, dets, s.config, TrackerOptions());
  ASSERT_EQ(r.tracklets.size(), 4u);
  EXPECT_EQ(r.report.tracklets_per_class.at("plate"), 2);
  EXPECT_EQ(r.report.num_frames, kFrames);
  EXPECT_EQ(r.report.detections.invalid, 0);
  for (const Tracklet& t : r.tracklets) {
    EXPECT_EQ(t.points.front().frame, 0) << t.class_name;
    EXPECT_EQ(t.points.back().frame, kFrames - 1) << t.class_name;
    const auto& o = Nearest(s, t);
    if (t.class_name == "cereal") {
      EXPECT_LT(RmsToObject(t, o, 0, 100), 0.005);
      EXPECT_LT(RmsToObject(t, o, 100, 140), 0.03);
      EXPECT_LT(RmsToObject(t, o, 150, kFrames), 0.005);
    } else {
      EXPECT_LT(RmsToObject(t, o, 0, kFrames), 0.005) << t.class_name;
    }
    // The written covariance is the smoothed one: small, symmetric.
    const Eigen::Matrix3d& cov = t.points[150].covariance_m2;
    EXPECT_LT(cov.trace(), 1e-4);
    EXPECT_LT((cov - cov.transpose()).norm(), 1e-12);
    EXPECT_EQ(t.points[150].num_cameras, 5);
  }
  EXPECT_GE(r.report.detections_used, 0.99 * r.report.detections.total);
}

TEST(Tracker, SameInputGivesIdenticalOutput) {
  const Scene s;
  const auto dets = test::ProjectObjects(s.cameras, s.objects, kFrames, 1.5, 5);
  const TrackerResult a = TrackObjects(s.cameras, dets, s.config, TrackerOptions());
  const TrackerResult b = TrackObjects(s.cameras, dets, s.config, TrackerOptions());
  ASSERT_EQ(a.tracklets.size(), b.tracklets.size());
  for (size_t i = 0; i < a.tracklets.size(); ++i) {
    ASSERT_EQ(a.tracklets[i].points.size(), b.tracklets[i].points.size());
    EXPECT_EQ(a.tracklets[i].class_name, b.tracklets[i].class_name);
    for (size_t k = 0; k < a.tracklets[i].points.size(); ++k) {
      EXPECT_EQ(a.tracklets[i].points[k].position_in_world, b.tracklets[i].points[k].position_in_world);
      EXPECT_EQ(a.tracklets[i].points[k].covariance_m2, b.tracklets[i].points[k].covariance_m2);
    }
  }
}

TEST(Tracker, BadInputIsCountedAndSkipped) {
  Scene s;
  auto dets = test::ProjectObjects(s.cameras, s.objects, kFrames, 1.0, 3);
  const int frisbee = dets[0].InternClass("frisbee");
  for (int f = 0; f < kFrames; f += 10) {
    dets[0].frames[f].push_back({frisbee, 600, 300, 20, 20, 0.9});
    dets[1].frames[f].push_back({0, std::numeric_limits<double>::quiet_NaN(), 300, 20, 20, 0.9});
    dets[2].frames[f].push_back({0, 1e6, -1e6, 20, 20, 0.9});
    dets[3].frames[f].push_back({0, 600, 300, 20, 20, 0.3});
  }
  // A camera without detections, and one placed inside the table that sees garbage.
  s.cameras.push_back(test::LookAtCamera("empty", {3, 2, 2}, {0.8, -0.8, 0.75}));
  dets.emplace_back();
  s.cameras.push_back(test::LookAtCamera("inside", {0.8, -0.8, 0.5}, {0.8, -0.8, 2.0}));
  CameraDetections inside;
  inside.frames.resize(kFrames);
  for (int f = 0; f < kFrames; ++f)
    inside.frames[f].push_back({inside.InternClass("plate"), 640.0 + f % 7, 360.0, 40, 40, 0.95});
  dets.push_back(inside);

  const TrackerResult r = TrackObjects(s.cameras, dets, s.config, TrackerOptions());
  EXPECT_EQ(r.tracklets.size(), 4u);
  EXPECT_EQ(r.report.unknown_classes, std::vector<std::string>{"frisbee"});
  EXPECT_EQ(r.report.detections.unknown_class, kFrames / 10);
  EXPECT_EQ(r.report.detections.invalid, 2 * kFrames / 10);
  EXPECT_EQ(r.report.detections.low_confidence, kFrames / 10);
  EXPECT_EQ(r.report.num_cameras, 7);
}

TEST(Tracker, EmptyInputGivesNoTracklets) {
  const Scene s;
  std::vector<CameraDetections> dets(s.cameras.size());
  const TrackerResult r = TrackObjects(s.cameras, dets, s.config, TrackerOptions());
  EXPECT_TRUE(r.tracklets.empty());
  EXPECT_EQ(r.report.num_frames, 0);
  EXPECT_THROW(TrackObjects(s.cameras, std::vector<CameraDetections>(2), s.config, TrackerOptions()), DataError);
}

TEST(Tracker, ShortAndLostTracksFollowTheOptions) {
  Scene s;
  s.objects.resize(1);
  auto dets = test::ProjectObjects(s.cameras, s.objects, kFrames, 1.0, 9);
  // The object vanishes for 150 frames: its track ends after max_missed_frames and a new one starts.
  for (auto& cam : dets)
    for (int f = 100; f < 250; ++f) cam.frames[f].clear();
  TrackerOptions o;
  // Linked afterwards (link_*: same class, back 5 s later where it was): one tracklet, the
  // gap kept.
  const TrackerResult linked = TrackObjects(s.cameras, dets, s.config, o);
  ASSERT_EQ(linked.tracklets.size(), 1u);
  EXPECT_EQ(linked.report.tracklets_linked, 1);
  EXPECT_EQ(linked.tracklets[0].points.size(), static_cast<size_t>(kFrames - 150));
  o.linking.enabled = false;
  const TrackerResult r = TrackObjects(s.cameras, dets, s.config, o);
  ASSERT_EQ(r.tracklets.size(), 2u);
  EXPECT_EQ(r.tracklets[0].points.back().frame, 99);
  EXPECT_EQ(r.tracklets[1].points.front().frame, 250);
  o.ending.min_measured_s = 2.0;  // the second track has only 50 measured frames (1.7 s)
  EXPECT_EQ(TrackObjects(s.cameras, dets, s.config, o).tracklets.size(), 1u);
}

TEST(Tracker, DefaultBeatsPaperModeOnTheCarriedObject) {
  const Scene s;
  const auto dets = test::ProjectObjects(s.cameras, s.objects, kFrames, 1.0, 13);
  const TrackerOptions paper = WithPreset(TrackerOptions(), "paper");
  const TrackerResult p = TrackObjects(s.cameras, dets, s.config, paper);
  const TrackerResult d = TrackObjects(s.cameras, dets, s.config, TrackerOptions());
  const auto error = [&](const TrackerResult& r, int from, int to) {
    for (const Tracklet& t : r.tracklets)
      if (t.class_name == "cereal") return RmsToObject(t, s.objects[0], from, to);
    return std::numeric_limits<double>::infinity();
  };
  ASSERT_TRUE(std::isfinite(error(p, 0, 100)));
  EXPECT_LT(error(d, 0, 100), error(p, 0, 100));
  EXPECT_LT(error(d, 100, 140), error(p, 100, 140));
}

// Boxes 3 px from their objects where the TSD preset configures 0.91 px (0.35 px at
// confidence 0.9): the tracker finds the noise from its tracks' innovations, and each object
// keeps one tracklet whose resting position is as good as the noise allows.
TEST(Tracker, EstimatesAPixelNoiseLargerThanConfigured) {
  const Scene s;
  const auto dets = test::ProjectObjects(s.cameras, s.objects, kFrames, 3.0, 5);
  TrackerOptions options;
  const TrackerResult r = TrackObjects(s.cameras, dets, s.config, options);
  ASSERT_EQ(r.report.noise.configured_px_to_scale.size(), 1u);
  EXPECT_DOUBLE_EQ(r.report.noise.configured_px_to_scale[0].first, 0.5);  // the level of 0.91 px
  const double configured_px = options.measurement.sigma_px * std::pow(2.0 - 0.9, options.measurement.confidence_exponent);
  const double estimated_px = configured_px * r.report.noise.configured_px_to_scale[0].second;
  EXPECT_NEAR(estimated_px, 3.0, 0.45);
  EXPECT_GT(r.report.noise.samples, 1000);
  ASSERT_EQ(r.tracklets.size(), 4u);
  for (const Tracklet& t : r.tracklets) {
    EXPECT_EQ(t.points.size(), static_cast<size_t>(kFrames)) << t.class_name;
    if (t.class_name == "cereal") continue;
    EXPECT_LT(RmsToObject(t, Nearest(s, t), 30, kFrames), 0.01) << t.class_name;
  }
  options.measurement.estimate_noise = false;
  const TrackerResult fixed = TrackObjects(s.cameras, dets, s.config, options);
  EXPECT_TRUE(fixed.report.noise.configured_px_to_scale.empty());
  EXPECT_EQ(fixed.report.noise.samples, 0);
  // With the configured noise the resting objects' RMS is 1.2 - 1.4 cm (0.8 - 1.0 estimated):
  // boxes believed 3 times too precise move the tracks with every box.
  ASSERT_EQ(fixed.tracklets.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    if (r.tracklets[i].class_name == "cereal") continue;
    EXPECT_LT(RmsToObject(r.tracklets[i], Nearest(s, r.tracklets[i]), 30, kFrames),
              RmsToObject(fixed.tracklets[i], Nearest(s, fixed.tracklets[i]), 30, kFrames));
  }
}

// A track ended by a rule in a frame a camera measured it is not written with the frames it
// only predicted before that frame (a plate's tracklet was written for 8 frames after its last
// update, all num_cameras 0). outside_volume (like uncertain, behind_camera and the duplicate
// merger) ends a track's good part before the frame in which it fires, and that frame may be
// one a camera measured: then last_measurement_frame is that frame, Finish's
// min(keep_until_frame, last_measurement_frame) is keep_until_frame, and every step from the
// last measurement before it up to it is a prediction (num_cameras 0). Here an object rests
// 2 cm inside the volume's end (x = 1.5 m), no camera sees it in frames 100..109 (the track
// coasts), and from frame 110 it is 3 cm outside: frame 110's update puts the track outside and
// ends it (good part to frame 109). The tracklet must end at frame 99, its last measured frame,
// not with ten predictions.
TEST(TrackerFinish, ATrackEndedInAMeasuredFrameEndsAtItsLastMeasurementBefore) {
  constexpr int kHiddenFrom = 100, kSeenAgain = 110;
  const auto cameras = test::RingCameras(5);
  std::vector<Eigen::Vector3d> path(kFrames, Eigen::Vector3d(1.48, -0.8, 0.8));
  for (int f = kSeenAgain; f < kFrames; ++f) path[f] = Eigen::Vector3d(1.53, -0.8, 0.8);
  auto dets = test::ProjectObjects(cameras, {{"cereal", path}}, kFrames, 0.3, 7);
  for (CameraDetections& cam : dets)
    for (int f = kHiddenFrom; f < kSeenAgain; ++f) cam.frames[f].clear();
  TrackerOptions options;
  options.volume.min_m = {-1.0, -2.0, 0.0};
  options.volume.max_m = {1.5, 1.0, 2.0};
  const TrackerResult r =
      TrackObjects(cameras, dets, test::MakeScene({{"cereal", true}, {"plate", false}}), options);
  // The scene did what it is for: the track ended on the volume rule (at frame 110, measured),
  // and no track was born outside the volume afterwards.
  EXPECT_EQ(r.report.tracks_ended_outside_volume, 1);
  ASSERT_EQ(r.tracklets.size(), 1u);
  const Tracklet& t = r.tracklets[0];
  ASSERT_FALSE(t.points.empty());
  EXPECT_EQ(t.points.front().frame, 0);
  // Before the fix: frames 0..109, the last ten with num_cameras 0.
  EXPECT_EQ(t.points.back().frame, kHiddenFrom - 1);
  EXPECT_EQ(t.points.size(), static_cast<size_t>(kHiddenFrom));
  EXPECT_GT(t.points.back().num_cameras, 0);
  for (const TrajectoryPoint& p : t.points) {
    EXPECT_LT(p.frame, kHiddenFrom) << "a prediction after the last measurement";
    EXPECT_EQ(p.num_cameras, 5) << p.frame;
    EXPECT_LT((p.position_in_world - Eigen::Vector3d(1.48, -0.8, 0.8)).norm(), 0.01) << p.frame;
  }
}

}  // namespace
}  // namespace mvtrack
