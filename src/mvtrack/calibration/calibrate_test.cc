// Calibration on simulated rigs: random poses around the TSD ones, the TSD landmarks, 1 px
// click noise, 0–2 points dropped per camera; recovered poses checked against the truth.

#include "mvtrack/calibration/calibrate.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "mvtrack/camera/camera.h"
#include "mvtrack/calibration/simulated_rig_test_util.h"

namespace mvtrack {
namespace {

using test::SimulatedRig;
using test::SimulateRig;

TEST(CalibrateSimulated, RecoversPosesOverManySeeds) {
  const SceneConfig scene = BuiltinTsdConfig().scene;
  CalibrationOptions options;
  options.compare_starts = false;
  options.compute_covariance = false;
  std::vector<double> centre_errors_m, angle_errors_deg;
  int solved = 0, total = 0;
  for (int seed = 0; seed < 100; ++seed) {
    const SimulatedRig rig = SimulateRig(scene, seed, /*noise_px=*/1.0, /*max_dropped=*/2);
    const CalibrationResult result = CalibrateTrial(scene, rig.annotations, options);
    for (size_t i = 0; i < scene.cameras.size(); ++i) {
      const CameraCalibration* c = result.Find(scene.cameras[i].name);
      ASSERT_NE(c, nullptr);
      // A camera that sees fewer than 4 points after the drops must be left out, every other solved.
      const bool eligible = rig.annotations.cameras[i].NumAnnotated() >= options.min_points_per_camera;
      total += eligible;
      EXPECT_EQ(c->solved, eligible) << "seed " << seed << " camera " << c->camera;
      if (!c->solved) continue;
      ++solved;
      centre_errors_m.push_back((c->world_from_cam.translation - rig.world_from_cam[i].translation).norm());
      angle_errors_deg.push_back(c->world_from_cam.rotation.angularDistance(rig.world_from_cam[i].rotation) * 180 / M_PI);
    }
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  std::sort(centre_errors_m.begin(), centre_errors_m.end());
  std::sort(angle_errors_deg.begin(), angle_errors_deg.end());
  RecordProperty("median_centre_error_m", std::to_string(median(centre_errors_m)));
  RecordProperty("median_angle_error_deg", std::to_string(median(angle_errors_deg)));
  std::printf("solved %d/%d cameras; median centre error %.4f m, median angle error %.4f deg; "
              "95th pct %.4f m, %.4f deg\n",
              solved, total, median(centre_errors_m), median(angle_errors_deg),
              centre_errors_m[centre_errors_m.size() * 95 / 100], angle_errors_deg[angle_errors_deg.size() * 95 / 100]);
  EXPECT_EQ(solved, total);
  // Measured: 1.78 cm and 0.291 deg. The bar (1 cm, 0.2 deg) is below what 1 px noise
  // on 4-9 points allows: the Cramér-Rao bound's medians are 1.92 cm and 0.298 deg and the
  // solver sits on them (calibrate_bound_test.cc). Bars: the bound's medians + 15 %.
  EXPECT_LT(median(centre_errors_m), 0.022);
  EXPECT_LT(median(angle_errors_deg), 0.35);
}

// A moving camera (cameras[].moving) is posed per frame from its mount: its clicks, whether
// per frame or not, never make it a stationary camera here, and no warning says it lacks points.
TEST(CalibrateSimulated, AMovingCameraIsLeftOutWithItsReason) {
  SceneConfig scene = BuiltinTsdConfig().scene;
  const SimulatedRig rig = SimulateRig(scene, 3, /*noise_px=*/1.0, /*max_dropped=*/0);
  scene.cameras.back().moving = MovingCameraOptions{};
  const CalibrationResult result = CalibrateTrial(scene, rig.annotations, CalibrationOptions{});
  const CameraCalibration& moving = result.cameras.back();
  EXPECT_FALSE(moving.solved);
  EXPECT_NE(moving.left_out_reason.find("it moves"), std::string::npos) << moving.left_out_reason;
  for (const std::string& w : result.warnings) EXPECT_EQ(w.find(moving.camera), std::string::npos) << w;
  for (size_t i = 0; i + 1 < result.cameras.size(); ++i) EXPECT_TRUE(result.cameras[i].solved) << i;
}

}  // namespace
}  // namespace mvtrack
