#pragma once
// Test helper (header-only, tests only): a synthetic 3-minute trial for the mount calibration:
// objects resting on a table (several instances per class, some carried away or moved), a head
// walking around it with natural head motion (glances at ~55 deg/s, nodding), 120 Hz mocap with
// noise and dropouts, a PoV camera mounted 8 cm in front of and 6 cm above the head origin
// looking 20 degrees down, detections with noise, misses, false positives and wrong classes.
// The nominal mount is 20 degrees and 10 cm off; the clock offset 0.37 s.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "mvtrack/calibration/mount_calibration.h"

namespace mvtrack::test {


inline constexpr double kDeg = std::numbers::pi / 180.0;

inline Eigen::Quaterniond RotationVector(const Eigen::Vector3d& v_rad) {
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
inline Rigid3d TrueWorldFromHead(double t) {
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

inline SyntheticTrial MakeTrial(const SyntheticOptions& o) {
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

inline MountErrors ErrorsAt(const MountCalibration& calibration, const SyntheticTrial& trial, double t_s) {
  const Rigid3d estimate = calibration.BodyFromCamAt(t_s);
  const Rigid3d truth = trial.TrueHeadFromCam(t_s);
  return {(estimate.translation - truth.translation).norm(), estimate.rotation.angularDistance(truth.rotation) / kDeg};
}

// The bars at the trial's start: within 1 cm, 0.5 degrees and one video frame.
inline void ExpectWithinBars(const MountCalibration& calibration, const SyntheticTrial& trial) {
  const MountErrors e = ErrorsAt(calibration, trial, 0.0);
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_deg, 0.5);
  EXPECT_LT(std::abs(calibration.time_offset_s - trial.true_time_offset_s), 1.0 / 30.0);
}

inline MountCalibration TimedCalibrate(const MountProblem& problem, const MountCalibrationOptions& options,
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

// A person's clicks of the table's corners and edge midpoints (1.6 x 0.9 m at z = 0.73) in the
// frames nearest `times_s`, with 1 px noise; points outside the image are not clicked.
inline void AddClicks(SyntheticTrial* trial, const std::vector<double>& times_s, double fps, unsigned seed) {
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

}  // namespace mvtrack::test
