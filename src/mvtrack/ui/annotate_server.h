#pragma once
// The JSON API of `mvtrack annotate` on top of WebServer (web_server.h); pages under
// web/annotate/ at /annotate/.
//   GET  /api/session              AnnotateSession::StateJson()
//   GET  /api/image/<camera>.png   the camera's picture
//   PUT  /api/point                AnnotateSession::SetPoint (saves)
//   PUT  /api/camera               AnnotateSession::SetCameraSkipped (saves)
//   POST /api/save                 AnnotateSession::Save
//   POST /api/solve                AnnotateSession::Solve (writes nothing)

#include "mvtrack/ui/annotate_session.h"
#include "mvtrack/ui/web_server.h"

namespace mvtrack {

inline constexpr const char* kAnnotatePagePath = "/annotate/";

// Rig config section `annotate:`: the `--from` registration and the server. The solve and the
// background images use the `calibration:` section, as `mvtrack calibrate` does.
struct AnnotateOptions {
  ImageTransferOptions transfer;
  WebServerOptions server;

  template <typename V>
  void VisitFields(V& v) {
    v("transfer", transfer);
    v("server", server);
  }
  void Check() const {
    transfer.Check();
    server.Check();
  }
};

// Registers the pages and routes; `session` must outlive `server`.
void AddAnnotateRoutes(WebServer& server, AnnotateSession& session);

}  // namespace mvtrack
