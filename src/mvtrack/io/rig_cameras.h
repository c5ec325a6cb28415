#pragma once
// Cameras of a rig from its configuration (intrinsics) and a solved poses file.

#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

// One Camera per entry of `poses`, in the poses file's order: intrinsics from the scene's
// camera of that name, pose from WorldFromCamFromTsd. Cameras of the scene without a pose
// are left out. Throws DataError naming the camera when `poses` has a camera the scene
// does not know.
std::vector<Camera> MakeCameras(const SceneConfig& scene, const CameraPoses& poses);

}  // namespace mvtrack
