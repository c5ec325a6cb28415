#include "mvtrack/ui/annotate_server.h"

#include <string>

namespace mvtrack {

void AddAnnotateRoutes(WebServer& server, AnnotateSession& session) {
  server.ServeAssets(kAnnotatePagePath, "annotate/");
  server.AddJsonGet("/api/session", [&session](const HttpRequest&) { return session.StateJson(); });
  server.AddBinaryGet(R"(/api/image/([A-Za-z0-9_.-]+)\.png)", [&session](const HttpRequest& request) {
    return BinaryBody{"image/png", session.ImagePng(request.matches.at(1))};
  });
  server.AddJsonPut("/api/point", [&session](const HttpRequest&, const Json& body) { return session.SetPoint(body); });
  server.AddJsonPut("/api/camera",
                    [&session](const HttpRequest&, const Json& body) { return session.SetCameraSkipped(body); });
  server.AddJsonPost("/api/save", [&session](const HttpRequest&, const Json&) { return session.Save(); });
  server.AddJsonPost("/api/solve", [&session](const HttpRequest&, const Json&) { return session.Solve(); });
}

}  // namespace mvtrack
