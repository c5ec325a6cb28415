#include "mvtrack/pipeline/trial_detection.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/core.hpp>

#include "mvtrack/detection/detector.h"
#include "mvtrack/detection/detector_backend.h"
#include "mvtrack/io/mot.h"
#include "mvtrack/pipeline/stage_stamp.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

namespace fs = std::filesystem;

void DetectTrialOptions::Check() const {
  MVTRACK_CHECK_OPTION(threads >= 0, "--threads: expected >= 0, got {}", threads);
  MVTRACK_CHECK_OPTION(camera_workers >= 0, "--camera-workers: expected >= 0, got {}", camera_workers);
  MVTRACK_CHECK_OPTION(frame_stride >= 1, "--stride: expected >= 1, got {}", frame_stride);
}

namespace {

// OpenCV's thread count (process-wide) for a scope: the caller's comes back after it.
class ScopedOpenCvThreads {
 public:
  explicit ScopedOpenCvThreads(int threads) : previous_(cv::getNumThreads()) { cv::setNumThreads(threads); }
  ~ScopedOpenCvThreads() { cv::setNumThreads(previous_); }
  ScopedOpenCvThreads(const ScopedOpenCvThreads&) = delete;
  ScopedOpenCvThreads& operator=(const ScopedOpenCvThreads&) = delete;

 private:
  int previous_;
};

// The cameras to detect, longest video first (so that the last to finish is a short one).
std::vector<std::pair<std::string, fs::path>> LongestFirst(std::vector<std::pair<std::string, fs::path>> videos) {
  std::vector<std::pair<uintmax_t, size_t>> order;
  for (size_t i = 0; i < videos.size(); ++i) {
    std::error_code ec;
    const uintmax_t bytes = fs::file_size(videos[i].second, ec);
    order.emplace_back(ec ? 0 : bytes, i);
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::pair<std::string, fs::path>> out;
  for (const auto& [bytes, i] : order) out.push_back(videos[i]);
  return out;
}

DetectTrialReport DetectCameras(const RigConfig& config, const TrialFiles& trial, const DetectTrialOptions& o) {
  o.Check();
  DetectionOptions options = config.Read<DetectionOptions>();
  if (o.imgsz > 0) options.imgsz = o.imgsz;
  if (!o.layout.empty()) options.layout = o.layout;
  if (!o.letterbox.empty()) {
    const std::optional<LetterboxMode> letterbox = EnumFromString<LetterboxMode>(o.letterbox);
    if (!letterbox)
      throw OptionError(fmt::format("--letterbox: expected {}, got '{}'", EnumNameList<LetterboxMode>(), o.letterbox));
    options.letterbox = *letterbox;
  }
  options.Check();
  const ModelDescription model = DescribeOnnxModel(o.model_path, o.names_path);
  if (!model.static_input_size.empty() && o.imgsz > 0 && model.static_input_size != cv::Size(o.imgsz, o.imgsz))
    MVTRACK_LOG_WARN("{} has a static {}x{} input; --imgsz {} is ignored", o.model_path.string(),
                     model.static_input_size.width, model.static_input_size.height, o.imgsz);
  VideoDetectionOptions video_options;
  video_options.frame_stride = o.frame_stride;
  video_options.first_frame = o.first_frame;
  video_options.end_frame = o.end_frame;
  video_options.checkpoint_interval_s = options.checkpoint_interval_s;
  video_options.output_class_names = MergedClassNames(model.class_names, config.scene);
  video_options.restart = o.force;
  const std::string record = DetectionRecord(model, options);

  // Cameras already done are told first; the rest run on the workers.
  std::vector<CameraDetectionOutcome> outcomes;
  std::vector<std::pair<std::string, fs::path>> to_run;
  for (const auto& [camera, video] : trial.videos) {
    if (!o.cameras.empty() && std::find(o.cameras.begin(), o.cameras.end(), camera) == o.cameras.end()) continue;
    CameraDetectionOutcome outcome;
    outcome.camera = camera;
    outcome.output = trial.DetectionsPath(camera);
    if (!fs::exists(outcome.output) || o.force) {
      to_run.emplace_back(camera, video);
      continue;
    }
    // Complete (files appear only when a camera is done). One trial, one model: a camera
    // detected with another model or settings is not kept quietly.
    if (const std::string earlier = RecordedDetectionSettings(outcome.output); !earlier.empty() && earlier != record)
      throw InputError(fmt::format("{}: detected with another model or detection settings ({}; this run: {}); run "
                                   "with --force to detect every camera again with this one",
                                   outcome.output.string(), earlier, record));
    // Stale when a kill came right after the rename; a read-only folder keeps it (harmless).
    std::error_code ec;
    if (fs::remove(CheckpointPath(outcome.output), ec); ec)
      MVTRACK_LOG_WARN("{}: cannot remove the stale checkpoint: {}", CheckpointPath(outcome.output).string(),
                       ec.message());
    outcome.skipped_existing = true;
    if (o.on_camera) o.on_camera(outcome);
    outcomes.push_back(std::move(outcome));
  }
  to_run = LongestFirst(std::move(to_run));

  // One camera per core, each inference on one thread, keeps both cores busy with no
  // synchronisation inside a layer (docs/detection_runtime.md compares the two schedules).
  const int cores = std::max(1, cv::getNumberOfCPUs());
  const int workers = std::clamp(o.camera_workers > 0 ? o.camera_workers : cores, 1,
                                 std::max(1, static_cast<int>(to_run.size())));
  const ScopedOpenCvThreads inference_threads(o.threads > 0 ? o.threads : std::max(1, cores / workers));
  if (!to_run.empty())
    MVTRACK_LOG_INFO("detect: {} camera(s) on {} worker(s), {} inference thread(s) each", to_run.size(), workers,
                     cv::getNumThreads());

  std::mutex mutex;  // guards what follows and the on_camera calls
  std::vector<CameraDetectionOutcome> ran(to_run.size());
  std::vector<bool> done(to_run.size(), false);
  std::string unreadable_videos;
  std::exception_ptr error;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  auto work = [&] {
    try {
      Detector detector(CreateOpenCvDnnBackend(o.model_path), model, options);
      for (size_t i = next++; i < to_run.size() && !stop; i = next++) {
        CameraDetectionOutcome& outcome = ran[i];
        outcome.camera = to_run[i].first;
        outcome.output = trial.DetectionsPath(outcome.camera);
        VideoDetectionOptions v = video_options;
        v.progress_label = "detect " + outcome.camera;
        v.should_stop = [&](int) { return stop || (o.should_stop && o.should_stop()); };
        try {
          outcome.result = DetectVideo(to_run[i].second, outcome.output, detector, v);
        } catch (const UnreadableVideoError& e) {  // the other cameras go on
          MVTRACK_LOG_ERROR("{}", e.what());
          const std::lock_guard lock(mutex);
          unreadable_videos += fmt::format("\n  {}: {}", outcome.camera, e.what());
          continue;
        }
        if (outcome.result.interrupted) {
          stop = true;
          continue;
        }
        if (o.write_mot) {
          const std::string out = outcome.output.string();
          outcome.mot_path = out.substr(0, out.size() - 5) + ".mot.txt";
          WriteFileAtomically(outcome.mot_path,
                              [&](std::ostream& s) { WriteMotDetections(s, outcome.result.detections); });
        }
        const std::lock_guard lock(mutex);
        done[i] = true;
        if (o.on_camera) o.on_camera(outcome);
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < workers; ++t) threads.emplace_back(work);
  if (!to_run.empty()) work();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  for (size_t i = 0; i < to_run.size(); ++i) {
    if (ran[i].result.interrupted)
      throw InputError(fmt::format("interrupted during camera {}: progress is kept in {}; run the same command "
                                   "again to continue", ran[i].camera, CheckpointPath(ran[i].output).string()));
  }

  DetectTrialReport report;
  report.cameras = std::move(outcomes);
  for (size_t i = 0; i < to_run.size(); ++i) {
    if (!done[i]) continue;
    report.total_detections += static_cast<int>(ran[i].result.detections.NumDetections());
    report.skipped_frames += static_cast<int>(ran[i].result.SkippedFrames().size());
    report.cameras.push_back(std::move(ran[i]));
  }
  if (!unreadable_videos.empty())
    throw DataError("unreadable videos (the other cameras' detections are written):" + unreadable_videos);
  return report;
}

}  // namespace

DetectTrialReport DetectTrial(const RigConfig& config, const fs::path& trial_dir, const DetectTrialOptions& options) {
  const TrialFiles trial = DiscoverTrial(trial_dir);
  if (trial.videos.empty()) throw DataError(fmt::format("{}: no video.<camera>.data.mp4 files", trial_dir.string()));
  return DetectCameras(config, trial, options);
}

int DetectTrialFolder(const RigConfig& config, const TrialFiles& trial, const fs::path& model_path,
                      const fs::path& names_path) {
  RemoveStageSummary(trial.dir, "detect");
  const Timer timer;
  DetectTrialOptions options;
  options.model_path = model_path;
  options.names_path = names_path;
  const DetectTrialReport report = DetectCameras(config, trial, options);
  StageSummary summary = {{"detections", std::to_string(report.total_detections)},
                          {"skipped_frames", std::to_string(report.skipped_frames)},
                          {"seconds", fmt::format("{:.3f}", timer.ElapsedSeconds())}};
  for (const CameraDetectionOutcome& c : report.cameras)
    if (!c.result.SkippedFrames().empty()) summary["skipped_frames." + c.camera] = c.result.SkippedSummary();
  WriteStageSummary(trial.dir, "detect", summary);
  return report.total_detections;
}

}  // namespace mvtrack
