// `mvtrack detect <trial-dir> --model <file>`: runs a YOLO model over every camera's video
// of a trial and writes `*.<camera>.yolodetections.yaml` (and MOTChallenge text with
// --mot). Resumable: Ctrl-C or a kill keeps a checkpoint; the next call continues.

#include <atomic>
#include <csignal>
#include <iostream>

#include <opencv2/core.hpp>

#include "mvtrack/cli/command.h"
#include "mvtrack/detection/detector.h"
#include "mvtrack/detection/video_detection.h"
#include "mvtrack/io/mot.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct DetectCommandOptions {
  std::string trial_dir;
  std::string model_path;
  std::string names_path;
  std::string config_path;
  std::string layout;  // empty: the config's detection.layout
  int imgsz = 0;  // 0: the config's detection.imgsz
  int threads = 0;
  int stride = 1;
  std::string frames;
  std::vector<std::string> cameras;
  bool mot = false;
  bool force = false;
};

std::atomic<bool> g_interrupted{false};
extern "C" void OnSigint(int) { g_interrupted = true; }

// "A:B" -> {A, B}; "A:" -> {A, -1}.
std::pair<int, int> ParseFrameRange(const std::string& s) {
  const size_t colon = s.find(':');
  if (colon == std::string::npos) throw OptionError(fmt::format("--frames: expected A:B, got '{}'", s));
  try {
    const int a = colon == 0 ? 0 : std::stoi(s.substr(0, colon));
    const int b = colon + 1 == s.size() ? -1 : std::stoi(s.substr(colon + 1));
    return {a, b};
  } catch (const std::exception&) {
    throw OptionError(fmt::format("--frames: expected A:B with integers, got '{}'", s));
  }
}

void RunDetectCommand(const DetectCommandOptions& o) {
  const RigConfig config = LoadRigConfigOrDefault(
      o.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.config_path));
  DetectionOptions options;
  config.ReadSection("detection", &options);
  if (o.imgsz > 0) options.imgsz = o.imgsz;
  if (!o.layout.empty()) options.layout = o.layout;
  options.Check();
  MVTRACK_CHECK_OPTION(o.threads >= 0, "--threads: expected >= 0, got {}", o.threads);
  if (o.threads > 0) cv::setNumThreads(o.threads);

  const TrialFiles trial = DiscoverTrial(o.trial_dir);
  if (trial.videos.empty())
    throw DataError(fmt::format("{}: no video.<camera>.data.mp4 files", o.trial_dir));
  const ModelDescription model = DescribeOnnxModel(o.model_path, o.names_path);
  if (!model.static_input_size.empty() && o.imgsz > 0 &&
      model.static_input_size != cv::Size(o.imgsz, o.imgsz))
    MVTRACK_LOG_WARN("{} has a static {}x{} input; --imgsz {} is ignored", o.model_path,
                     model.static_input_size.width, model.static_input_size.height, o.imgsz);

  VideoDetectionOptions video_options;
  video_options.frame_stride = o.stride;
  if (!o.frames.empty()) std::tie(video_options.first_frame, video_options.end_frame) = ParseFrameRange(o.frames);
  video_options.checkpoint_interval_s = options.checkpoint_interval_s;
  video_options.output_class_names = MergedClassNames(model.class_names, config.scene);
  video_options.should_stop = [](int) { return g_interrupted.load(); };
  g_interrupted = false;
  const auto previous = std::signal(SIGINT, OnSigint);

  std::vector<std::string> broken;
  for (const auto& [camera, video] : trial.videos) {
    if (!o.cameras.empty() && std::find(o.cameras.begin(), o.cameras.end(), camera) == o.cameras.end())
      continue;
    const std::filesystem::path out = trial.DetectionsPath(camera);
    if (std::filesystem::exists(out) && !o.force) {
      // A kill between the output's rename and the checkpoint's removal leaves a stale one.
      std::filesystem::remove(CheckpointPath(out));
      std::cout << camera << ": " << out.filename().string() << " exists, skipped (--force reruns)\n";
      continue;
    }
    Detector detector(CreateOpenCvDnnBackend(o.model_path), model, options);
    video_options.progress_label = "detect " + camera;
    const VideoDetectionResult r = DetectVideo(video, out, detector, video_options);
    if (r.interrupted) {
      std::signal(SIGINT, previous);
      throw InputError(fmt::format("interrupted during camera {}: progress is kept in {}; run the "
                                   "same command again to continue", camera,
                                   CheckpointPath(out).string()));
    }
    std::cout << camera << ": " << r.frames_in_video << " frames (" << r.frames_detected
              << " detected now, " << r.frames_resumed << " resumed), "
              << r.detections.NumDetections() << " detections -> " << out.string() << "\n";
    if (o.mot) {
      const std::filesystem::path mot_path = out.string().substr(0, out.string().size() - 5) + ".mot.txt";
      WriteFileAtomically(mot_path, [&](std::ostream& s) { WriteMotDetections(s, r.detections); });
      std::cout << camera << ": MOTChallenge -> " << mot_path.string() << "\n";
    }
    if (r.broken_at_frame >= 0) broken.push_back(camera + ": " + r.broken_reason);
  }
  std::signal(SIGINT, previous);
  if (!broken.empty()) {
    std::string list;
    for (const auto& b : broken) list += "\n  " + b;
    throw DataError("broken videos (the frames before each break are written):" + list);
  }
}

}  // namespace

void SetupDetectCommand(CLI::App& app) {
  auto o = std::make_shared<DetectCommandOptions>();
  CLI::App* cmd = app.add_subcommand("detect", "Run a YOLO model (ONNX) over every camera's video of a trial");
  cmd->add_option("trial_dir", o->trial_dir, "Trial folder with video.<camera>.data.mp4 files")->required();
  cmd->add_option("--model,-m", o->model_path, "YOLO detector exported to ONNX")->required();
  cmd->add_option("--names", o->names_path, "Class names file (default: the model's metadata)");
  cmd->add_option("--config,-c", o->config_path, "Rig config YAML (default: built-in TSD)");
  cmd->add_option("--layout", o->layout,
                  "Output layout when the shape fits two: v8, v8-dfl, v5, end2end (default: config "
                  "detection.layout, auto)");
  cmd->add_option("--imgsz", o->imgsz, "Letterbox size (default: config detection.imgsz, 1280)");
  cmd->add_option("--threads", o->threads, "Inference threads (default: all cores)");
  cmd->add_option("--stride", o->stride, "Detect every K-th frame")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", o->frames, "Frame range A:B (B exclusive) for quick looks");
  cmd->add_option("--camera", o->cameras, "Only these cameras (repeatable)");
  cmd->add_flag("--mot", o->mot, "Also write MOTChallenge detections (<output>.mot.txt)");
  cmd->add_flag("--force", o->force, "Rerun cameras whose detections file exists");
  cmd->callback([o] { RunDetectCommand(*o); });
}

}  // namespace mvtrack
