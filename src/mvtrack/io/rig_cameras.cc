#include "mvtrack/io/rig_cameras.h"

#include "mvtrack/util/error.h"

namespace mvtrack {

std::vector<Camera> MakeCameras(const SceneConfig& scene, const CameraPoses& poses) {
  std::vector<Camera> cameras;
  cameras.reserve(poses.cameras.size());
  for (const CameraPoseEntry& entry : poses.cameras) {
    const CameraConfig* config = scene.FindCamera(entry.camera);
    if (!config) {
      std::string known;
      for (const auto& c : scene.cameras) known += (known.empty() ? "" : ", ") + c.name;
      ThrowDataError(poses.source, entry.line,
                     fmt::format("camera poses name camera '{}', which the rig config '{}' does not have "
                                 "(its cameras: {})",
                                 entry.camera, scene.name, known));
    }
    cameras.emplace_back(entry.camera, config->intrinsics, WorldFromCamFromTsd(entry.pose));
  }
  return cameras;
}

}  // namespace mvtrack
