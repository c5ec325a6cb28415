#pragma once
// Test helper: a simulated TSD-like rig with known truth (header-only, tests only).

#include <random>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/camera/pose_conversions.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack::test {

struct SimulatedRig {
  std::vector<Rigid3d> world_from_cam;  // per scene camera
  std::vector<Eigen::Vector2d> offsets_m;  // per landmark group
  ImageAnnotations annotations;
};

// Poses: the scene's initial_pose per camera, centre moved up to ±0.2 m and orientation
// perturbed by up to ±3° per angle; movable groups displaced up to ±3 cm. A point is annotated
// when it projects into the image; pixels get Gaussian noise of `noise_px`; then 0..max_dropped
// annotated points per camera are removed at random.
inline SimulatedRig SimulateRig(const SceneConfig& scene, int seed, double noise_px, int max_dropped, double max_offset_m = 0.03) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> centre(-0.2, 0.2), angle(-3.0 * M_PI / 180, 3.0 * M_PI / 180),
      offset(-max_offset_m, max_offset_m);
  std::normal_distribution<double> noise(0.0, noise_px);
  SimulatedRig rig;
  for (const LandmarkGroup& g : scene.landmarks)
    rig.offsets_m.push_back(g.movable ? Eigen::Vector2d(offset(rng), offset(rng)) : Eigen::Vector2d::Zero());
  for (const CameraConfig& config : scene.cameras) {
    TsdPose pose = *config.initial_pose;
    pose.x += centre(rng); pose.y += centre(rng); pose.z += centre(rng);
    const Rigid3d base = WorldFromCamFromTsd(pose);
    const Eigen::Quaterniond perturb(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()) *
                                     Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()));
    const Rigid3d truth(base.rotation * perturb, base.translation);
    rig.world_from_cam.push_back(truth);
    const Camera camera(config.name, config.intrinsics, truth);
    CameraAnnotations cam;
    cam.camera = config.name;
    std::vector<int> annotated;
    for (size_t g = 0; g < scene.landmarks.size(); ++g)
      for (const LandmarkPoint& p : scene.landmarks[g].points) {
        PointAnnotation a;
        a.group = scene.landmarks[g].name;
        a.point = p.name;
        Eigen::Vector3d x = p.position_in_world;
        x.head<2>() += rig.offsets_m[g];
        const auto pixel = camera.ProjectWorld(x);
        if (pixel) {
          const Eigen::Vector2d noisy = *pixel + Eigen::Vector2d(noise(rng), noise(rng));
          if (camera.InImage(noisy)) {
            a.pixel = noisy;
            annotated.push_back(static_cast<int>(cam.points.size()));
          }
        }
        cam.points.push_back(a);
      }
    const int drop = std::uniform_int_distribution<int>(0, max_dropped)(rng);
    std::shuffle(annotated.begin(), annotated.end(), rng);
    for (int k = 0; k < drop && k < static_cast<int>(annotated.size()); ++k) cam.points[annotated[k]].pixel.reset();
    rig.annotations.cameras.push_back(cam);
  }
  return rig;
}

}  // namespace mvtrack::test
