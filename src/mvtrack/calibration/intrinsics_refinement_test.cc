// Intrinsics refined over simulated TSD trials (random poses around the TSD ones, 1 px clicks)
// starting from perturbed intrinsics: the true values are recovered within the solver's stated
// uncertainty and the RMS drops; too little data is refused with a clear message.

#include "mvtrack/calibration/intrinsics_refinement.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mvtrack/calibration/simulated_rig_test_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using test::SimulateRig;

constexpr double kNoisePx = 1.0;

std::vector<TrialAnnotations> SimulatedTrials(const SceneConfig& truth, int num_trials, int first_seed) {
  std::vector<TrialAnnotations> trials;
  for (int i = 0; i < num_trials; ++i)
    trials.push_back({fmt::format("sim{:02d}", i), SimulateRig(truth, first_seed + i, kNoisePx, 1).annotations});
  return trials;
}

// The TSD intrinsics off by +3 % in f, +0.03 in k1 and −0.03 in k2.
SceneConfig Perturbed(const SceneConfig& truth) {
  SceneConfig scene = truth;
  for (CameraConfig& c : scene.cameras) {
    c.intrinsics.fx *= 1.03;
    c.intrinsics.fy *= 1.03;
    c.intrinsics.k1 += 0.03;
    c.intrinsics.k2 -= 0.03;
  }
  return scene;
}

CalibrationOptions Options() {
  CalibrationOptions options;
  options.annotation_sigma_px = kNoisePx;  // so that the stated standard deviations are the true ones
  return options;
}

TEST(RefineIntrinsics, RecoversPerturbedIntrinsicsWithinTheirUncertainty) {
  const SceneConfig truth = BuiltinTsdConfig().scene;
  const SceneConfig start = Perturbed(truth);
  const IntrinsicsRefinementResult result = RefineIntrinsics(start, SimulatedTrials(truth, 30, 100), Options());
  ASSERT_EQ(result.trials.size(), 30u);
  for (const auto& c : result.cameras) {
    const Intrinsics& t = truth.FindCamera(c.camera)->intrinsics;
    if (!c.refined) {
      std::printf("%-10s held: %s\n", c.camera.c_str(), c.held_reason.c_str());
      EXPECT_FALSE(c.held_reason.empty());
      EXPECT_EQ(c.after.fx, c.before.fx);
      continue;
    }
    ASSERT_TRUE(c.sigma);
    const auto& s = *c.sigma;
    std::printf("%-10s f %.1f -> %.1f ± %.1f (true %.1f)  k1 %.4f -> %.4f ± %.4f (true %.4f)  k2 %.4f -> %.4f ± %.4f "
                "(true %.4f)\n",
                c.camera.c_str(), c.before.fx, c.after.fx, s[0], t.fx, c.before.k1, c.after.k1, s[4], t.k1, c.before.k2,
                c.after.k2, s[5], t.k2);
    EXPECT_LT(std::abs(c.after.fx - t.fx), 3.0 * s[0]) << c.camera;
    EXPECT_DOUBLE_EQ(c.after.fy / c.after.fx, t.fy / t.fx) << c.camera;  // one shared f
    EXPECT_LT(std::abs(c.after.k1 - t.k1), 3.0 * s[4]) << c.camera;
    EXPECT_LT(std::abs(c.after.k2 - t.k2), 3.0 * s[5]) << c.camera;
    EXPECT_EQ(c.after.cx, c.before.cx);  // principal point held unless asked
    // The start was 22 px off in f: a well-determined camera must get much closer than that.
    if (s[0] < 2.0) {
      EXPECT_LT(std::abs(c.after.fx - t.fx), 0.3 * std::abs(c.before.fx - t.fx)) << c.camera;
    }
  }
  // Measured: table-side, table-top, back and front refined (σ_f 1.1–10.8 px); the two cameras
  // looking down on the nearly fronto-parallel table and counter have σ_f ≈ 18 px (2.4 %) and
  // are held. Noise-free clicks recover every refined value to < 0.1 px / 1e-4.
  EXPECT_GE(result.NumRefined(), 4);
  std::printf("RMS %.3f -> %.3f px over %zu trials\n", result.rms_before_px, result.rms_after_px, result.trials.size());
  EXPECT_LT(result.rms_after_px, result.rms_before_px);
  EXPECT_LT(result.rms_after_px, 1.2 * kNoisePx);
  for (const auto& t : result.trials) EXPECT_LE(t.rms_after_px, t.rms_before_px + 1e-9) << t.name;
  // The refined scene carries the new values.
  const SceneConfig refined = result.Apply(start);
  for (const auto& c : result.cameras) EXPECT_EQ(refined.FindCamera(c.camera)->intrinsics.fx, c.after.fx);
}

TEST(RefineIntrinsics, SeparateFocalLengthsAndPrincipalPointGiveStandardDeviationsForEach) {
  const SceneConfig truth = BuiltinTsdConfig().scene;
  CalibrationOptions options = Options();
  options.refine_intrinsics.separate_focal_lengths = true;
  options.refine_intrinsics.refine_principal_point = true;
  options.refine_intrinsics.max_focal_sigma_ratio = 1.0;  // keep every camera to see its sigmas
  options.refine_intrinsics.max_distortion_sigma = 10.0;
  const IntrinsicsRefinementResult result = RefineIntrinsics(truth, SimulatedTrials(truth, 6, 300), options);
  for (const auto& c : result.cameras) {
    if (!c.refined) continue;
    for (int k = 0; k < 6; ++k) EXPECT_GT((*c.sigma)[k], 0.0) << c.camera << " parameter " << k;
  }
}

TEST(RefineIntrinsics, TooFewTrialsIsRefusedClearly) {
  const SceneConfig truth = BuiltinTsdConfig().scene;
  try {
    RefineIntrinsics(Perturbed(truth), SimulatedTrials(truth, 2, 100), Options());
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not observable from these 2 trials"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("refining needs at least 3 trials"));
  }
}

TEST(RefineIntrinsics, BadTrialIsNamed) {
  const SceneConfig truth = BuiltinTsdConfig().scene;
  std::vector<TrialAnnotations> trials = SimulatedTrials(truth, 3, 100);
  trials[1].annotations.cameras[0].camera = "kitchen";
  try {
    RefineIntrinsics(truth, trials, Options());
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("trial sim01"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("kitchen"));
  }
}

}  // namespace
}  // namespace mvtrack
