#include "mvtrack/evaluation/evaluate.h"

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "mvtrack/evaluation/test_scene.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using test::AddTrack;
using test::AddTruth;
using test::At;
using test::Evaluate;
using test::Fixed;

SceneConfig SaltSugarScene() {
  SceneConfig scene;
  scene.fps = 30.0;
  scene.classes = {{"salt", true, Eigen::Vector3d::Constant(0.05)}, {"sugar", true, Eigen::Vector3d::Constant(0.05)}};
  scene.merges = {{{"salt", "sugar"}, "salt/sugar"}};
  return scene;
}

TEST(Evaluate, ClassMergeMatchesTruthToMergedTrack) {
  // Truth "salt" against a track "salt/sugar" at the same place: merged, they match
  // perfectly; without the merge they are different classes and nothing matches
  // (FN = FP = 10 -> MOTA = -1).
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "salt", 0, 9, Fixed(At(0.5)));
  AddTrack(tracks, 3, "salt/sugar", 0, 9, Fixed(At(0.5)));
  const EvaluationReport merged = EvaluateTrajectories(truth, tracks, SaltSugarScene(), EvaluationOptions{});
  EXPECT_DOUBLE_EQ(merged.overall.clear.mota, 1.0);
  EXPECT_DOUBLE_EQ(merged.overall.identity.idf1, 1.0);
  EXPECT_DOUBLE_EQ(merged.overall.hota.hota, 1.0);
  const MetricSet unmerged = Evaluate(truth, tracks).overall;
  EXPECT_NEAR(unmerged.clear.mota, -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(unmerged.identity.idf1, 0.0);
}

TEST(Evaluate, DifferentClassesNeverMatch) {
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 4, Fixed(At(0)));
  AddTrack(tracks, 1, "plate", 0, 4, Fixed(At(0)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.clear.num_matches, 0);
  EXPECT_DOUBLE_EQ(m.hota.hota, 0.0);
}

TEST(Evaluate, PerClassRowsAndOverallSums) {
  // cup: perfect (10 points). plate: the object is missed and a false plate track exists
  // 1 m away: FN 10, FP 10 -> MOTA -1. Overall: FN 10, FP 10 over 20 truth points -> MOTA 0;
  // IDF1 = 2*10/(20+20) = 0.5; HOTA: DetA = 10/30, AssA = 1 -> sqrt(1/3).
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTruth(truth, 2, "plate", 0, 9, Fixed(At(2)));
  AddTrack(tracks, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 2, "plate", 0, 9, Fixed(At(3)));
  const EvaluationReport report = Evaluate(truth, tracks, /*per_class=*/true);
  ASSERT_EQ(report.per_class.size(), 2u);
  EXPECT_EQ(report.per_class[0].class_name, "cup");
  EXPECT_DOUBLE_EQ(report.per_class[0].clear.mota, 1.0);
  EXPECT_EQ(report.per_class[1].class_name, "plate");
  EXPECT_NEAR(report.per_class[1].clear.mota, -1.0, 1e-12);
  EXPECT_NEAR(report.overall.clear.mota, 0.0, 1e-12);
  EXPECT_NEAR(report.overall.identity.idf1, 0.5, 1e-12);
  EXPECT_NEAR(report.overall.hota.hota, std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_TRUE(Evaluate(truth, tracks).per_class.empty());
}

TEST(Evaluate, RestingAndMovingErrorsSeparately) {
  // The object moves 2 cm/frame (0.6 m/s at 30 fps) until frame 9, then rests at x = 0.18.
  // Central differences: frame 9 -> (0.18 - 0.16) * 15 = 0.3 m/s (moving), frame 10 -> 0
  // (resting). The track is 1 cm off while moving (frames 0..9), 2 cm while resting
  // (10..19): RMS moving 1 cm over 10 matches, RMS resting 2 cm over 10; the final error
  // 2 cm <= 5 cm -> within.
  auto truth_x = [](int f) { return 0.02 * std::min(f, 9); };
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 19, [&](int f) { return At(truth_x(f)); });
  AddTrack(tracks, 1, "cup", 0, 19, [&](int f) { return At(truth_x(f), f <= 9 ? 0.01 : 0.02); });
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.positions.num_moving_matches, 10);
  EXPECT_EQ(m.positions.num_resting_matches, 10);
  EXPECT_NEAR(m.positions.rms_moving_cm, 1.0, 1e-9);
  EXPECT_NEAR(m.positions.rms_resting_cm, 2.0, 1e-9);
  EXPECT_EQ(m.positions.num_final_within, 1);
  EXPECT_DOUBLE_EQ(m.positions.final_within_share, 1.0);
}

TEST(Evaluate, FinalPositionUsesTheIdentityTrackAtTheLastTruthFrame) {
  // Object 1's track ends 6 cm away (matched, but beyond 5 cm); object 2's track ends before
  // the object's last frame (no point there); object 3 has no track at all -> 0 of 3 within.
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTruth(truth, 2, "cup", 0, 9, Fixed(At(1)));
  AddTruth(truth, 3, "cup", 0, 9, Fixed(At(2)));
  AddTrack(tracks, 1, "cup", 0, 9, [](int f) { return At(0, f == 9 ? 0.06 : 0.0); });
  AddTrack(tracks, 2, "cup", 0, 8, Fixed(At(1)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.positions.num_objects, 3);
  EXPECT_EQ(m.positions.num_final_within, 0);
}

// Track points whose errors are drawn from their own covariances (an anisotropic one, a
// different one per frame) put 95 % of the truth inside their 95 % ellipsoids and have a
// squared Mahalanobis error of 1 per dimension; the same errors with covariances of half
// the sigmas: P(chi2_3 <= 7.81 / 4) = 0.418 and 4 per dimension. On the ground plane the
// ellipse over x, y (chi2_2), whatever z holds. A point without a covariance (zero) is left out.
TEST(Evaluate, TheTruthFallsInsideTheTracksUncertaintyAsOftenAsItSays) {
  constexpr int kFrames = 20000;
  std::mt19937 rng(7);
  std::normal_distribution<double> unit;
  std::vector<GroundTruthRow> truth;
  AddTruth(truth, 1, "cup", 0, kFrames - 1, Fixed(At(1.0, 2.0, 0.8)));
  Tracklet track{1, "cup", {}};
  Tracklet overconfident{1, "cup", {}};
  for (int f = 0; f < kFrames; ++f) {
    Eigen::Matrix3d l;
    l << 0.02 * (1 + f % 3), 0, 0, 0.01, 0.01, 0, -0.005, 0.004, 0.015;
    const Eigen::Matrix3d covariance = l * l.transpose();
    const Eigen::Vector3d error = l * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    track.points.push_back({f, At(1.0, 2.0, 0.8) + error, covariance, 2});
    overconfident.points.push_back({f, At(1.0, 2.0, 0.8) + error, covariance / 4.0, 2});
  }
  track.points[5].covariance_m2.setZero();
  // Every error matched (the largest sigma is 6 cm): the share is of all points here.
  EvaluationOptions options;
  options.match_threshold_m = 1.0;
  const auto evaluate = [&](const Tracklet& t, const EvaluationOptions& o) {
    return EvaluateTrajectories(truth, {t}, test::SameClass, 30.0, o);
  };
  const PositionErrorMetrics right = evaluate(track, options).overall.positions;
  EXPECT_EQ(right.num_covariance_matches, kFrames - 1);
  EXPECT_NEAR(right.within_95_share, 0.95, 0.005);
  EXPECT_NEAR(right.mahalanobis_sq_per_dim, 1.0, 0.03);
  EXPECT_EQ(right.within_95_share_resting, right.within_95_share);  // the object rests
  EXPECT_TRUE(std::isnan(right.within_95_share_moving));
  const EvaluationReport small = evaluate(overconfident, options);
  EXPECT_NEAR(small.overall.positions.within_95_share, 0.418, 0.01);
  EXPECT_NEAR(small.overall.positions.mahalanobis_sq_per_dim, 4.0, 0.12);
  EvaluationOptions ground = options;
  ground.ground_plane = true;
  const PositionErrorMetrics plane = evaluate(track, ground).overall.positions;
  EXPECT_NEAR(plane.within_95_share, 0.95, 0.005);
  EXPECT_NEAR(plane.mahalanobis_sq_per_dim, 1.0, 0.03);
  // A second object carried across the room (0.3 m/s) with the overconfident points: the split
  // tells the two apart.
  std::vector<GroundTruthRow> two = truth;
  const auto carried = [](int f) { return At(1.0, 4.0 + 0.01 * f, 0.8); };
  AddTruth(two, 2, "cup", 0, kFrames - 1, carried);
  Tracklet carried_track{2, "cup", {}};
  for (int f = 0; f < kFrames; ++f)
    carried_track.points.push_back({f, carried(f) + (overconfident.points[f].position_in_world - At(1.0, 2.0, 0.8)),
                                    overconfident.points[f].covariance_m2, 2});
  const PositionErrorMetrics split =
      EvaluateTrajectories(two, {track, carried_track}, test::SameClass, 30.0, options).overall.positions;
  EXPECT_NEAR(split.within_95_share_resting, 0.95, 0.005);
  EXPECT_NEAR(split.within_95_share_moving, 0.418, 0.01);
  const std::string text = small.ToText();
  EXPECT_NE(text.find("in95%"), std::string::npos) << text;
  EXPECT_NE(text.find(fmt::format("{:.1f}", 100.0 * small.overall.positions.within_95_share)), std::string::npos) << text;
  EXPECT_NE(small.ToJson().find("\"within_95_share\": 0.4"), std::string::npos) << small.ToJson();
}

TEST(Evaluate, OnlyFramesInTheTruthRangeCount) {
  // Track points before frame 5 and after frame 9 are outside the truth's range and ignored.
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 5, 9, Fixed(At(0)));
  AddTrack(tracks, 1, "cup", 0, 20, Fixed(At(0)));
  const EvaluationReport report = Evaluate(truth, tracks);
  EXPECT_EQ(report.first_frame, 5);
  EXPECT_EQ(report.last_frame, 9);
  EXPECT_EQ(report.overall.num_track_points, 5);
  EXPECT_EQ(report.overall.clear.false_positives, 0);
  EXPECT_DOUBLE_EQ(report.overall.clear.mota, 1.0);
}

TEST(Evaluate, TextAndJsonStateTheThreshold) {
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 1, "cup", 0, 9, Fixed(At(0.2)));  // nothing matches: MOTP undefined
  const EvaluationReport report = Evaluate(truth, tracks, true);
  const std::string text = report.ToText();
  EXPECT_NE(text.find("Match threshold 0.15 m"), std::string::npos) << text;
  EXPECT_NE(text.find("MOTA"), std::string::npos);
  EXPECT_NE(text.find("-1.000"), std::string::npos) << text;
  EXPECT_NE(text.find("n/a"), std::string::npos) << text;
  const std::string json = report.ToJson();
  EXPECT_NE(json.find("\"match_threshold_m\": 0.15"), std::string::npos) << json;
  EXPECT_NE(json.find("\"motp_cm\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"mota\": -1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"class\": \"cup\""), std::string::npos) << json;
}

TEST(Evaluate, BadInputIsADataError) {
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  EXPECT_THROW(Evaluate(truth, tracks), DataError);  // empty truth
  AddTruth(truth, 1, "cup", 0, 3, Fixed(At(0)));
  AddTruth(truth, 1, "cup", 3, 3, Fixed(At(0)));
  EXPECT_THROW(Evaluate(truth, tracks), DataError);  // object twice in frame 3
  truth.pop_back();
  AddTrack(tracks, 1, "cup", 2, 3, Fixed(At(0)));
  AddTrack(tracks, 1, "cup", 3, 3, Fixed(At(0)));
  EXPECT_THROW(Evaluate(truth, tracks), DataError);  // frames not increasing
  tracks = {{1, "cup", {}}, {1, "cup", {}}};
  EXPECT_THROW(Evaluate(truth, tracks), DataError);  // id used twice
  EvaluationOptions bad;
  bad.match_threshold_m = 0.0;
  EXPECT_THROW(EvaluateTrajectories(truth, {}, test::SameClass, 30.0, bad), OptionError);
}

}  // namespace
}  // namespace mvtrack
