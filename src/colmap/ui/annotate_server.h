#pragma once
// The JSON API of `mvtrack annotate` on top of WebServer (web_server.h); pages under
// web/annotate/ at /annotate/.
//   GET  /api/session              AnnotateSession::StateJson()
//   GET  /api/image/<camera>.png   the camera's picture
//   PUT  /api/point                AnnotateSession::SetPoint (saves)
//   PUT  /api/camera               AnnotateSession::SetCameraSkipped (saves)
//   POST /api/save                 AnnotateSession::Save
//   POST /api/solve                AnnotateSession::Solve (writes nothing)

#include "colmap/ui/annotate_session.h"
#include "colmap/ui/web_server.h"

namespace mvtrack {

inline constexpr const char* kAnnotatePagePath = "/annotate/";

// Registers the pages and routes; `session` must outlive `server`.
void AddAnnotateRoutes(WebServer& server, AnnotateSession& session);

}  // namespace mvtrack
