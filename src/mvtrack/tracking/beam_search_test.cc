// Multi-hypothesis association (tracking.hypotheses.count): a crowd of one class that each camera's
// best assignment alone gets wrong now and then.

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr int kFrames = 120;

// Six cups circling a common centre in two rings (radii 8 and 16 cm, opposite directions) at
// 10 fps: their rays cross in every camera, several times a second.
struct Crowd {
  std::vector<Camera> cameras = test::RingCameras(4);
  SceneConfig config = test::MakeScene({{"cup", false}}, 10.0);
  std::vector<test::SyntheticObject> objects;
  std::vector<CameraDetections> detections;
  Crowd() {
    const Eigen::Vector3d centre(0.8, -0.8, 0.8);
    for (int i = 0; i < 6; ++i) {
      test::SyntheticObject o{"cup", {}};
      const double radius = i % 2 ? 0.16 : 0.08, direction = i % 2 ? -1.0 : 1.0;
      for (int f = 0; f < kFrames; ++f) {
        const double a = 2.0 * 3.14159265358979 * (i / 6.0 + direction * 0.04 * f);
        o.positions.push_back(centre + radius * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
      }
      objects.push_back(o);
    }
    detections = test::ProjectObjects(cameras, objects, kFrames, 4.0, 7);
    // A fifth of the boxes missed, as a detector in a crowd does.
    std::mt19937 rng(3);
    std::bernoulli_distribution missed(0.2);
    for (CameraDetections& camera : detections)
      for (auto& frame : camera.frames) std::erase_if(frame, [&](const Detection&) { return missed(rng); });
  }
};

TrackerOptions CrowdOptions(int hypotheses, double margin) {
  TrackerOptions o;
  o.measurement.sigma_px = 4.0;
  o.measurement.confidence_exponent = 0.0;
  o.measurement.estimate_noise = false;
  o.motion.model = MotionKind::kConstantVelocity;
  o.motion.move_acceleration_noise_m_per_s2 = 1.0;
  o.initiation.ray_distance_m = 0.02;
  o.initiation.min_distance_m = o.initiation.relaxed_distance_m = 0.05;
  o.duplicates.merge_distance_m = 0.03;
  o.hypotheses.count = hypotheses;
  o.hypotheses.margin = margin;
  // Scored with the configured detection probability and clutter, as the figures below were
  // measured (this near-perfect synthetic detector's own keep the cups' identities shorter:
  // docs/results.md, "What each sequence says about itself").
  o.hypotheses.from_sequence = false;
  // Filtered with the configured accelerations, as the figures below were measured (the
  // scene's objects follow smooth paths, not white accelerations).
  o.motion.acceleration_from_sequence = false;
  return o;
}

// Frames in which a tracklet is within 3 cm of its object, summed over the objects, each
// counted for the tracklet that stays with it longest (IDF1's numerator, roughly).
int FramesOnOneIdentity(const Crowd& crowd, const TrackerResult& r) {
  int total = 0;
  for (const test::SyntheticObject& o : crowd.objects) {
    int best = 0;
    for (const Tracklet& t : r.tracklets) {
      int n = 0;
      for (const TrajectoryPoint& p : t.points) n += (p.position_in_world - o.positions[p.frame]).norm() < 0.03;
      best = std::max(best, n);
    }
    total += best;
  }
  return total;
}

TEST(TrackerHypotheses, FindALikelierHistoryThanEachCamerasBestAlone) {
  const Crowd crowd;
  const TrackerResult greedy = TrackObjects(crowd.cameras, crowd.detections, crowd.config, CrowdOptions(1, 8.0));
  EXPECT_EQ(greedy.report.hypothesis_branches, 0);
  const int greedy_frames = FramesOnOneIdentity(crowd, greedy);
  // Too narrow a beam for this crowd (it branches 3 to 4 times a frame per hypothesis) keeps
  // histories that are cheaper for a while; the history of every camera's best assignment is
  // never pruned, so the result is never less likely than it.
  const TrackerResult narrow = TrackObjects(crowd.cameras, crowd.detections, crowd.config, CrowdOptions(4, 8.0));
  EXPECT_LE(narrow.report.hypothesis_cost, narrow.report.greedy_cost);
  // 64 histories find a much likelier one, which keeps the cups' identities more than twice
  // as long.
  const TrackerResult beam = TrackObjects(crowd.cameras, crowd.detections, crowd.config, CrowdOptions(64, 8.0));
  EXPECT_GT(beam.report.hypothesis_branches, 10000);
  EXPECT_EQ(beam.report.greedy_cost, narrow.report.greedy_cost);
  EXPECT_LT(beam.report.hypothesis_cost, beam.report.greedy_cost - 500.0);
  const int beam_frames = FramesOnOneIdentity(crowd, beam);
  EXPECT_GT(beam_frames, 2 * greedy_frames);
  // Deterministic, as the tracker is.
  const TrackerResult again = TrackObjects(crowd.cameras, crowd.detections, crowd.config, CrowdOptions(64, 8.0));
  EXPECT_EQ(again.report.hypothesis_cost, beam.report.hypothesis_cost);
  EXPECT_EQ(FramesOnOneIdentity(crowd, again), beam_frames);
  std::printf("frames on one identity of %d: deciding at once %d, 64 hypotheses %d; cost %.1f -> %.1f\n",
              6 * kFrames, greedy_frames, beam_frames, beam.report.greedy_cost, beam.report.hypothesis_cost);
}

TEST(TrackerHypotheses, DropCopiesOfAHistorySoTheBeamKeepsHistoriesThatDiffer) {
  const Crowd crowd;
  // Eight histories, copies kept: most of the beam is one history with a choice of no
  // consequence made otherwise, and what later frames favour has been pruned.
  TrackerOptions keep_copies = CrowdOptions(8, 8.0);
  keep_copies.hypotheses.merge_chi2 = 0.0;
  const TrackerResult copies = TrackObjects(crowd.cameras, crowd.detections, crowd.config, keep_copies);
  EXPECT_EQ(copies.report.hypotheses_merged, 0);
  // Copies dropped (the default): the same eight find a far likelier history, and the cups
  // keep their identities much longer (measured: cost -25777 -> -28728, frames 273 -> 473).
  const TrackerResult diverse = TrackObjects(crowd.cameras, crowd.detections, crowd.config, CrowdOptions(8, 8.0));
  EXPECT_GT(diverse.report.hypotheses_merged, 100);
  EXPECT_LT(diverse.report.hypothesis_cost, copies.report.hypothesis_cost - 1000.0);
  EXPECT_LE(diverse.report.hypothesis_cost, diverse.report.greedy_cost);
  const int copies_frames = FramesOnOneIdentity(crowd, copies), diverse_frames = FramesOnOneIdentity(crowd, diverse);
  EXPECT_GT(diverse_frames, copies_frames * 3 / 2);
  std::printf("eight hypotheses, %ld dropped as copies: cost %.1f -> %.1f, frames on one identity %d -> %d\n",
              static_cast<long>(diverse.report.hypotheses_merged), copies.report.hypothesis_cost,
              diverse.report.hypothesis_cost, copies_frames, diverse_frames);
}

TEST(TrackerHypotheses, OptionsAreChecked) {
  const auto bad = [](auto set) {
    TrackerOptions o;
    set(o);
    return o;
  };
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.count = 0; }).Check(), OptionError);
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.detection_probability = 1.0; }).Check(), OptionError);
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.occluded_detection_probability = 0.0; }).Check(), OptionError);
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.clutter_per_image = 0.0; }).Check(), OptionError);
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.margin = 0.0; }).Check(), OptionError);
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.new_track_cost = -1.0; }).Check(), OptionError);
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.merge_chi2 = -0.1; }).Check(), OptionError);
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.exclusion_distance_m = -0.4; }).Check(), OptionError);
  EXPECT_THROW(bad([](TrackerOptions& o) { o.hypotheses.exclusion_cost = -1.0; }).Check(), OptionError);
  EXPECT_NO_THROW(bad([](TrackerOptions& o) { o.hypotheses.count = 32; }).Check());
}

}  // namespace
}  // namespace mvtrack
