// The bar of `mvtrack compare` (issue 17): a simulated 3-minute paper-preset trial, tracked
// with the true camera poses, and a simulated Motive reference for three carried objects
// (120 Hz, Y-up, time offset 0.37 s, markers 0.10 m above the centre, ~20 % dropouts, written
// as a Motive CSV and read back). The comparison must find the time offset within one video
// frame (33 ms), each marker offset within 1 cm, and an RMSE after removing the offset within
// 10 % of the tracker's true RMSE against the simulator's truth on the same frames.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include "mvtrack/evaluation/reference_compare.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/mocap_reference.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

constexpr int kNumBodies = 3;

struct SimulatedSetup {
  RigConfig config;
  SimulatedTrial trial;
  MocapReferenceOptions reference_options;
  ReferenceTrajectories reference;
  std::vector<Tracklet> tracklets;
  double lost_share = 0.0;
};

const SimulatedSetup& GetSetup() {
  static const SimulatedSetup setup = [] {
    SetLogLevel(LogLevel::kWarning);
    SimulatedSetup s;
    s.config = BuiltinTsdConfig();
    SimulationOptions options = ReadSimulationOptions(s.config, "paper");
    options.duration_s = 180.0;
    s.trial = SimulateTrial(s.config, options);
    // Carried objects of unique classes, in carry order.
    for (const Carry& c : s.trial.motion.carries) {
      const std::string& cls = s.trial.scene.objects[static_cast<size_t>(c.object_index)].class_name;
      const ClassConfig* known = nullptr;
      for (const auto& k : s.config.scene.classes) known = k.name == cls ? &k : known;
      if (known && known->unique && static_cast<int>(s.reference_options.objects.size()) < kNumBodies &&
          std::find(s.reference_options.objects.begin(), s.reference_options.objects.end(), cls) ==
              s.reference_options.objects.end())
        s.reference_options.objects.push_back(cls);
    }
    // The bar: 20 % of the samples lost (the carried share adds ~1 % to the random one).
    s.reference_options.random_dropout_share = 0.19;
    // Motive's rigid-body noise is sub-millimetre; 0.2 mm per axis, so that the comparison
    // measures the tracker (1.5-2 mm at rest with the true poses) and not the reference.
    s.reference_options.noise_sigma_m = 0.0002;
    const MotiveTake take = SimulateMocapReference(s.trial, s.reference_options);
    std::stringstream file;
    WriteMotiveCsv(file, take, s.reference_options.frame);
    s.reference = ReadMotiveCsv(file, "simulated.motive.csv", CompareOptions().reference);
    size_t samples = 0, valid = 0;
    for (const auto& b : s.reference.bodies) {
      samples += b.t_s.size();
      valid += static_cast<size_t>(b.NumValid());
    }
    s.lost_share = 1.0 - static_cast<double>(valid) / static_cast<double>(samples);
    std::vector<CameraDetections> detections;
    for (const Camera& cam : s.trial.cameras)
      for (const auto& [name, dets] : s.trial.detections)
        if (name == cam.name()) detections.push_back(dets);
    TrackerOptions tracking;
    s.config.ReadSection("tracking", &tracking);
    s.tracklets = TrackObjects(s.trial.cameras, detections, s.config.scene, tracking).tracklets;
    return s;
  }();
  return setup;
}

int ObjectIndex(const SimulatedTrial& trial, const std::string& id) {
  for (size_t o = 0; o < trial.scene.objects.size(); ++o)
    if (std::to_string(trial.scene.objects[o].id) == id) return static_cast<int>(o);
  return -1;
}

void CheckBars(const CompareReport& report, const SimulatedSetup& s) {
  std::printf("time offset %.4f s ± %.4f s (true %.2f s); reference lost %.1f %%\n", report.time_offset_s,
              report.time_offset_sigma_s, s.reference_options.time_offset_s, 100.0 * s.lost_share);
  EXPECT_NEAR(report.time_offset_s, s.reference_options.time_offset_s, 1.0 / 30.0);
  ASSERT_EQ(report.bodies.size(), static_cast<size_t>(kNumBodies));
  for (const BodyComparison& b : report.bodies) {
    const ReferenceBody* body = s.reference.Find(b.body);
    ASSERT_NE(body, nullptr);
    const int object = ObjectIndex(s.trial, body->id);
    ASSERT_GE(object, 0);
    double true_ss = 0.0;
    int n = 0;
    for (const CompareSample& sample : b.samples) {
      if (!sample.tracker_in_world.allFinite() || !sample.reference_in_world.allFinite()) continue;
      const int frame = static_cast<int>(std::lround(sample.t_s * s.trial.fps));
      true_ss += (sample.tracker_in_world - s.trial.motion.ObjectPosition(frame, object)).squaredNorm();
      ++n;
    }
    ASSERT_GT(n, 1000) << b.body;
    const double true_rmse = std::sqrt(true_ss / n);
    const Eigen::Vector3d offset_error = b.offset_m - Eigen::Vector3d(0.0, 0.0, 0.10);
    std::printf("%-10s offset %+.4f %+.4f %+.4f m (error %.2f mm), RMSE after %.2f cm vs true %.2f cm (%+.1f %%), "
                "carried %d samples, reference %.0f %%, tracker %.0f %%\n",
                b.body.c_str(), b.offset_m.x(), b.offset_m.y(), b.offset_m.z(), 1000.0 * offset_error.norm(),
                100.0 * b.after.rmse_m, 100.0 * true_rmse, 100.0 * (b.after.rmse_m / true_rmse - 1.0),
                b.after_carried.count, 100.0 * b.reference_share, 100.0 * b.tracker_share);
    EXPECT_LT(offset_error.norm(), 0.01) << b.body;
    EXPECT_NEAR(b.after.rmse_m, true_rmse, 0.10 * true_rmse) << b.body;
    EXPECT_GT(b.after_carried.count, 5) << b.body << " was carried";
  }
}

TEST(CompareSimulatedMotive, ReferenceHasTheConfiguredDropouts) {
  const SimulatedSetup& s = GetSetup();
  ASSERT_EQ(s.reference.bodies.size(), static_cast<size_t>(kNumBodies));
  EXPECT_DOUBLE_EQ(s.reference.rate_hz, 120.0);
  EXPECT_GT(s.lost_share, 0.17);
  EXPECT_LT(s.lost_share, 0.25);
}

TEST(CompareSimulatedMotive, NameMapMeetsTheBars) {
  const SimulatedSetup& s = GetSetup();
  CompareRequest request;
  request.fps = s.trial.fps;
  for (const auto& b : s.reference.bodies) request.body_class[b.name] = s.config.scene.MergedClassName(b.name);
  CheckBars(CompareWithReference(s.reference, s.tracklets, request, CompareOptions()), s);
}

TEST(CompareSimulatedMotive, AutomaticMatchingMeetsTheBars) {
  const SimulatedSetup& s = GetSetup();
  CompareRequest request;
  request.fps = s.trial.fps;
  const CompareReport report = CompareWithReference(s.reference, s.tracklets, request, CompareOptions());
  for (const auto& b : report.bodies) EXPECT_EQ(b.class_name, s.config.scene.MergedClassName(b.body));
  CheckBars(report, s);
}

}  // namespace
}  // namespace mvtrack
