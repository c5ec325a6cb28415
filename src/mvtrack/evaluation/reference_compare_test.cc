// CompareWithReference on a scene with a known answer: a carried cup and a resting bowl, a
// reference at 120 Hz with a time offset, markers 10 cm above the centres and dropouts.

#include <cmath>
#include <random>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mvtrack/evaluation/reference_compare.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr double kFps = 30.0;
constexpr double kRate = 120.0;
constexpr double kOffset = 0.37;
constexpr double kDuration = 40.0;
constexpr double kNoise = 0.004;  // tracker noise per axis [m]

// Rests at the counter, carried 2 m along x and 0.5 m along y between 10 and 12.5 s (smooth),
// carried back between 25 and 27 s.
Eigen::Vector3d CupAt(double t) {
  auto smooth = [](double u) { u = std::clamp(u, 0.0, 1.0); return u * u * (3.0 - 2.0 * u); };
  const double s = smooth((t - 10.0) / 2.5) - smooth((t - 25.0) / 2.0);
  return {-1.0 + 2.0 * s, 0.5 * s, 0.75 + 0.25 * std::sin(M_PI * std::clamp(s, 0.0, 1.0))};
}
const Eigen::Vector3d kBowl(0.6, -0.8, 0.74);

struct Scene {
  ReferenceTrajectories reference;
  std::vector<Tracklet> tracklets;
};

Scene MakeScene() {
  Scene s;
  s.reference.source = "synthetic";
  s.reference.format = "motive";
  s.reference.rate_hz = kRate;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (const char* name : {"cup-body", "bowl-body"}) {
    ReferenceBody b{name, "Rigid Body", "", {}, {}};
    bool lost = false;
    for (int k = 0; k / kRate <= kDuration + kOffset; ++k) {
      const double t_ref = k / kRate, t = t_ref - kOffset;
      lost = lost ? uniform(rng) > 1.0 / 30.0 : uniform(rng) < 0.2 / 0.8 / 30.0;  // ~20 % lost, runs of 0.25 s
      b.t_s.push_back(t_ref);
      const Eigen::Vector3d centre = std::string(name) == "cup-body" ? CupAt(std::max(t, 0.0)) : kBowl;
      b.position_in_world.push_back(lost ? Eigen::Vector3d::Constant(NAN) : Eigen::Vector3d(centre + Eigen::Vector3d(0, 0, 0.1)));
    }
    s.reference.bodies.push_back(std::move(b));
  }
  // The cup in two fragments (a gap 18-20 s), the bowl, and a plate 20 cm from the bowl.
  auto tracklet = [&](int id, const std::string& cls, int f0, int f1, const std::function<Eigen::Vector3d(double)>& at) {
    Tracklet t;
    t.id = id;
    t.class_name = cls;
    for (int f = f0; f <= f1; ++f) {
      TrajectoryPoint p;
      p.frame = f;
      p.position_in_world = at(f / kFps) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      p.covariance_m2 = Eigen::Matrix3d::Identity() * kNoise * kNoise;
      t.points.push_back(p);
    }
    return t;
  };
  const int last = static_cast<int>(kDuration * kFps);
  s.tracklets.push_back(tracklet(0, "cup", 0, 18 * 30, CupAt));
  s.tracklets.push_back(tracklet(1, "bowl", 0, last, [](double) { return kBowl; }));
  s.tracklets.push_back(tracklet(2, "plate", 0, last, [](double) { return Eigen::Vector3d(kBowl + Eigen::Vector3d(0.2, 0, 0)); }));
  s.tracklets.push_back(tracklet(3, "cup", 20 * 30, last, CupAt));
  return s;
}

const BodyComparison* Body(const CompareReport& r, const std::string& name) {
  for (const auto& b : r.bodies)
    if (b.body == name) return &b;
  return nullptr;
}

TEST(CompareWithReference, RecoversTimeOffsetMarkerOffsetAndErrors) {
  const Scene s = MakeScene();
  CompareRequest request;
  request.fps = kFps;
  request.measured_final_in_world["bowl-body"] = kBowl + Eigen::Vector3d(0.02, 0.0, 0.0);
  const CompareReport r = CompareWithReference(s.reference, s.tracklets, request, CompareOptions());
  EXPECT_NEAR(r.time_offset_s, kOffset, 0.004);
  EXPECT_GT(r.time_offset_sigma_s, 0.0);
  EXPECT_LT(r.time_offset_sigma_s, 0.02);
  EXPECT_FALSE(r.time_offset_at_window_edge);
  ASSERT_EQ(r.bodies.size(), 2u);
  const BodyComparison* cup = Body(r, "cup-body");
  const BodyComparison* bowl = Body(r, "bowl-body");
  ASSERT_TRUE(cup && bowl);
  EXPECT_EQ(cup->class_name, "cup");
  EXPECT_THAT(cup->tracklet_ids, ::testing::ElementsAre(0, 3));
  EXPECT_EQ(bowl->class_name, "bowl");  // not the plate 20 cm away
  EXPECT_THAT(bowl->tracklet_ids, ::testing::ElementsAre(1));
  for (const BodyComparison* b : {cup, bowl}) {
    EXPECT_LT((b->offset_m - Eigen::Vector3d(0, 0, 0.1)).norm(), 0.002) << b->body;
    EXPECT_GT(b->offset_sigma_m.minCoeff(), 0.0);
    EXPECT_LT(b->offset_sigma_m.maxCoeff(), 0.002);
    // After the offset only the tracker noise is left: RMSE = sqrt(3) * 4 mm.
    EXPECT_NEAR(b->after.rmse_m, std::sqrt(3.0) * kNoise, 0.1 * std::sqrt(3.0) * kNoise) << b->body;
    EXPECT_NEAR(b->before.rmse_m, std::hypot(0.1, b->after.rmse_m), 0.002);
    EXPECT_NEAR(b->before.bias_m.z(), 0.1, 0.002);
    EXPECT_LT(b->after.bias_m.norm(), 0.002);
    EXPECT_NEAR(b->reference_share, 0.8, 0.08) << b->body;
  }
  EXPECT_GT(cup->after_carried.count, 60);
  EXPECT_GT(cup->after_resting.count, 500);
  EXPECT_EQ(bowl->after_carried.count, 0);
  // The cup's tracker gap of 2 s out of ~40 s.
  EXPECT_NEAR(cup->tracker_share, 1.0 - 2.0 / 40.0, 0.01);
  EXPECT_NEAR(bowl->tracker_share, 1.0, 1e-9);
  EXPECT_LT(cup->final_difference_m, 0.02);
  EXPECT_TRUE(bowl->has_measured);
  EXPECT_NEAR(bowl->measured_vs_reference_m, 0.02, 0.003);
  EXPECT_NEAR(bowl->measured_vs_tracker_m, 0.02, 0.012);
  EXPECT_THAT(r.ToText(), ::testing::HasSubstr("time offset t_ref - t_trial: 0.3"));
  std::ostringstream csv, yaml, samples;
  r.WriteCsv(csv);
  r.WriteYaml(yaml);
  r.WriteSamplesCsv(samples);
  const std::string csv_text = csv.str(), samples_text = samples.str();
  EXPECT_EQ(std::count(csv_text.begin(), csv_text.end(), '\n'), 3);
  EXPECT_THAT(yaml.str(), ::testing::HasSubstr("time_offset_s: 0.3"));
  EXPECT_EQ(static_cast<size_t>(std::count(samples_text.begin(), samples_text.end(), '\n')),
            1 + cup->samples.size() + bowl->samples.size());
}

TEST(CompareWithReference, NameMapRestrictsBodiesAndClasses) {
  const Scene s = MakeScene();
  CompareRequest request;
  request.fps = kFps;
  request.body_class["bowl-body"] = "plate";
  CompareReport r = CompareWithReference(s.reference, s.tracklets, request, CompareOptions());
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_EQ(r.bodies[0].class_name, "plate");
  EXPECT_FALSE(std::isfinite(r.time_offset_sigma_s)) << "a resting body says nothing about the clocks";
  EXPECT_THAT(r.ToText(), ::testing::HasSubstr("undetermined, no compared body moved"));
  EXPECT_NEAR(r.bodies[0].offset_m.x(), -0.2, 0.003);  // the plate sits 20 cm further along x
  request.body_class = {{"bowl-body", "fork"}};
  EXPECT_THROW(CompareWithReference(s.reference, s.tracklets, request, CompareOptions()), DataError);
  request.body_class = {{"no-such-body", "cup"}};
  EXPECT_THROW(CompareWithReference(s.reference, s.tracklets, request, CompareOptions()), OptionError);
}

TEST(CompareWithReference, OffsetOutsideTheWindowIsFlagged) {
  const Scene s = MakeScene();
  CompareRequest request;
  request.fps = kFps;
  CompareOptions options;
  options.time_offset_search_s = 0.2;
  const CompareReport r = CompareWithReference(s.reference, s.tracklets, request, options);
  EXPECT_TRUE(r.time_offset_at_window_edge);
  EXPECT_THAT(r.ToText(), ::testing::HasSubstr("WARNING: at the edge of the search window"));
}

}  // namespace
}  // namespace mvtrack
