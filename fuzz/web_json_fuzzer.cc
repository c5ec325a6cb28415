// libFuzzer harness: the JSON bodies of the web apps' API. `mvtrack annotate` takes two,
// PUT /api/point and PUT /api/camera: the bytes are parsed (ParseJsonBody), read
// (ParsePointEdit, ParseCameraSkip) and applied to the built-in TSD rig's cameras
// (ApplyPointEdit, ApplyCameraSkip) as AnnotateSession does, and every refusal's message is
// written as the JSON error body the server sends. (`mvtrack view` takes no bodies: its
// requests carry two decimal query integers and regex-checked path parts.) Refusals are
// InputError; any other exception, a crash or a sanitizer report is a finding.
#include "fuzz_harness.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/ui/annotate_requests.h"
#include "mvtrack/ui/json_util.h"

namespace {

using namespace mvtrack;

// Runs `step`; a refusal must be an InputError whose message the server can send.
template <typename Step>
void Refusable(Step&& step) {
  try {
    step();
  } catch (const InputError& e) {
    DumpJson(Json{{"error", e.what()}});
  }
}

}  // namespace

void FuzzOne(const std::string& bytes) {
  static const std::vector<SessionCamera> kCameras = NewSessionCameras(BuiltinTsdConfig().scene);
  Refusable([&] {
    const Json body = ParseJsonBody(bytes);
    Refusable([&] {
      std::vector<SessionCamera> cameras = kCameras;
      const PointEdit edit = ParsePointEdit(body);
      const SessionCamera& camera = ApplyPointEdit(cameras, edit);
      MVTRACK_CHECK(camera.name == edit.camera);
      MVTRACK_CHECK(!edit.pixel || (edit.pixel->x() >= 0 && edit.pixel->x() <= camera.width_px &&
                                    edit.pixel->y() >= 0 && edit.pixel->y() <= camera.height_px));
    });
    Refusable([&] {
      std::vector<SessionCamera> cameras = kCameras;
      ApplyCameraSkip(cameras, ParseCameraSkip(body));
    });
  });
}
