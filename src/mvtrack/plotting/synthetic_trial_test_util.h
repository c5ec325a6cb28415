#pragma once
// Test helper: a deterministic TSD-like trial without the simulator. Objects rest on the
// counter, are carried one after another along curved paths at hand height to the table and
// rest there; the tracklets are the truth plus noise, with a covariance that grows while
// carried, and some tracklets are lost mid-carry and picked up again near the table.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/camera/pose_conversions.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"

namespace mvtrack::test {

struct SyntheticTrial {
  std::vector<Tracklet> tracklets;
  std::vector<GroundTruthRow> truth;
};

inline std::vector<Camera> CamerasFromInitialPoses(const SceneConfig& scene) {
  std::vector<Camera> cameras;
  for (const auto& c : scene.cameras)
    if (c.initial_pose) cameras.emplace_back(c.name, c.intrinsics, WorldFromCamFromTsd(*c.initial_pose));
  return cameras;
}

inline SyntheticTrial MakeSyntheticTrial(const SceneConfig& scene, int num_objects, int num_frames, unsigned seed) {
  SyntheticTrial trial;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::vector<ClassConfig> classes = scene.TrackedClasses();
  const int carry_frames = static_cast<int>(1.8 * scene.fps);
  const int spacing = std::max(1, (num_frames - carry_frames - 30) / std::max(1, num_objects));
  for (int k = 0; k < num_objects; ++k) {
    const std::string name = classes[static_cast<size_t>((k * 7) % static_cast<int>(classes.size()))].name;
    const Eigen::Vector3d start(-1.55 + 0.4 * u01(rng), -0.3 + 1.55 * u01(rng), 0.78);
    const Eigen::Vector3d end(0.48 + 0.62 * u01(rng), -1.5 + 1.4 * u01(rng), 0.76);
    const Eigen::Vector3d bend(0.5 * (start.x() + end.x()), 0.5 * (start.y() + end.y()) + 0.9 * (u01(rng) - 0.5), 1.05);
    const int pick = 15 + k * spacing;
    const bool lost_mid_carry = k % 5 == 2;
    Tracklet first{2 * k, name, {}}, second{2 * k + 1, name, {}};
    for (int f = 0; f < num_frames; ++f) {
      const double s = std::clamp(static_cast<double>(f - pick) / carry_frames, 0.0, 1.0);
      const double e = s * s * (3.0 - 2.0 * s);  // smooth start and stop
      const Eigen::Vector3d p = (1 - e) * (1 - e) * start + 2 * (1 - e) * e * bend + e * e * end;
      trial.truth.push_back({f, k, name, p, 6});
      const bool moving = s > 0.0 && s < 1.0;
      const double sigma = moving ? 0.03 + 0.12 * std::sin(M_PI * s) : 0.008;
      TrajectoryPoint point;
      point.frame = f;
      point.position_in_world = p + 0.3 * sigma * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      point.covariance_m2 = Eigen::Matrix3d::Identity() * sigma * sigma;
      point.covariance_m2(0, 1) = point.covariance_m2(1, 0) = 0.3 * sigma * sigma;
      point.num_cameras = moving ? 2 : 5;
      if (lost_mid_carry && s > 0.35 && s < 0.6) continue;
      (lost_mid_carry && s >= 0.6 ? second : first).points.push_back(point);
    }
    trial.tracklets.push_back(first);
    if (!second.points.empty()) trial.tracklets.push_back(second);
  }
  return trial;
}

}  // namespace mvtrack::test
