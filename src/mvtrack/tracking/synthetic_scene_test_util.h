#pragma once
// Small synthetic scenes for the tracking tests: cameras looking at a table, objects with
// known trajectories, and their projected (optionally noisy) detections.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/imm_filter.h"

namespace mvtrack::test {

// A TSD-intrinsics camera at `centre` looking at `target` (z up in the world).
inline Camera LookAtCamera(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - centre).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(z.dot(up)) > 0.99) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return Camera(name, Intrinsics::Tsd(), Rigid3d(r, centre));
}

// `n` cameras on a circle of radius 3 m at height 2.2 m around (0.8, -0.8, 0.75).
inline std::vector<Camera> RingCameras(int n) {
  std::vector<Camera> cams;
  const Eigen::Vector3d target(0.8, -0.8, 0.75);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / n + 0.3;
    cams.push_back(LookAtCamera("cam" + std::to_string(i), target + Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 1.45), target));
  }
  return cams;
}

struct SyntheticObject {
  std::string class_name;
  std::vector<Eigen::Vector3d> positions;  // one per frame
};

// Projects every object into every camera and frame; pixel noise sigma `noise_px`.
inline std::vector<CameraDetections> ProjectObjects(const std::vector<Camera>& cameras,
                                                    const std::vector<SyntheticObject>& objects, int num_frames,
                                                    double noise_px, unsigned seed, double confidence = 0.9) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<CameraDetections> out(cameras.size());
  for (size_t c = 0; c < cameras.size(); ++c) {
    out[c].frames.resize(num_frames);
    for (int f = 0; f < num_frames; ++f) {
      for (const SyntheticObject& o : objects) {
        const auto px = cameras[c].ProjectWorld(o.positions[f]);
        if (!px || !cameras[c].InImage(*px)) continue;
        Detection d;
        d.class_id = out[c].InternClass(o.class_name);
        d.x_centre_px = px->x() + noise_px * noise(rng);
        d.y_centre_px = px->y() + noise_px * noise(rng);
        d.width_px = d.height_px = 30.0;
        d.confidence = confidence;
        out[c].frames[f].push_back(d);
      }
    }
  }
  return out;
}

// A scene config with the given classes (name, unique).
inline SceneConfig MakeScene(const std::vector<std::pair<std::string, bool>>& classes, double fps = 30.0) {
  SceneConfig scene;
  scene.fps = fps;
  for (const auto& [name, unique] : classes) {
    ClassConfig c;
    c.name = name;
    c.unique = unique;
    scene.classes.push_back(c);
  }
  return scene;
}

// Rests at `a` until frame f0, is carried to `b` by frame f1 (smooth start and stop, as a
// hand moves: the speed follows half a sine wave), rests after.
inline std::vector<Eigen::Vector3d> RestMoveRest(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int f0, int f1,
                                                 int num_frames) {
  std::vector<Eigen::Vector3d> p(num_frames);
  for (int f = 0; f < num_frames; ++f) {
    const double u = f <= f0 ? 0.0 : f >= f1 ? 1.0 : double(f - f0) / (f1 - f0);
    const double s = 0.5 - 0.5 * std::cos(3.14159265358979 * u);
    p[f] = a + s * (b - a);
  }
  return p;
}

// A state at `p`, at rest, with an isotropic sigma on position and velocity.
inline Gaussian6 At(const Eigen::Vector3d& p, double sigma_m) {
  Gaussian6 g;
  g.mean.head<3>() = p;
  g.cov = sigma_m * sigma_m * Matrix6d::Identity();
  return g;
}

}  // namespace mvtrack::test
