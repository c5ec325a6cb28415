// The sequence's own estimates: a histogram's quantiles, Wilson's interval, and per camera the
// detection probability and clutter measured on a synthetic scene whose values are known (one
// camera detects the object in 70 % of the frames, another adds 3 false boxes a frame), box
// heights and speeds.

#include "mvtrack/tracking/sequence_statistics.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker.h"

namespace mvtrack {
namespace {

TEST(Histogram, QuantilesInterpolateWithinBins) {
  Histogram h(0.0, 256.0);  // bins of 1
  EXPECT_EQ(h.Quantile(0.5), 0.0);
  for (int v = 0; v < 100; ++v) h.Add(v + 0.5);
  h.Add(std::nan(""));  // not counted
  EXPECT_EQ(h.count(), 100);
  EXPECT_NEAR(h.Quantile(0.5), 50.0, 1e-9);
  EXPECT_NEAR(h.Quantile(0.95), 95.0, 1e-9);
  EXPECT_NEAR(h.Quantile(0.0), 0.0, 1e-9);
  h.Add(1e9);  // beyond the end: the last bin
  EXPECT_GT(h.Quantile(1.0), 255.0);
}

TEST(WilsonInterval, CoversTheProportionAndStaysInZeroOne) {
  double low = 0.0, high = 0.0;
  WilsonInterval(70, 100, &low, &high);
  EXPECT_NEAR(low, 0.604, 0.002);  // the textbook values for 70 of 100
  EXPECT_NEAR(high, 0.781, 0.002);
  WilsonInterval(0, 10, &low, &high);
  EXPECT_EQ(low, 0.0);
  EXPECT_NEAR(high, 0.278, 0.002);
  WilsonInterval(10, 10, &low, &high);
  EXPECT_NEAR(low, 0.722, 0.002);
  EXPECT_NEAR(high, 1.0, 1e-12);
}

// Five cameras around a resting cereal box and a plate carried 0.9 m at 0.3 m/s between two
// rests: camera 1 detects the objects in 70 % of the frames (at random), camera 2 adds 3 false
// boxes a frame in an image corner far from any object. The estimates find those values.
TEST(SequenceStatistics, FindsEachCamerasDetectionProbabilityClutterAndTheSpeed) {
  const auto cameras = test::RingCameras(5);
  constexpr int kFrames = 600;
  std::vector<Eigen::Vector3d> cereal(kFrames, Eigen::Vector3d(0.8, -0.8, 0.8)), plate(kFrames);
  for (int f = 0; f < kFrames; ++f)
    plate[f] = Eigen::Vector3d(-0.5 + 0.3 * std::clamp(f - 200, 0, 90) / 30.0, 0.5, 0.8);
  auto dets = test::ProjectObjects(cameras, {{"cereal", cereal}, {"plate", plate}}, kFrames, 0.5, 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int cereal_id = dets[2].InternClass("cereal");
  for (int f = 0; f < kFrames; ++f) {
    std::erase_if(dets[1].frames[f], [&](const Detection&) { return u(rng) > 0.7; });
    for (int k = 0; k < 3; ++k) {
      Detection d;
      d.class_id = cereal_id;
      d.x_centre_px = 40.0 + 10.0 * k;
      d.y_centre_px = 40.0;
      d.width_px = d.height_px = 30.0;
      d.confidence = 0.9;
      dets[2].frames[f].push_back(d);
    }
  }
  const TrackerResult r =
      TrackObjects(cameras, dets, test::MakeScene({{"cereal", true}, {"plate", true}}), TrackerOptions());
  ASSERT_EQ(r.tracklets.size(), 2u);
  const SequenceEstimates& e = r.report.estimates;
  ASSERT_EQ(e.cameras.size(), 5u);
  for (int c = 0; c < 5; ++c) {
    const CameraEstimates& k = e.cameras[c];
    SCOPED_TRACE(c);
    EXPECT_EQ(k.camera, cameras[c].name());
    EXPECT_GT(k.track_frames_in_view, 1000);  // two objects, established after 1 s
    const double truth = c == 1 ? 0.7 : 1.0;
    EXPECT_NEAR(k.detection_probability, truth, 0.03);
    EXPECT_LE(k.detection_probability_low, k.detection_probability);
    EXPECT_GE(k.detection_probability_high, k.detection_probability);
    if (c == 1) {
      EXPECT_LT(k.detection_probability_high - k.detection_probability_low, 0.06);
    }
    EXPECT_NEAR(k.unexplained_per_frame, c == 2 ? 3.0 : 0.0, 0.05);
  }
  EXPECT_NEAR(e.cameras[2].unexplained_per_frame_sigma, std::sqrt(3.0 * kFrames) / kFrames, 0.01);
  // Moving for 3 s at 0.3 m/s (the IMM's moving model the likelier for most of it).
  EXPECT_GT(e.moving_track_frames, 45);
  EXPECT_NEAR(e.speed_median_m_per_s, 0.3, 0.08);
  EXPECT_EQ(e.box_heights, 0);  // box heights not compared (box_height_log_sigma 0)
  const std::vector<std::string> lines = FormatEstimates(e, 0.9, 1.0, 0.0);
  ASSERT_EQ(lines.size(), 2u + 5u + 2u);
  EXPECT_NE(lines[3].find(cameras[1].name()), std::string::npos) << lines[3];
  EXPECT_NE(lines[3].find("0.7"), std::string::npos) << lines[3];
  EXPECT_NE(lines[7].find("detection_probability 0.9"), std::string::npos) << lines[7];
  EXPECT_NE(lines[8].find("speed while moving"), std::string::npos) << lines[8];
  EXPECT_TRUE(FormatEstimates(SequenceEstimates(), 0.9, 1.0, 0.0).empty());
}

// With box heights compared, the log ratio of boxes 10 % taller than predicted.
TEST(SequenceStatistics, BoxHeightsGiveTheMedianRatioAndARobustSigma) {
  SequenceStatistics s(1, true, 30.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);
  for (int i = 0; i < 20000; ++i) s.AddBoxHeight(110.0 * std::exp(n(rng)), 100.0);
  s.AddBoxHeight(0.0, 100.0);  // unknown heights are left out
  const SequenceEstimates e = s.Estimates({"cam"});
  EXPECT_EQ(e.box_heights, 20000);
  EXPECT_NEAR(std::exp(e.box_height_log_median), 1.10, 0.005);
  EXPECT_NEAR(e.box_height_log_sigma, 0.05, 0.004);
  EXPECT_EQ(e.cameras[0].track_frames_in_view, 0);
  const std::vector<std::string> lines = FormatEstimates(e, 0.9, 1.0, 0.1);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[1].find("box_height_log_sigma 0.1"), std::string::npos) << lines[1];
}

// The hypotheses' detection probability and clutter from the estimates: pooled over cameras,
// clutter shared among the classes, clamped into the valid ranges; nothing set on too little.
TEST(ScoreWithEstimates, PoolsTheCamerasAndKeepsTheConfiguredValuesWithoutData) {
  SequenceEstimates e;
  e.cameras.resize(2);
  e.cameras[0].track_frames_in_view = 300;
  e.cameras[0].track_frames_measured = 240;
  e.cameras[0].working_frames = 100;
  e.cameras[0].unexplained_detections = 500;
  e.cameras[1].track_frames_in_view = 100;
  e.cameras[1].track_frames_measured = 100;
  e.cameras[1].working_frames = 100;
  e.cameras[1].unexplained_detections = 100;
  HypothesesOptions o;
  ASSERT_TRUE(ScoreWithEstimates(e, 2, &o));
  EXPECT_DOUBLE_EQ(o.detection_probability, 340.0 / 400.0);
  EXPECT_DOUBLE_EQ(o.clutter_per_image, 600.0 / 200.0 / 2.0);
  EXPECT_NO_THROW(o.Check());
  // Every track always detected and nothing left over: inside (0, 1) and > 0 still.
  e.cameras[0].track_frames_measured = 300;
  e.cameras[0].unexplained_detections = e.cameras[1].unexplained_detections = 0;
  ASSERT_TRUE(ScoreWithEstimates(e, 1, &o));
  EXPECT_DOUBLE_EQ(o.detection_probability, 0.99);
  EXPECT_DOUBLE_EQ(o.clutter_per_image, 0.01);
  EXPECT_NO_THROW(o.Check());
  // Fewer than 100 track-frames in view: the configured values stay.
  e.cameras[0].track_frames_in_view = e.cameras[0].track_frames_measured = 50;
  e.cameras[1].track_frames_in_view = e.cameras[1].track_frames_measured = 40;
  HypothesesOptions configured;
  EXPECT_FALSE(ScoreWithEstimates(e, 1, &configured));
  EXPECT_EQ(configured.detection_probability, HypothesesOptions().detection_probability);
  EXPECT_EQ(configured.clutter_per_image, HypothesesOptions().clutter_per_image);
}

// With hypotheses the tracker scores its histories with the first pass's estimates (the scene
// of the test above: camera 1 detects 70 %, camera 2 adds 3 false boxes a frame), and says so;
// with from_sequence off, or deciding at once, the configured values.
TEST(ScoreWithEstimates, TheTrackerScoresItsHistoriesWithTheFirstPassEstimates) {
  const auto cameras = test::RingCameras(5);
  constexpr int kFrames = 300;
  auto dets = test::ProjectObjects(cameras, {{"cereal", std::vector<Eigen::Vector3d>(kFrames, {0.8, -0.8, 0.8})}},
                                   kFrames, 0.5, 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int f = 0; f < kFrames; ++f) {
    std::erase_if(dets[1].frames[f], [&](const Detection&) { return u(rng) > 0.7; });
    for (int k = 0; k < 3; ++k) {
      Detection d;
      d.class_id = dets[2].InternClass("cereal");
      d.x_centre_px = 40.0 + 10.0 * k;
      d.y_centre_px = 40.0;
      d.width_px = d.height_px = 30.0;
      d.confidence = 0.9;
      dets[2].frames[f].push_back(d);
    }
  }
  const SceneConfig scene = test::MakeScene({{"cereal", true}});
  TrackerOptions options;
  options.hypotheses.count = 4;
  const TrackerReport r = TrackObjects(cameras, dets, scene, options).report;
  EXPECT_TRUE(r.hypotheses_from_sequence);
  // (4 cameras x 1.0 + 0.7) / 5, with camera 1's silent frames left out of its share.
  EXPECT_NEAR(r.hypotheses_detection_probability, (4.0 + 0.7) / 5.0, 0.02);
  EXPECT_NEAR(r.hypotheses_clutter_per_image, 3.0 / 5.0, 0.05);
  options.hypotheses.from_sequence = false;
  const TrackerReport off = TrackObjects(cameras, dets, scene, options).report;
  EXPECT_FALSE(off.hypotheses_from_sequence);
  EXPECT_EQ(off.hypotheses_detection_probability, options.hypotheses.detection_probability);
  options.hypotheses.from_sequence = true;
  options.hypotheses.count = 1;
  EXPECT_FALSE(TrackObjects(cameras, dets, scene, options).report.hypotheses_from_sequence);
}

}  // namespace
}  // namespace mvtrack
