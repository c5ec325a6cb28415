#include "mvtrack/ui/viewer_server.h"

#include <algorithm>
#include <charconv>

#include <fmt/format.h>

#include "mvtrack/ui/trial_file_guard.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {
namespace {

// The picture of a camera without video: a plain dark canvas of its image size (the page
// draws the landmark outlines on top, see the summary's per-camera "landmarks").
constexpr std::uint8_t kCanvasGrey = 58;

ImageBgr8 Canvas(const Camera& camera) {
  ImageBgr8 image;
  image.width = camera.intrinsics().width_px;
  image.height = camera.intrinsics().height_px;
  image.bgr.assign(static_cast<size_t>(image.width) * image.height * 3, kCanvasGrey);
  return image;
}

}  // namespace

int QueryInt(const HttpRequest& request, const std::string& name) {
  const std::string* text = request.Query(name);
  if (text == nullptr) throw InputError(fmt::format("query parameter '{}' is missing", name));
  int value = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, value);
  if (ec != std::errc() || ptr != end || text->empty())
    throw InputError(fmt::format("query parameter '{}': expected an integer, got '{}'", name, *text));
  return value;
}

ViewerApp::ViewerApp(const RigConfig& config, const TrialFiles& trial, const ViewerOptions& options)
    : options_(options) {
  options_.Check();
  const Timer timer;
  ViewerInputs inputs = LoadViewerInputs(config, trial);
  const TrialFileGuard guard(trial.dir);
  // What the page should know: a video that does not open (its camera shows the canvas) and
  // detections beyond a camera's video (another recording's, or a video cut short: shown
  // over a placeholder picture). Logged once here, listed in the summary.
  Json warnings = Json::array();
  for (const Camera& camera : inputs.cameras) {
    camera_names_.push_back(camera.name());
    const auto video = trial.videos.find(camera.name());
    if (video != trial.videos.end()) {
      // The guard refuses a video that is a link out of the trial folder.
      const auto path = guard.Resolve(video->second.filename().string());
      try {
        sources_.push_back(std::make_unique<FrameSource>(path, options_.frames));
        inputs.num_video_frames = std::max(inputs.num_video_frames, sources_.back()->num_frames());
        continue;
      } catch (const FileError& e) {
        warnings.push_back(fmt::format("{}: {} (showing the canvas)", camera.name(), e.what()));
      }
    }
    sources_.push_back(std::make_unique<FrameSource>(Canvas(camera), options_.frames));
  }
  for (size_t i = 0; i < sources_.size(); ++i) {
    const int video_frames = sources_[i]->num_frames();
    const int detected = i < inputs.detections.size() ? static_cast<int>(inputs.detections[i].frames.size()) : 0;
    if (sources_[i]->is_video() && detected > video_frames)
      warnings.push_back(fmt::format("{}: the detections have {} frames, its video {} (frames {}-{} have no picture)",
                                     camera_names_[i], detected, video_frames, video_frames, detected - 1));
  }
  data_ = std::make_unique<ViewerData>(config.scene, std::move(inputs), options_);
  Json& cameras = data_->mutable_summary()["cameras"];
  for (size_t i = 0; i < sources_.size(); ++i) {
    cameras[i]["video"] = sources_[i]->is_video();
    cameras[i]["video_frames"] = sources_[i]->num_frames();
    cameras[i]["image_width"] = sources_[i]->width();
    cameras[i]["image_height"] = sources_[i]->height();
  }
  for (const auto& w : warnings) MVTRACK_LOG_WARN("view: {}", w.get<std::string>());
  data_->mutable_summary()["warnings"] = std::move(warnings);
  MVTRACK_LOG_INFO("view: {} frames, {} cameras, {} tracks{} ready in {:.1f} s", data_->num_frames(),
                   camera_names_.size(), data_->tracks().size(),
                   data_->summary().at("has_truth").get<bool>() ? ", ground truth" : "", timer.ElapsedSeconds());
}

std::string ViewerApp::FrameJpeg(const std::string& camera, int frame) {
  const auto it = std::find(camera_names_.begin(), camera_names_.end(), camera);
  if (it == camera_names_.end()) throw NotFoundError(fmt::format("no camera '{}'", camera));
  FrameSource& source = *sources_[static_cast<size_t>(it - camera_names_.begin())];
  if (source.is_video() && frame >= source.num_frames() && frame < data_->num_frames())
    return source.PlaceholderJpeg(fmt::format("frame {}: after the end of the video ({} frames)", frame,
                                              source.num_frames()));
  return source.Jpeg(frame);
}

std::string ViewerApp::FramesForQuery(const HttpRequest& request) const {
  return data_->FramesJson(QueryInt(request, "from"), QueryInt(request, "to"));
}

void ViewerApp::AddRoutes(WebServer& server) {
  server.ServeAssets("/view/", "viewer/");
  server.AddJsonGet("/api/trial", [this](const HttpRequest&) { return summary(); });
  server.AddBinaryGet("/api/frames", [this](const HttpRequest& request) {
    return BinaryBody{"application/json", FramesForQuery(request)};
  });
  server.AddBinaryGet(R"(/api/image/([A-Za-z0-9_-]+)/([0-9]{1,7})\.jpg)", [this](const HttpRequest& request) {
    return BinaryBody{"image/jpeg", FrameJpeg(request.matches.at(1), std::stoi(request.matches.at(2)))};
  });
}

void ServeViewer(const RigConfig& config, const std::filesystem::path& trial_dir, const ViewerOptions& options,
                 const std::function<void(const std::string& url)>& on_listening) {
  options.Check();
  ViewerApp app(config, DiscoverTrial(trial_dir), options);
  WebServer server(options.server);
  app.AddRoutes(server);
  server.Bind();
  if (on_listening) on_listening(server.OwnerUrl("/view/"));
  MVTRACK_LOG_INFO("view: serving {} (Ctrl-C to stop)", server.Url("/view/"));
  server.Run();
}

}  // namespace mvtrack
