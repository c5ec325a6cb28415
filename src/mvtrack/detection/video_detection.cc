#include "mvtrack/detection/video_detection.h"

#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include <unistd.h>

#include <opencv2/videoio.hpp>

#include "mvtrack/detection/detection_checkpoint.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {
namespace {

struct DecodedFrame {
  int frame = 0;
  cv::Mat letterboxed;
  LetterboxTransform transform;
};

// Bounded single-producer single-consumer queue; `Close` ends it.
class FrameQueue {
 public:
  explicit FrameQueue(size_t capacity) : capacity_(capacity) {}
  // False when the consumer has cancelled.
  bool Push(DecodedFrame f) {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return queue_.size() < capacity_ || cancelled_; });
    if (cancelled_) return false;
    queue_.push_back(std::move(f));
    cv_.notify_all();
    return true;
  }
  std::optional<DecodedFrame> Pop() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !queue_.empty() || closed_; });
    if (queue_.empty()) return std::nullopt;
    DecodedFrame f = std::move(queue_.front());
    queue_.pop_front();
    cv_.notify_all();
    return f;
  }
  void Close() { Set(&closed_); }
  void Cancel() { Set(&cancelled_); }
  bool cancelled() {
    std::lock_guard lock(mutex_);
    return cancelled_;
  }

 private:
  void Set(bool* flag) {
    std::lock_guard lock(mutex_);
    *flag = true;
    cv_.notify_all();
  }
  size_t capacity_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<DecodedFrame> queue_;
  bool closed_ = false;
  bool cancelled_ = false;
};

struct DecodeOutcome {
  int frames_seen = 0;
  int broken_at_frame = -1;
  std::string broken_reason;
};

// The decode thread: reads every frame up to the end, letterboxes those to detect (from
// `resume_from` on, on the stride), grabs the rest without conversion.
void DecodeLoop(cv::VideoCapture& capture, const Detector& detector, const VideoDetectionOptions& o,
                int resume_from, int expected_frames, FrameQueue& queue, DecodeOutcome& outcome) {
  cv::Mat frame;
  for (int f = 0; o.end_frame < 0 || f < o.end_frame; ++f) {
    const bool wanted = f >= resume_from && f >= o.first_frame && (f - o.first_frame) % o.frame_stride == 0;
    const bool ok = wanted ? capture.read(frame) : capture.grab();
    if (!ok || (wanted && frame.empty())) {
      if (expected_frames > 0 && f < expected_frames) {
        outcome.broken_at_frame = f;
        outcome.broken_reason = fmt::format("decoding failed at frame {} of {}", f, expected_frames);
      }
      break;
    }
    outcome.frames_seen = f + 1;
    if (!wanted) continue;
    DecodedFrame d;
    d.frame = f;
    d.transform = detector.LetterboxFor(frame.size());
    d.letterboxed = ApplyLetterbox(frame, d.transform);
    if (!queue.Push(std::move(d))) break;
  }
  queue.Close();
}

std::string SettingsKey(const VideoDetectionOptions& o, const std::filesystem::path& video) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(video, ec);
  return fmt::format("stride={} first={} end={} video_bytes={}", o.frame_stride, o.first_frame,
                     o.end_frame, ec ? 0 : size);
}

CameraDetections BuildDetections(const std::vector<CheckpointFrame>& records, int num_frames,
                                 const std::vector<std::string>& names) {
  CameraDetections out;
  out.frames.resize(num_frames);
  for (const CheckpointFrame& r : records) {
    if (r.frame >= num_frames) continue;
    for (const FrameDetection& d : r.detections) {
      const std::string name = d.class_id < static_cast<int>(names.size()) ? names[d.class_id]
                                                                          : std::to_string(d.class_id);
      out.frames[r.frame].push_back({out.InternClass(name), d.x_centre_px, d.y_centre_px,
                                     d.width_px, d.height_px, d.confidence});
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> MergedClassNames(const std::vector<std::string>& model_names,
                                          const SceneConfig& scene) {
  std::vector<std::string> out;
  for (const std::string& name : model_names) out.push_back(scene.MergedClassName(name));
  return out;
}

std::filesystem::path CheckpointPath(const std::filesystem::path& output_path) {
  return output_path.string() + ".partial";
}

VideoDetectionResult DetectVideo(const std::filesystem::path& video_path,
                                 const std::filesystem::path& output_path, Detector& detector,
                                 const VideoDetectionOptions& o) {
  MVTRACK_CHECK_OPTION(o.frame_stride >= 1, "--stride: expected >= 1, got {}", o.frame_stride);
  MVTRACK_CHECK_OPTION(o.first_frame >= 0 && (o.end_frame < 0 || o.end_frame > o.first_frame),
                       "--frames: expected A:B with 0 <= A < B, got {}:{}", o.first_frame, o.end_frame);
  // Fail before the work, not after it: an output the user made read-only (the folder's
  // writability shows when the checkpoint is created below).
  errno = 0;
  if (::access(output_path.c_str(), F_OK) == 0 && ::access(output_path.c_str(), W_OK) != 0)
    throw FileError(fmt::format("{}: cannot replace: {}", output_path.string(), std::strerror(errno)));
  cv::VideoCapture capture(video_path.string(), cv::CAP_FFMPEG);
  if (!capture.isOpened()) throw FileError(fmt::format("{}: cannot open the video", video_path.string()));
  const int expected = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_COUNT));

  const std::filesystem::path checkpoint = CheckpointPath(output_path);
  const std::string settings = SettingsKey(o, video_path);
  std::vector<CheckpointFrame> records = ReadDetectionCheckpoint(checkpoint, settings);
  VideoDetectionResult result;
  result.frames_resumed = static_cast<int>(records.size());
  const int resume_from = records.empty() ? 0 : records.back().frame + 1;
  if (!records.empty())
    MVTRACK_LOG_INFO("{}: resuming after frame {} ({} frames from {})", video_path.filename().string(),
                     records.back().frame, records.size(), checkpoint.string());
  DetectionCheckpointWriter writer(checkpoint, settings, records);

  const int last = o.end_frame > 0 ? (expected > 0 ? std::min(o.end_frame, expected) : o.end_frame) : expected;
  const int to_detect = last > resume_from ? (last - std::max(resume_from, o.first_frame) + o.frame_stride - 1) / o.frame_stride : 0;
  ProgressReporter progress(o.progress_label, std::max(to_detect, 0));

  FrameQueue queue(static_cast<size_t>(std::max(o.queue_frames, 1)));
  DecodeOutcome outcome;
  std::thread decoder([&] {
    DecodeLoop(capture, detector, o, resume_from, expected, queue, outcome);
  });
  Timer since_flush;
  try {
    while (std::optional<DecodedFrame> f = queue.Pop()) {
      CheckpointFrame record{f->frame, detector.DetectLetterboxed(f->letterboxed, f->transform)};
      writer.Append(record);
      records.push_back(std::move(record));
      ++result.frames_detected;
      progress.Update(result.frames_detected);
      if (since_flush.ElapsedSeconds() >= o.checkpoint_interval_s) {
        writer.Flush();
        since_flush.Restart();
      }
      if (o.should_stop && o.should_stop(result.frames_detected)) {
        result.interrupted = true;
        break;
      }
    }
  } catch (...) {
    queue.Cancel();
    decoder.join();
    writer.Flush();
    throw;
  }
  queue.Cancel();
  decoder.join();
  writer.Flush();
  if (result.interrupted) return result;
  progress.Finish();

  result.frames_in_video = outcome.frames_seen;
  result.broken_at_frame = outcome.broken_at_frame;
  result.broken_reason = outcome.broken_reason;
  const std::vector<std::string>& names =
      o.output_class_names.empty() ? detector.class_names() : o.output_class_names;
  result.detections = BuildDetections(records, outcome.frames_seen, names);
  WriteFileAtomically(output_path, [&](std::ostream& out) { WriteTsdDetections(out, result.detections); });
  std::error_code ec;
  std::filesystem::remove(checkpoint, ec);
  if (ec)  // the output is complete; the next run removes the stale checkpoint
    MVTRACK_LOG_WARN("{}: cannot remove the checkpoint: {}", checkpoint.string(), ec.message());
  if (result.broken_at_frame >= 0)
    MVTRACK_LOG_WARN("{}: {}; the {} frames before it are kept in {}", video_path.string(),
                     result.broken_reason, result.broken_at_frame, output_path.string());
  return result;
}

}  // namespace mvtrack
