#include "mvtrack/simulation/simulated_clicks.h"

#include <algorithm>

namespace mvtrack {

void AppendSimulatedClicks(const Camera& camera, const std::vector<LandmarkGroup>& landmarks_in_world, double noise_px,
                           int frame, Rng* rng, CameraAnnotations* out) {
  for (const LandmarkGroup& group : landmarks_in_world)
    for (const LandmarkPoint& point : group.points) {
      PointAnnotation pa;
      pa.group = group.name;
      pa.point = point.name;
      pa.frame = frame;
      const Eigen::Vector2d noise(rng->Normal(noise_px), rng->Normal(noise_px));
      const auto pixel = camera.ProjectWorld(point.position_in_world);
      if (pixel && camera.InImage(*pixel)) {
        const Eigen::Vector2d clicked = *pixel + noise;
        pa.pixel = Eigen::Vector2d(std::clamp(clicked.x(), 0.0, static_cast<double>(camera.intrinsics().width_px)),
                                   std::clamp(clicked.y(), 0.0, static_cast<double>(camera.intrinsics().height_px)));
      }
      out->points.push_back(pa);
    }
}

}  // namespace mvtrack
