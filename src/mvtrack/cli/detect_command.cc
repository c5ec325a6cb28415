// `mvtrack detect <trial-dir> --model <file>`: runs a YOLO model over every camera's video
// of a trial and writes `*.<camera>.yolodetections.yaml` (and MOTChallenge text with
// --mot). Resumable: Ctrl-C or a kill keeps a checkpoint; the next call continues.

#include <atomic>
#include <csignal>
#include <iostream>

#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/trial_detection.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

struct DetectCommandOptions {
  std::string trial_dir;
  std::string model_path;
  std::string names_path;
  std::string layout;  // empty: the config's detection.layout
  std::string letterbox;  // empty: the config's detection.letterbox
  int imgsz = 0;  // 0: the config's detection.imgsz
  int threads = 0;
  int camera_workers = 0;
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

// Restores the previous SIGINT handler when the run ends, however it ends.
class SigintHandler {
 public:
  SigintHandler() : previous_(std::signal(SIGINT, OnSigint)) { g_interrupted = false; }
  ~SigintHandler() { std::signal(SIGINT, previous_); }
  SigintHandler(const SigintHandler&) = delete;
  SigintHandler& operator=(const SigintHandler&) = delete;

 private:
  void (*previous_)(int);
};

void PrintCamera(const CameraDetectionOutcome& c) {
  if (c.skipped_existing) {
    std::cout << c.camera << ": " << c.output.filename().string() << " exists, skipped (--force reruns)\n";
    return;
  }
  const VideoDetectionResult& r = c.result;
  std::cout << c.camera << ": " << r.frames_in_video << " frames (" << r.frames_detected << " detected now, "
            << r.frames_resumed << " resumed), " << r.detections.NumDetections() << " detections -> "
            << c.output.string() << "\n";
  if (!r.unreadable_frames.empty()) std::cout << c.camera << ": " << r.SkippedSummary() << "\n";
  if (!c.mot_path.empty()) std::cout << c.camera << ": MOTChallenge -> " << c.mot_path.string() << "\n";
}

void RunDetectCommand(const DetectCommandOptions& o) {
  const RigConfig config = LoadConfigOption();
  DetectTrialOptions options;
  options.model_path = o.model_path;
  options.names_path = o.names_path;
  options.imgsz = o.imgsz;
  options.layout = o.layout;
  options.letterbox = o.letterbox;
  options.threads = o.threads;
  options.camera_workers = o.camera_workers;
  options.frame_stride = o.stride;
  if (!o.frames.empty()) std::tie(options.first_frame, options.end_frame) = ParseFrameRange(o.frames);
  options.cameras = o.cameras;
  options.force = o.force;
  options.write_mot = o.mot;
  options.should_stop = [] { return g_interrupted.load(); };
  options.on_camera = PrintCamera;
  const SigintHandler sigint;
  DetectTrial(config, o.trial_dir, options);
}

}  // namespace

void SetupDetectCommand(CLI::App& app) {
  auto o = std::make_shared<DetectCommandOptions>();
  CLI::App* cmd = app.add_subcommand("detect", "Run a YOLO model (ONNX) over every camera's video of a trial");
  cmd->add_option("trial_dir", o->trial_dir, "Trial folder with video.<camera>.data.mp4 files")->required();
  cmd->add_option("--model,-m", o->model_path, "YOLO detector exported to ONNX")->required();
  cmd->add_option("--names", o->names_path, "Class names file (default: the model's metadata)");
  AddConfigOption(cmd);
  cmd->add_option("--layout", o->layout,
                  "Output layout when the shape fits two: v8, v8-dfl, v5, end2end (default: config "
                  "detection.layout, auto)");
  cmd->add_option("--imgsz", o->imgsz, "Letterbox size (default: config detection.imgsz, 1280)");
  cmd->add_option("--letterbox", o->letterbox,
                  "rect: pad a frame only to the stride, as ultralytics' predictor (1280x720 at 640 runs at "
                  "640x384); square: to imgsz x imgsz (default: config detection.letterbox, rect)");
  cmd->add_option("--threads", o->threads, "Inference threads of each camera worker (default: cores / workers)");
  cmd->add_option("--camera-workers", o->camera_workers,
                  "Cameras detected at once (default: one per core, each on one inference thread)");
  cmd->add_option("--stride", o->stride, "Detect every K-th frame")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", o->frames, "Frame range A:B (B exclusive) for quick looks");
  cmd->add_option("--camera", o->cameras, "Only these cameras (repeatable)");
  cmd->add_flag("--mot", o->mot, "Also write MOTChallenge detections (<output>.mot.txt)");
  cmd->add_flag("--force", o->force, "Rerun cameras whose detections file exists");
  cmd->callback([o] { RunDetectCommand(*o); });
}

}  // namespace mvtrack
