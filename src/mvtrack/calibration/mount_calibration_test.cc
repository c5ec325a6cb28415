// Mount calibration on a synthetic 3-minute trial: objects resting on a table (several
// instances per class, some carried away or moved), a head walking around it with natural head
// motion (glances at ~55 deg/s, nodding), 120 Hz mocap with noise and dropouts, a PoV camera
// mounted 8 cm in front of and 6 cm above the head origin looking 20 degrees down, detections
// with noise, misses, false positives and wrong classes. The nominal mount is 20 degrees and
// 10 cm off; the clock offset 0.37 s.

#include "mvtrack/calibration/mount_calibration.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond RotationVector(const Eigen::Vector3d& v_rad) {
  const double angle = v_rad.norm();
  if (angle < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v_rad / angle));
}

struct SyntheticOptions {
  double duration_s = 180.0;
  double fps = 30.0;
  double true_time_offset_s = 0.37;
  bool drift = false;  // 2 cm and 2 degrees over the trial, smooth
  double mocap_rotation_sigma_deg = 0.1;
  double mocap_position_sigma_m = 0.0003;
  unsigned seed = 11;
  // A stretch [20, 25) s where only 5 of every 12 mocap samples survive: 33 ms of pose, then a
  // 67 ms dropout (longer than PoseSeries bridges).
  bool short_mocap_pieces = false;
};

struct SyntheticTrial {
  std::unique_ptr<PoseSeries> world_from_head;
  MountProblem problem;
  double true_time_offset_s = 0.0;
  Rigid3d true_head_from_cam_start;
  Eigen::Vector3d drift_translation_m = Eigen::Vector3d::Zero();  // total over the trial
  Eigen::Vector3d drift_rotation_rad = Eigen::Vector3d::Zero();
  double duration_s = 0.0;

  // The true mount at trial time t: a smooth (cosine) ramp of the drift.
  Rigid3d TrueHeadFromCam(double t_trial_s) const {
    const double s = 0.5 - 0.5 * std::cos(std::numbers::pi * std::clamp(t_trial_s / duration_s, 0.0, 1.0));
    return Rigid3d(RotationVector(s * drift_rotation_rad) * true_head_from_cam_start.rotation,
                   true_head_from_cam_start.translation + s * drift_translation_m);
  }
};

// The head's true pose at physical (= mocap) time t: walking around the table, looking at a
// wandering point on it, with glances to the side, nodding and a little roll. Head frame:
// x forward, y left, z up.
Rigid3d TrueWorldFromHead(double t) {
  const double two_pi = 2.0 * std::numbers::pi;
  const double phi = two_pi * t / 70.0 + 0.6 * std::sin(two_pi * t / 29.0);
  const Eigen::Vector3d position(1.35 * std::cos(phi), 1.0 * std::sin(phi), 1.6 + 0.015 * std::sin(two_pi * t / 0.55));
  const Eigen::Vector3d target(0.45 * std::sin(two_pi * t / 17.0), 0.25 * std::sin(two_pi * t / 11.0 + 1.0), 0.73);
  const Eigen::Vector3d d = (target - position).normalized();
  double yaw = std::atan2(d.y(), d.x());
  // Glances every 15 s, alternating sides: 35 degrees in 1 s (peak ~55 deg/s), 1 s hold, 1 s back.
  const double since = std::fmod(t + 100.0 * 15.0 - 8.0, 15.0);
  const double side = (static_cast<long>(std::floor((t - 8.0) / 15.0)) % 2 == 0) ? 1.0 : -1.0;
  double glance = 0.0;
  if (since < 1.0)
    glance = 0.5 - 0.5 * std::cos(std::numbers::pi * since);
  else if (since < 2.0)
    glance = 1.0;
  else if (since < 3.0)
    glance = 0.5 + 0.5 * std::cos(std::numbers::pi * (since - 2.0));
  yaw += side * 35.0 * kDeg * glance;
  const double pitch_down = std::asin(-d.z()) + 8.0 * kDeg * std::sin(two_pi * t / 3.7) +
                            3.0 * kDeg * std::sin(two_pi * t / 1.3) - 20.0 * kDeg;  // the camera adds 20 deg down
  const double roll = 4.0 * kDeg * std::sin(two_pi * t / 9.0);
  const Eigen::Quaterniond rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) *
                                      Eigen::AngleAxisd(pitch_down, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return Rigid3d(rotation, position);
}

SyntheticTrial MakeTrial(const SyntheticOptions& o) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SyntheticTrial trial;
  trial.duration_s = o.duration_s;
  trial.true_time_offset_s = o.true_time_offset_s;

  // The camera: x right = -head y, z forward = head x tilted 20 degrees down, plus a little roll.
  const double tilt = 20.0 * kDeg;
  Eigen::Matrix3d head_from_cam_rotation;
  head_from_cam_rotation.col(0) = Eigen::Vector3d(0.0, -1.0, 0.0);
  head_from_cam_rotation.col(1) = Eigen::Vector3d(-std::sin(tilt), 0.0, -std::cos(tilt));
  head_from_cam_rotation.col(2) = Eigen::Vector3d(std::cos(tilt), 0.0, -std::sin(tilt));
  trial.true_head_from_cam_start =
      Rigid3d(RotationVector(Eigen::Vector3d(0.0, 0.0, 3.0 * kDeg)) * Eigen::Quaterniond(head_from_cam_rotation),
              Eigen::Vector3d(0.08, 0.01, 0.06));
  if (o.drift) {
    trial.drift_translation_m = 0.02 * Eigen::Vector3d(1.0, -1.0, 0.7).normalized();
    trial.drift_rotation_rad = 2.0 * kDeg * Eigen::Vector3d(0.3, 1.0, -0.5).normalized();
  }

  // Mocap at 120 Hz: 0.3 mm and 0.1 degree noise, a few dropouts.
  std::vector<double> mocap_t;
  std::vector<std::optional<Rigid3d>> mocap_pose;
  const double dropouts[][2] = {{30.0, 30.4}, {77.0, 78.2}, {120.5, 120.7}, {150.0, 151.0}};
  for (double t = -1.5; t < o.duration_s + 2.5; t += 1.0 / 120.0) {
    mocap_t.push_back(t);
    bool dropped = false;
    for (const auto& d : dropouts) dropped = dropped || (t >= d[0] && t <= d[1]);
    if (o.short_mocap_pieces && t >= 20.0 && t < 25.0 && (mocap_t.size() - 1) % 12 > 4) dropped = true;
    if (dropped) {
      mocap_pose.push_back(std::nullopt);
      continue;
    }
    const Rigid3d truth = TrueWorldFromHead(t);
    const Eigen::Vector3d rotation_noise = o.mocap_rotation_sigma_deg * kDeg * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d position_noise = o.mocap_position_sigma_m * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    mocap_pose.push_back(Rigid3d(RotationVector(rotation_noise) * truth.rotation, truth.translation + position_noise));
  }
  trial.world_from_head = std::make_unique<PoseSeries>(mocap_t, mocap_pose, 0.05);

  // 18 objects of 6 classes (4, 4, 3, 3, 2, 2 instances) on a 1.6 x 0.9 m table at z = 0.73.
  struct Object {
    int class_index;
    Eigen::Vector3d position;
    double gone_from_s = 1e9;   // carried away
    double moved_at_s = 1e9;    // carried for 3 s, then put down at `moved_to`
    Eigen::Vector3d moved_to = Eigen::Vector3d::Zero();
  };
  std::vector<Object> objects;
  const int counts[] = {4, 4, 3, 3, 2, 2};
  const auto random_spot = [&](const std::vector<Object>& others) {
    for (;;) {
      const Eigen::Vector3d p(-0.7 + 1.4 * uniform(rng), -0.38 + 0.76 * uniform(rng), 0.73 + 0.02 + 0.05 * uniform(rng));
      bool free = true;
      for (const Object& other : others) free = free && (other.position - p).head<2>().norm() > 0.15;
      if (free) return p;
    }
  };
  for (int c = 0; c < 6; ++c)
    for (int i = 0; i < counts[c]; ++i) objects.push_back({c, random_spot(objects)});
  objects[0].gone_from_s = 50.0;
  objects[5].gone_from_s = 95.0;
  objects[9].gone_from_s = 130.0;
  objects[12].moved_at_s = 70.0;
  objects[12].moved_to = random_spot(objects);

  MountProblem& problem = trial.problem;
  problem.intrinsics = Intrinsics::Tsd();
  problem.fps = o.fps;
  problem.world_from_head = trial.world_from_head.get();
  problem.num_frames = static_cast<int>(std::lround(o.duration_s * o.fps));
  problem.nominal_time_offset_s = 0.0;
  // The nominal mount: 20 degrees and 10 cm off.
  problem.nominal_head_from_cam =
      Rigid3d(RotationVector(20.0 * kDeg * Eigen::Vector3d(1.0, -2.0, 1.5).normalized()) *
                  trial.true_head_from_cam_start.rotation,
              trial.true_head_from_cam_start.translation + 0.10 * Eigen::Vector3d(-1.0, 1.0, 0.5).normalized());

  const double landmark_sigma_m = 0.005;
  const std::array<double, Intrinsics::kNumParams> params = problem.intrinsics.Params();
  const double max_r2 = problem.intrinsics.MaxRadiusSquared();
  for (int f = 0; f < problem.num_frames; ++f) {
    const double t_trial = f / o.fps;
    const Rigid3d cam_from_world =
        (TrueWorldFromHead(t_trial + o.true_time_offset_s) * trial.TrueHeadFromCam(t_trial)).Inverse();
    for (size_t id = 0; id < objects.size(); ++id) {
      const Object& object = objects[id];
      if (t_trial >= object.gone_from_s) continue;
      if (t_trial >= object.moved_at_s && t_trial < object.moved_at_s + 3.0) continue;
      const Eigen::Vector3d position = t_trial >= object.moved_at_s ? object.moved_to : object.position;
      MountLandmark landmark;
      landmark.frame = f;
      landmark.class_index = object.class_index;
      landmark.object_id = static_cast<int>(id);
      landmark.position_in_world =
          position + landmark_sigma_m * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      landmark.covariance_m2 = landmark_sigma_m * landmark_sigma_m * Eigen::Matrix3d::Identity();
      problem.landmarks.push_back(landmark);

      const Eigen::Vector3d point_in_cam = cam_from_world * position;
      Eigen::Vector2d pixel;
      if (!ImgFromCam(params.data(), point_in_cam.data(), pixel.data(), max_r2)) continue;
      if (!problem.intrinsics.InImage(pixel.x(), pixel.y())) continue;
      if (uniform(rng) < 0.10) continue;  // missed
      MountObservation observation;
      observation.frame = f;
      observation.class_index = uniform(rng) < 0.03 ? static_cast<int>(6 * uniform(rng)) : object.class_index;
      observation.pixel = pixel + 1.5 * Eigen::Vector2d(normal(rng), normal(rng));
      observation.confidence = 0.5 + 0.5 * uniform(rng);
      problem.observations.push_back(observation);
    }
    if (uniform(rng) < 0.3) {  // a false positive anywhere
      MountObservation observation;
      observation.frame = f;
      observation.class_index = static_cast<int>(6 * uniform(rng));
      observation.pixel = Eigen::Vector2d(1280.0 * uniform(rng), 720.0 * uniform(rng));
      observation.confidence = 0.3 + 0.6 * uniform(rng);
      problem.observations.push_back(observation);
    }
  }
  return trial;
}

struct MountErrors {
  double translation_m = 0.0;
  double rotation_deg = 0.0;
};

MountErrors ErrorsAt(const MountCalibration& calibration, const SyntheticTrial& trial, double t_s) {
  const Rigid3d estimate = calibration.BodyFromCamAt(t_s);
  const Rigid3d truth = trial.TrueHeadFromCam(t_s);
  return {(estimate.translation - truth.translation).norm(), estimate.rotation.angularDistance(truth.rotation) / kDeg};
}

// The bars at the trial's start: within 1 cm, 0.5 degrees and one video frame.
void ExpectWithinBars(const MountCalibration& calibration, const SyntheticTrial& trial) {
  const MountErrors e = ErrorsAt(calibration, trial, 0.0);
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_deg, 0.5);
  EXPECT_LT(std::abs(calibration.time_offset_s - trial.true_time_offset_s), 1.0 / 30.0);
}

MountCalibration TimedCalibrate(const MountProblem& problem, const MountCalibrationOptions& options,
                                const std::string& label) {
  const auto start = std::chrono::steady_clock::now();
  const MountCalibration calibration = CalibrateMount(problem, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ mount    ] " << label << ": CalibrateMount took " << seconds << " s (" << problem.observations.size()
            << " detections, " << problem.landmarks.size() << " landmarks, " << calibration.num_inliers
            << " inliers, rms " << calibration.rms_px << " px)\n";
  for (const std::string& note : calibration.notes) std::cout << "[ mount    ]   " << note << "\n";
  ::testing::Test::RecordProperty(label + "_seconds", std::to_string(seconds));
  // Timing is the benchmark's business (docs/results.md: 0.6-4.5 s for 3-minute trials): not asserted here,
  // where a sanitizer build runs it several times slower.
  return calibration;
}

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

// A person's clicks of the table's corners and edge midpoints (1.6 x 0.9 m at z = 0.73) in the
// frames nearest `times_s`, with 1 px noise; points outside the image are not clicked.
void AddClicks(SyntheticTrial* trial, const std::vector<double>& times_s, double fps, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Intrinsics& intrinsics = trial->problem.intrinsics;
  const std::array<double, Intrinsics::kNumParams> params = intrinsics.Params();
  for (const double t : times_s) {
    const int frame = static_cast<int>(std::lround(t * fps));
    const double t_trial = frame / fps;
    const Rigid3d cam_from_world =
        (TrueWorldFromHead(t_trial + trial->true_time_offset_s) * trial->TrueHeadFromCam(t_trial)).Inverse();
    for (const double x : {-0.8, 0.0, 0.8})
      for (const double y : {-0.45, 0.0, 0.45}) {
        if (x == 0.0 && y == 0.0) continue;
        const Eigen::Vector3d point(x, y, 0.73);
        const Eigen::Vector3d point_in_cam = cam_from_world * point;
        Eigen::Vector2d pixel;
        if (!ImgFromCam(params.data(), point_in_cam.data(), pixel.data(), intrinsics.MaxRadiusSquared())) continue;
        if (!intrinsics.InImage(pixel.x(), pixel.y())) continue;
        trial->problem.clicks.push_back(
            {frame, point, pixel + Eigen::Vector2d(normal(rng), normal(rng)), fmt::format("table.{}_{}", x, y)});
      }
  }
}

TEST(MountCalibrationTest, ClickedFramesAloneGiveTheMountAndTheOffset) {
  SyntheticOptions synthetic;
  synthetic.seed = 5;
  SyntheticTrial trial = MakeTrial(synthetic);
  AddClicks(&trial, {20.0, 55.0, 90.0, 125.0, 160.0}, synthetic.fps, 3);
  ASSERT_GE(trial.problem.clicks.size(), 25u);
  MountCalibrationOptions options;
  options.use_detections = false;
  options.drift_knot_spacing_s = 0.0;
  const MountCalibration calibration = TimedCalibrate(trial.problem, options, "clicks only");
  EXPECT_EQ(calibration.num_inliers, 0);  // no detection used
  EXPECT_EQ(calibration.num_clicks, static_cast<int>(trial.problem.clicks.size()));
  EXPECT_EQ(calibration.num_clicked_frames, 5);
  EXPECT_LT(calibration.click_rms_px, 3.0);
  const MountErrors e = ErrorsAt(calibration, trial, 0.0);
  const double offset_error_s = calibration.time_offset_s - trial.true_time_offset_s;
  std::cout << "[ mount    ] clicks only: " << 100 * e.translation_m << " cm (sigma "
            << 100 * calibration.TranslationSigmaAt(0.0) << "), " << e.rotation_deg << " deg (sigma "
            << calibration.RotationSigmaAt(0.0) / kDeg << "), offset " << 1000 * offset_error_s << " ms (sigma "
            << 1000 * calibration.time_offset_sigma_s << ")\n";
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_deg, 0.5);
  EXPECT_LT(std::abs(offset_error_s), 1.0 / 30.0);
  EXPECT_LT(e.translation_m, 3.0 * std::sqrt(3.0) * calibration.TranslationSigmaAt(0.0));
  EXPECT_LT(e.rotation_deg * kDeg, 3.0 * calibration.RotationSigmaAt(0.0));
  EXPECT_LT(std::abs(offset_error_s), 3.0 * calibration.time_offset_sigma_s);

  // With the detections too, both are used and the result holds.
  options.use_detections = true;
  const MountCalibration both = TimedCalibrate(trial.problem, options, "clicks and detections");
  EXPECT_EQ(both.num_clicks, static_cast<int>(trial.problem.clicks.size()));
  EXPECT_GT(both.num_inliers, 15000);
  ExpectWithinBars(both, trial);
}

TEST(MountCalibrationTest, ClicksThatCannotPoseTheCameraThrow) {
  SyntheticOptions synthetic;
  synthetic.duration_s = 20.0;
  SyntheticTrial trial = MakeTrial(synthetic);
  AddClicks(&trial, {5.0, 12.0}, synthetic.fps, 4);
  // Three clicks per frame: no frame determines the camera's pose.
  std::vector<MountClick> few;
  for (const MountClick& c : trial.problem.clicks)
    if (std::count_if(few.begin(), few.end(), [&](const MountClick& k) { return k.frame == c.frame; }) < 3)
      few.push_back(c);
  trial.problem.clicks = few;
  MountCalibrationOptions options;
  options.use_detections = false;
  try {
    CalibrateMount(trial.problem, options);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("4 landmark points"), std::string::npos) << e.what();
  }
  trial.problem.clicks.clear();
  EXPECT_THROW(CalibrateMount(trial.problem, options), DataError);  // use_detections false, no clicks
  // A clock window that misses the true offset (0.37 s): the clicks cannot fit.
  AddClicks(&trial, {3.0, 8.0, 14.0, 18.0}, synthetic.fps, 5);
  options.time_offset_search_s = 0.2;
  try {
    CalibrateMount(trial.problem, options);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("do not fit") != std::string::npos || what.find("search window") != std::string::npos)
        << what;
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
