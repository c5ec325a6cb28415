#pragma once
// The `mvtrack view` app: a trial's ViewerData and one FrameSource per camera behind a small
// JSON API, and the page under web/viewer/.
//
//   GET /view/                         the page (web/viewer/index.html and its modules)
//   GET /api/trial                     ViewerData::summary(), plus per camera "video" (bool),
//                                      "video_frames" and "image_width"/"image_height" of its
//                                      pictures, and "warnings" (detections beyond a video)
//   GET /api/frames?from=A&to=B        per-frame JSON of frames A..B (viewer_data.h)
//   GET /api/image/<camera>/<frame>.jpg  that camera's picture of that frame (JPEG)
//
// Only the trial's own videos are opened (TrialFileGuard); cameras are looked up by name,
// frames and ranges are validated (400 for malformed numbers, 404 for unknown cameras or
// frames outside the trial's timeline). A frame of the timeline that a camera's video lacks
// (it ends earlier) or cannot decode is a placeholder picture saying so. Every /api/ route
// needs the access token (web_access.h).

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/ui/frame_source.h"
#include "mvtrack/ui/viewer_data.h"
#include "mvtrack/ui/web_server.h"

namespace mvtrack {

class ViewerApp {
 public:
  // Reads the trial (LoadViewerInputs), opens every camera's video or draws its canvas (also
  // for a video that does not open, with a warning in the summary), and computes the
  // per-frame data. Throws as LoadViewerInputs does, and NotFoundError for a video that links
  // out of the trial folder.
  ViewerApp(const RigConfig& config, const TrialFiles& trial, const ViewerOptions& options);

  void AddRoutes(WebServer& server);

  const ViewerData& data() const { return *data_; }
  const Json& summary() const { return data_->summary(); }
  // JPEG of `camera`'s picture at `frame` (a placeholder after the end of its video or for a
  // frame that does not decode); throws NotFoundError for an unknown camera or a frame
  // outside the timeline.
  std::string FrameJpeg(const std::string& camera, int frame);
  // The /api/frames answer for a request's query ("from", "to": decimal integers).
  std::string FramesForQuery(const HttpRequest& request) const;
  FrameSource& frame_source(size_t camera_index) { return *sources_.at(camera_index); }

 private:
  ViewerOptions options_;
  std::vector<std::string> camera_names_;
  std::vector<std::unique_ptr<FrameSource>> sources_;  // aligned with camera_names_
  std::unique_ptr<ViewerData> data_;
};

// `mvtrack view DIR`: reads the trial folder, serves the viewer (at /view/) with `options`,
// calls `on_listening(url)` once the server is bound (the owner's URL with its access token,
// http://127.0.0.1:PORT/view/?token=..., web_access.h), and serves until SIGINT/SIGTERM.
void ServeViewer(const RigConfig& config, const std::filesystem::path& trial_dir, const ViewerOptions& options,
                 const std::function<void(const std::string& url)>& on_listening);

// A decimal integer query parameter; throws InputError when it is missing or malformed.
int QueryInt(const HttpRequest& request, const std::string& name);

}  // namespace mvtrack
