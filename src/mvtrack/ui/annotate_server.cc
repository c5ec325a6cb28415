#include "mvtrack/ui/annotate_server.h"

#include <optional>
#include <string>

namespace mvtrack {

void AddAnnotateRoutes(WebServer& server, AnnotateSession& session) {
  server.ServeAssets(kAnnotatePagePath, "annotate/");
  server.AddJsonGet("/api/session", [&session](const HttpRequest&) { return session.StateJson(); });
  // A moving camera's frame is "<camera>@<frame>" (annotate_session.h).
  server.AddBinaryGet(R"(/api/image/([A-Za-z0-9_.-]+(?:@[0-9]+)?)\.png)", [&session](const HttpRequest& request) {
    return BinaryBody{"image/png", session.ImagePng(request.matches.at(1))};
  });
  server.AddJsonPut("/api/point", [&session](const HttpRequest&, const Json& body) { return session.SetPoint(body); });
  server.AddJsonPut("/api/camera",
                    [&session](const HttpRequest&, const Json& body) { return session.SetCameraSkipped(body); });
  server.AddJsonPost("/api/save", [&session](const HttpRequest&, const Json&) { return session.Save(); });
  server.AddJsonPost("/api/solve", [&session](const HttpRequest&, const Json&) { return session.Solve(); });
}

AnnotateServeReport ServeAnnotate(const RigConfig& config, const std::filesystem::path& trial_dir,
                                  const std::filesystem::path& from_dir, const AnnotateOptions& options,
                                  const AnnotateServeCallbacks& callbacks) {
  options.Check();
  AnnotateSessionOptions session_options;
  session_options.calibration = config.Read<CalibrationOptions>();
  session_options.transfer = options.transfer;
  session_options.moving_camera_frames = options.moving_camera_frames;
  std::optional<TrialFiles> from;
  if (!from_dir.empty()) from = DiscoverTrial(from_dir);
  AnnotateSession session(config, DiscoverTrial(trial_dir), session_options, from);
  if (from && callbacks.on_transfer) {
    const Json state = session.StateJson();
    for (const Json& camera : state["cameras"])
      if (!camera["transfer"].is_null())
        callbacks.on_transfer(camera["name"].get<std::string>(), camera["transfer"]["detail"].get<std::string>());
  }
  WebServer server(options.server);
  AddAnnotateRoutes(server, session);
  server.Bind();
  if (callbacks.on_listening) callbacks.on_listening(server.OwnerUrl(kAnnotatePagePath));
  server.Run();
  return {static_cast<int>(session.CurrentAnnotations().cameras.size()),
          session.StateJson()["annotations_path"].get<std::string>()};
}

}  // namespace mvtrack
