#pragma once
// The JSON bodies of `mvtrack annotate`'s API (annotate_server.h), parsed, checked and applied
// without a server or files: PUT /api/point and PUT /api/camera. AnnotateSession calls these
// under its lock and then saves; fuzz/web_json_fuzzer.cc feeds them arbitrary bytes.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/ui/annotate_session.h"
#include "mvtrack/ui/web_server.h"

namespace mvtrack {

// PUT /api/point: {camera, group, point, state: "todo"|"placed"|"invisible",
// pixel: [u, v] (placed only), review?: bool (default false)}.
struct PointEdit {
  std::string camera;
  std::string group;
  std::string point;
  PointState state = PointState::kTodo;
  std::optional<Eigen::Vector2d> pixel;  // set iff placed
  bool review = false;
};
// Throws InputError naming the field for a body that is not such an object.
PointEdit ParsePointEdit(const Json& body);

// PUT /api/camera: {camera, skipped: bool}.
struct CameraSkip {
  std::string camera;
  bool skipped = false;
};
CameraSkip ParseCameraSkip(const Json& body);  // InputError as ParsePointEdit

// One camera per stationary camera of the scene with every landmark point of the config as
// "todo", in config order (what a session starts from; moving cameras add their frames).
std::vector<SessionCamera> NewSessionCameras(const SceneConfig& scene);
// `camera`'s picture (of video frame `frame` when >= 0, named "<camera>@<frame>"), all points "todo".
SessionCamera NewSessionCamera(const SceneConfig& scene, const CameraConfig& camera, int frame = -1);

// Applies the edit to its camera and returns that camera. Throws NotFoundError for a camera or
// landmark not in `cameras`, InputError for a pixel outside the camera's image; `cameras` is
// unchanged then.
SessionCamera& ApplyPointEdit(std::vector<SessionCamera>& cameras, const PointEdit& edit);
SessionCamera& ApplyCameraSkip(std::vector<SessionCamera>& cameras, const CameraSkip& skip);  // NotFoundError

// The camera named `name`; throws NotFoundError.
SessionCamera& FindSessionCamera(std::vector<SessionCamera>& cameras, const std::string& name);

}  // namespace mvtrack
