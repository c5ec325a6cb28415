#include "mvtrack/ui/annotate_requests.h"

#include <algorithm>

#include <fmt/format.h>

#include "mvtrack/ui/json_util.h"

namespace mvtrack {
namespace {

std::optional<PointState> ParsePointState(const std::string& name) {
  if (name == "todo") return PointState::kTodo;
  if (name == "placed") return PointState::kPlaced;
  if (name == "invisible") return PointState::kInvisible;
  return std::nullopt;
}

}  // namespace

PointEdit ParsePointEdit(const Json& body) {
  PointEdit edit;
  edit.camera = JsonString(body, "camera");
  edit.group = JsonString(body, "group");
  edit.point = JsonString(body, "point");
  const std::string state_name = JsonString(body, "state");
  const auto state = ParsePointState(state_name);
  if (!state) throw InputError("state: expected \"todo\", \"placed\" or \"invisible\", got \"" + state_name + "\"");
  edit.state = *state;
  if (edit.state == PointState::kPlaced) {
    edit.pixel = JsonPixelOrNull(JsonField(body, "pixel"), "pixel");
    if (!edit.pixel) throw InputError("pixel: a placed point needs [u, v]");
  }
  edit.review = body.contains("review") ? JsonBool(body, "review") : false;
  return edit;
}

CameraSkip ParseCameraSkip(const Json& body) { return {JsonString(body, "camera"), JsonBool(body, "skipped")}; }

SessionCamera NewSessionCamera(const SceneConfig& scene, const CameraConfig& camera, int frame) {
  SessionCamera session_camera;
  session_camera.name = frame >= 0 ? fmt::format("{}@{}", camera.name, frame) : camera.name;
  session_camera.camera = camera.name;
  session_camera.frame = frame;
  session_camera.width_px = camera.intrinsics.width_px;
  session_camera.height_px = camera.intrinsics.height_px;
  for (const LandmarkGroup& group : scene.landmarks)
    for (const LandmarkPoint& point : group.points) {
      SessionPoint p;
      p.group = group.name;
      p.point = point.name;
      session_camera.points.push_back(std::move(p));
    }
  return session_camera;
}

std::vector<SessionCamera> NewSessionCameras(const SceneConfig& scene) {
  std::vector<SessionCamera> cameras;
  for (const CameraConfig& camera : scene.cameras)
    if (!camera.moving) cameras.push_back(NewSessionCamera(scene, camera));
  return cameras;
}

SessionCamera& FindSessionCamera(std::vector<SessionCamera>& cameras, const std::string& name) {
  for (SessionCamera& camera : cameras)
    if (camera.name == name) return camera;
  throw NotFoundError("no camera '" + name + "' in the rig config");
}

SessionCamera& ApplyPointEdit(std::vector<SessionCamera>& cameras, const PointEdit& edit) {
  SessionCamera& camera = FindSessionCamera(cameras, edit.camera);
  const auto it = std::find_if(camera.points.begin(), camera.points.end(),
                               [&](const SessionPoint& p) { return p.group == edit.group && p.point == edit.point; });
  if (it == camera.points.end())
    throw NotFoundError("no landmark '" + edit.group + "/" + edit.point + "' in the rig config");
  const auto& pixel = edit.pixel;
  if (pixel && (pixel->x() < 0 || pixel->y() < 0 || pixel->x() > camera.width_px || pixel->y() > camera.height_px))
    throw InputError(fmt::format("pixel: ({:.1f}, {:.1f}) is outside the {}x{} image", pixel->x(), pixel->y(),
                                 camera.width_px, camera.height_px));
  it->state = edit.state;
  it->pixel = pixel;
  it->review = edit.review && pixel.has_value();
  return camera;
}

SessionCamera& ApplyCameraSkip(std::vector<SessionCamera>& cameras, const CameraSkip& skip) {
  SessionCamera& camera = FindSessionCamera(cameras, skip.camera);
  camera.skipped = skip.skipped;
  return camera;
}

}  // namespace mvtrack
