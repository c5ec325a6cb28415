// Mount calibration on the synthetic trial of mount_calibration_test_util.h: the mount, the
// clock offset and the drift from a nominal mount 20 degrees and 10 cm off, the errors it
// reports, bounded search, determinism.

#include "mvtrack/calibration/mount_calibration.h"

#include <cmath>
#include <numbers>
#include <optional>

#include <gtest/gtest.h>

#include "mvtrack/calibration/mount_calibration_test_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using namespace mvtrack::test;  // NOLINT: the synthetic trial's helpers

TEST(MountCalibrationTest, RecoversMountAndClockOffsetFromNominal20DegAnd10CmOff) {
  const SyntheticTrial trial = MakeTrial({});
  // The nominal really is that far off.
  EXPECT_NEAR((trial.problem.nominal_head_from_cam.translation - trial.true_head_from_cam_start.translation).norm(),
              0.10, 1e-9);
  EXPECT_NEAR(trial.problem.nominal_head_from_cam.rotation.angularDistance(trial.true_head_from_cam_start.rotation) / kDeg,
              20.0, 1e-6);
  MountCalibrationOptions options;
  options.drift_knot_spacing_s = 0.0;  // the truth is constant
  const MountCalibration calibration = TimedCalibrate(trial.problem, options, "constant");
  ASSERT_EQ(calibration.knots.size(), 1u);

  const Rigid3d& estimate = calibration.knots[0].body_from_cam;
  const Rigid3d& truth = trial.true_head_from_cam_start;
  const Eigen::Vector3d translation_error = estimate.translation - truth.translation;
  const double rotation_error_deg = estimate.rotation.angularDistance(truth.rotation) / kDeg;
  const double offset_error_s = calibration.time_offset_s - trial.true_time_offset_s;
  std::cout << "[ mount    ] constant: translation error " << 100.0 * translation_error.norm() << " cm (sigma "
            << 100.0 * calibration.TranslationSigmaAt(0.0) << " cm), rotation error " << rotation_error_deg
            << " deg (sigma " << calibration.RotationSigmaAt(0.0) / kDeg << " deg), offset error "
            << 1000.0 * offset_error_s << " ms (sigma " << 1000.0 * calibration.time_offset_sigma_s << " ms)\n";
  EXPECT_LT(translation_error.norm(), 0.01);
  EXPECT_LT(rotation_error_deg, 0.5);
  EXPECT_LT(std::abs(offset_error_s), 1.0 / 30.0);

  // The truth lies within 3 reported sigmas: translation per axis, rotation, offset.
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(translation_error[a]), 3.0 * calibration.knots[0].translation_sigma_m[a]) << "axis " << a;
  EXPECT_LT(rotation_error_deg * kDeg, 3.0 * calibration.RotationSigmaAt(0.0));
  EXPECT_LT(std::abs(offset_error_s), 3.0 * calibration.time_offset_sigma_s);
  // ... and the sigmas are informative, not inflated to cover anything.
  EXPECT_LT(calibration.TranslationSigmaAt(0.0), 0.005);
  EXPECT_LT(calibration.RotationSigmaAt(0.0), 0.25 * kDeg);
  EXPECT_LT(calibration.time_offset_sigma_s, 0.01);

  // Most real detections are inliers, and their residual matches the noise: 1.5 px detector,
  // 5 mm landmarks (~3 px at 1.2 m), 0.1 degree mocap (~1.3 px) per axis: ~5 px RMS in 2D.
  EXPECT_GT(calibration.num_inliers, 15000);
  EXPECT_GT(calibration.rms_px, 3.0);
  EXPECT_LT(calibration.rms_px, 7.0);
  EXPECT_GT(calibration.num_frames_used, 1000);
  EXPECT_GT(calibration.num_observations, calibration.num_inliers);
}

TEST(MountCalibrationTest, FollowsSlowDriftOfTwoCmAndTwoDegOverThreeMinutes) {
  SyntheticOptions synthetic;
  synthetic.drift = true;
  synthetic.seed = 23;
  const SyntheticTrial trial = MakeTrial(synthetic);
  const MountCalibrationOptions options;  // knots every 20 s
  const MountCalibration calibration = TimedCalibrate(trial.problem, options, "drift");
  ASSERT_EQ(calibration.knots.size(), 10u);

  // The drift is real: a constant mount would be 2 cm and 2 degrees off at one end.
  const MountErrors start_to_end{
      (trial.TrueHeadFromCam(0.0).translation - trial.TrueHeadFromCam(180.0).translation).norm(),
      trial.TrueHeadFromCam(0.0).rotation.angularDistance(trial.TrueHeadFromCam(180.0).rotation) / kDeg};
  EXPECT_NEAR(start_to_end.translation_m, 0.02, 1e-9);
  EXPECT_NEAR(start_to_end.rotation_deg, 2.0, 1e-6);

  double sum2_m = 0.0, sum2_deg = 0.0;
  int count = 0;
  for (double t = 0.0; t <= 180.0; t += 1.0, ++count) {
    const MountErrors e = ErrorsAt(calibration, trial, t);
    sum2_m += e.translation_m * e.translation_m;
    sum2_deg += e.rotation_deg * e.rotation_deg;
  }
  const double rms_m = std::sqrt(sum2_m / count), rms_deg = std::sqrt(sum2_deg / count);
  const double offset_error_s = calibration.time_offset_s - trial.true_time_offset_s;
  std::cout << "[ mount    ] drift: RMS over time " << 100.0 * rms_m << " cm, " << rms_deg << " deg; offset error "
            << 1000.0 * offset_error_s << " ms (sigma " << 1000.0 * calibration.time_offset_sigma_s << " ms)\n";
  EXPECT_LT(rms_m, 0.01);
  EXPECT_LT(rms_deg, 0.5);
  EXPECT_LT(std::abs(offset_error_s), 1.0 / 30.0);
  EXPECT_LT(std::abs(offset_error_s), 3.0 * calibration.time_offset_sigma_s);

  // At every knot the truth lies within 3 reported sigmas (norm of translation, rotation).
  for (const MountKnot& knot : calibration.knots) {
    const MountErrors e = ErrorsAt(calibration, trial, knot.t_s);
    std::cout << "[ mount    ]   knot t " << knot.t_s << " s: " << 100.0 * e.translation_m << " cm (sigma "
              << 100.0 * calibration.TranslationSigmaAt(knot.t_s) << "), " << e.rotation_deg << " deg (sigma "
              << calibration.RotationSigmaAt(knot.t_s) / kDeg << ")\n";
    EXPECT_LT(e.translation_m, 3.0 * calibration.TranslationSigmaAt(knot.t_s)) << "knot at " << knot.t_s << " s";
    EXPECT_LT(e.rotation_deg * kDeg, 3.0 * calibration.RotationSigmaAt(knot.t_s)) << "knot at " << knot.t_s << " s";
  }
}

// Frames whose head pose exists at their own time but not a few milliseconds to one side (the
// ends of short pieces of mocap between dropouts; the one-frame offset grid puts frames exactly
// on samples) must not stall the solve: every step that moves the offset would fail to evaluate.
TEST(MountCalibrationTest, ShortMocapPiecesBetweenDropoutsDoNotStallTheSolve) {
  SyntheticOptions synthetic;
  synthetic.duration_s = 60.0;
  synthetic.short_mocap_pieces = true;
  const SyntheticTrial trial = MakeTrial(synthetic);
  ASSERT_TRUE(trial.world_from_head->At(20.101));  // a piece starts at the sample of t = 20.1 s
  ASSERT_FALSE(trial.world_from_head->At(20.096));
  MountCalibrationOptions options;
  options.drift_knot_spacing_s = 0.0;
  ExpectWithinBars(TimedCalibrate(trial.problem, options, "short mocap pieces"), trial);
}

TEST(MountCalibrationTest, OffsetOutsideTheSearchWindowThrows) {
  SyntheticOptions synthetic;
  synthetic.duration_s = 60.0;
  const SyntheticTrial trial = MakeTrial(synthetic);
  MountCalibrationOptions options;
  options.drift_knot_spacing_s = 0.0;
  options.time_offset_search_s = 0.2;  // the true 0.37 s is outside nominal 0 +- 0.2 s
  try {
    CalibrateMount(trial.problem, options);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the search window"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("time_offset_search_s"), std::string::npos) << e.what();
  }
}

TEST(MountCalibrationTest, NoFrameWithHeadPoseAndLandmarksThrows) {
  SyntheticOptions synthetic;
  synthetic.duration_s = 20.0;
  SyntheticTrial trial = MakeTrial(synthetic);
  MountCalibrationOptions options;
  MountProblem no_landmarks = trial.problem;
  no_landmarks.landmarks.clear();
  EXPECT_THROW(CalibrateMount(no_landmarks, options), DataError);
  // A mocap recording from another time: no frame has a head pose.
  const PoseSeries elsewhere({1000.0, 1001.0}, {Rigid3d(), Rigid3d()}, 2.0);
  MountProblem no_pose = trial.problem;
  no_pose.world_from_head = &elsewhere;
  EXPECT_THROW(CalibrateMount(no_pose, options), DataError);
  // Detections whose classes never match a landmark.
  MountProblem wrong_classes = trial.problem;
  for (MountObservation& o : wrong_classes.observations) o.class_index += 100;
  EXPECT_THROW(CalibrateMount(wrong_classes, options), DataError);
}

TEST(MountCalibrationTest, TooFewInliersThrows) {
  SyntheticOptions synthetic;
  synthetic.duration_s = 20.0;
  SyntheticTrial trial = MakeTrial(synthetic);
  trial.problem.observations.resize(40);  // fewer than min_inliers = 50 detections at all
  try {
    CalibrateMount(trial.problem, MountCalibrationOptions());
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("too few inliers"), std::string::npos) << e.what();
  }
}

// The grid search must not depend on the direction in which the nominal mount is off.
TEST(MountCalibrationTest, RecoversMountFromNominalsOffInManyDirections) {
  SyntheticOptions synthetic;
  synthetic.duration_s = 60.0;
  synthetic.seed = 5;
  SyntheticTrial trial = MakeTrial(synthetic);
  MountCalibrationOptions options;
  options.drift_knot_spacing_s = 0.0;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Rigid3d& truth = trial.true_head_from_cam_start;
  for (int trial_index = 0; trial_index < 6; ++trial_index) {
    const Eigen::Vector3d axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Vector3d shift = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    trial.problem.nominal_head_from_cam =
        Rigid3d(RotationVector(20.0 * kDeg * axis) * truth.rotation, truth.translation + 0.10 * shift);
    trial.problem.nominal_time_offset_s = normal(rng) > 0.0 ? 0.3 : -0.3;  // truth 0.37 s: 0.07 or 0.67 s off
    const MountCalibration calibration = CalibrateMount(trial.problem, options);
    const Rigid3d& estimate = calibration.knots.front().body_from_cam;
    const double translation_error_m = (estimate.translation - truth.translation).norm();
    const double rotation_error_deg = estimate.rotation.angularDistance(truth.rotation) / kDeg;
    const double offset_error_s = calibration.time_offset_s - trial.true_time_offset_s;
    std::cout << "[ mount    ] nominal " << trial_index << ": " << 100.0 * translation_error_m << " cm, "
              << rotation_error_deg << " deg, offset " << 1000.0 * offset_error_s << " ms, " << calibration.seconds
              << " s\n";
    EXPECT_LT(translation_error_m, 0.01) << "nominal " << trial_index;
    EXPECT_LT(rotation_error_deg, 0.5) << "nominal " << trial_index;
    EXPECT_LT(std::abs(offset_error_s), 1.0 / 30.0) << "nominal " << trial_index;
  }
}

TEST(MountCalibrationTest, SameInputSameOutput) {
  SyntheticOptions synthetic;
  synthetic.duration_s = 40.0;
  synthetic.drift = true;
  const SyntheticTrial trial = MakeTrial(synthetic);
  const MountCalibrationOptions options;
  const MountCalibration a = CalibrateMount(trial.problem, options);
  const MountCalibration b = CalibrateMount(trial.problem, options);
  ASSERT_EQ(a.knots.size(), b.knots.size());
  EXPECT_EQ(a.time_offset_s, b.time_offset_s);
  EXPECT_EQ(a.num_inliers, b.num_inliers);
  for (size_t k = 0; k < a.knots.size(); ++k) {
    EXPECT_EQ(a.knots[k].body_from_cam.translation, b.knots[k].body_from_cam.translation);
    EXPECT_EQ(a.knots[k].body_from_cam.rotation.coeffs(), b.knots[k].body_from_cam.rotation.coeffs());
  }
}

TEST(MountCalibrationTest, HeadFromCamAtInterpolatesAndClamps) {
  MountCalibration c;
  MountKnot k0, k1;
  k0.t_s = 10.0;
  k0.body_from_cam = Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.0, 0.0));
  k0.translation_sigma_m = Eigen::Vector3d(0.003, 0.0, 0.004);  // norm 5 mm
  k0.rotation_sigma_rad = Eigen::Vector3d(0.01, 0.0, 0.0);
  k1.t_s = 30.0;
  k1.body_from_cam = Rigid3d(RotationVector(Eigen::Vector3d(0.0, 0.0, 0.2)), Eigen::Vector3d(0.02, 0.0, 0.0));
  k1.translation_sigma_m = Eigen::Vector3d(0.0, 0.015, 0.0);
  k1.rotation_sigma_rad = Eigen::Vector3d(0.0, 0.03, 0.0);
  c.knots = {k0, k1};
  const Rigid3d mid = c.BodyFromCamAt(15.0);  // a quarter of the way
  EXPECT_NEAR(mid.translation.x(), 0.005, 1e-12);
  EXPECT_NEAR(mid.rotation.angularDistance(Eigen::Quaterniond::Identity()), 0.05, 1e-9);
  EXPECT_NEAR(c.TranslationSigmaAt(15.0), 0.75 * 0.005 + 0.25 * 0.015, 1e-12);
  EXPECT_NEAR(c.RotationSigmaAt(15.0), 0.75 * 0.01 + 0.25 * 0.03, 1e-12);
  // Clamped at the ends.
  EXPECT_NEAR(c.BodyFromCamAt(0.0).translation.x(), 0.0, 1e-12);
  EXPECT_NEAR(c.BodyFromCamAt(99.0).translation.x(), 0.02, 1e-12);
  EXPECT_NEAR(c.TranslationSigmaAt(99.0), 0.015, 1e-12);
  // One knot: constant.
  c.knots = {k1};
  EXPECT_NEAR(c.BodyFromCamAt(-5.0).rotation.angularDistance(k1.body_from_cam.rotation), 0.0, 1e-12);
}

TEST(MountCalibrationOptionsTest, CheckRejectsBadValues) {
  EXPECT_NO_THROW(MountCalibrationOptions().Check());
  const auto rejects = [](auto mutate) {
    MountCalibrationOptions o;
    mutate(o);
    EXPECT_THROW(o.Check(), OptionError);
  };
  rejects([](MountCalibrationOptions& o) { o.time_offset_search_s = 0.0; });
  rejects([](MountCalibrationOptions& o) { o.drift_knot_spacing_s = -1.0; });
  rejects([](MountCalibrationOptions& o) { o.drift_rate_m_per_min = 0.0; });
  rejects([](MountCalibrationOptions& o) { o.drift_rate_deg_per_min = -1.0; });
  rejects([](MountCalibrationOptions& o) { o.pixel_sigma_px = 0.0; });
  rejects([](MountCalibrationOptions& o) { o.max_rotation_error_deg = 120.0; });
  rejects([](MountCalibrationOptions& o) { o.max_translation_error_m = std::nan(""); });
  rejects([](MountCalibrationOptions& o) { o.min_confidence = 1.5; });
  rejects([](MountCalibrationOptions& o) { o.search_frames = 3; });
  rejects([](MountCalibrationOptions& o) { o.min_inliers = 2; });
  // And CalibrateMount checks them.
  SyntheticOptions synthetic;
  synthetic.duration_s = 5.0;
  const SyntheticTrial trial = MakeTrial(synthetic);
  MountCalibrationOptions bad;
  bad.pixel_sigma_px = -1.0;
  EXPECT_THROW(CalibrateMount(trial.problem, bad), OptionError);
}

}  // namespace
}  // namespace mvtrack
