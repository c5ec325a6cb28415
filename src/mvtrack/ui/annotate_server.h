#pragma once
// The JSON API of `mvtrack annotate` on top of WebServer (web_server.h); pages under
// web/annotate/ at /annotate/.
//   GET  /api/session              AnnotateSession::StateJson()
//   GET  /api/image/<camera>.png   the camera's picture
//   PUT  /api/point                AnnotateSession::SetPoint (saves)
//   PUT  /api/camera               AnnotateSession::SetCameraSkipped (saves)
//   POST /api/save                 AnnotateSession::Save
//   POST /api/solve                AnnotateSession::Solve (writes nothing)
// Every /api/ route needs the access token, PUT and POST also the server's Origin
// (web_access.h).

#include <filesystem>
#include <functional>
#include <string>

#include "mvtrack/ui/annotate_session.h"
#include "mvtrack/ui/web_server.h"
#include "mvtrack/util/error.h"

namespace mvtrack {

inline constexpr const char* kAnnotatePagePath = "/annotate/";

// Rig config section `annotate:`: the `--from` registration and the server. The solve and the
// background images use the `calibration:` section, as `mvtrack calibrate` does.
struct AnnotateOptions {
  static constexpr const char* kSection = "annotate";  // rig config section
  ImageTransferOptions transfer;
  WebServerOptions server;
  // A moving camera (cameras[].moving) is clicked in single video frames: the head moves, so
  // no background exists. Four to six views of the landmarks from around the room pose its
  // mount and, through the head's motion between them, the mocap clock offset.
  int moving_camera_frames = 6;

  template <typename V>
  void VisitFields(V& v) {
    v("transfer", transfer, "`annotate --from`: carrying clicks over from another trial");
    v("moving_camera_frames", moving_camera_frames,
      "video frames of each moving camera offered for clicking, evenly spread (besides those clicked) [frames]");
    v("server", server, "the local web server");
  }
  void Check() const {
    transfer.Check();
    server.Check();
    MVTRACK_CHECK_OPTION(moving_camera_frames >= 0 && moving_camera_frames <= 100,
                         "annotate.moving_camera_frames must be in [0, 100], got {}", moving_camera_frames);
  }
};

// Registers the pages and routes; `session` must outlive `server`.
void AddAnnotateRoutes(WebServer& server, AnnotateSession& session);

// What `mvtrack annotate` reports around the serving.
struct AnnotateServeCallbacks {
  // Per camera that --from tried: its name and the transfer's one-line detail.
  std::function<void(const std::string& camera, const std::string& detail)> on_transfer;
  // Once bound, with the owner's URL (http://127.0.0.1:PORT/annotate/?token=..., web_access.h).
  std::function<void(const std::string& url)> on_listening;
};
struct AnnotateServeReport {
  int cameras_with_clicks = 0;
  std::string annotations_path;  // where every change was saved as it was made
};
// `mvtrack annotate DIR [--from OTHER]`: a session on the trial folder (calibration options
// from the config's `calibration:` section), served with `options` until SIGINT/SIGTERM.
AnnotateServeReport ServeAnnotate(const RigConfig& config, const std::filesystem::path& trial_dir,
                                  const std::filesystem::path& from_dir, const AnnotateOptions& options,
                                  const AnnotateServeCallbacks& callbacks);

}  // namespace mvtrack
