#include "mvtrack/detection/video_detection.h"

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <fstream>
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

constexpr char kRecordPrefix[] = "# mvtrack detect model: ";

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
  int frames_seen = 0;  // one past the last frame decoded
  std::vector<int> unreadable;  // frames before frames_seen that could not be decoded
  std::exception_ptr error;     // thrown in the decode thread
};

// The frame index of the picture just grabbed, from its timestamp (the container's, as OpenCV
// seeks by it); -1 when the stream has none.
int TimestampFrame(cv::VideoCapture& capture, double fps) {
  const double ms = capture.get(cv::CAP_PROP_POS_MSEC);
  if (!(fps > 0.0) || !(ms >= 0.0) || ms > 1e12) return -1;
  return static_cast<int>(std::llround(ms * fps / 1000.0));
}

// The decode thread: grabs every frame up to the end, letterboxes those to detect (from
// `resume_from` on, on the stride). A frame that fails to decode is skipped and counted:
// FFmpeg's decoders drop one corrupt packet per failed grab, and the next good picture's
// timestamp confirms (or widens) the gap. Failures go on to the container's frame count;
// past it, or without one, a failure is the end of the video.
void DecodeLoop(cv::VideoCapture& capture, const Detector& detector, const VideoDetectionOptions& o,
                int resume_from, int expected_frames, FrameQueue& queue, DecodeOutcome& outcome) {
  try {
    const double fps = capture.get(cv::CAP_PROP_FPS);
    cv::Mat frame;
    int next = 0;      // the frame a grab returns when nothing fails
    int failures = 0;  // failed grabs since the last good one
    int last_good = -1, last_stamp = -1;
    while (o.end_frame < 0 || next + failures < o.end_frame) {
      if (!capture.grab()) {
        if (next + ++failures >= expected_frames) break;  // the end, or the cut end of a short video
        continue;
      }
      int f = next + failures;
      const int stamp = TimestampFrame(capture, fps);
      if (failures > 0 && last_good >= 0 && last_stamp >= 0 && stamp > last_stamp &&
          (expected_frames <= 0 || last_good + (stamp - last_stamp) < expected_frames))
        f = std::max(f, last_good + (stamp - last_stamp));
      if (o.end_frame >= 0 && f >= o.end_frame) break;
      for (int g = next; g < f; ++g) outcome.unreadable.push_back(g);
      failures = 0;
      last_good = f;
      last_stamp = stamp;
      next = f + 1;
      outcome.frames_seen = next;
      const bool wanted = f >= resume_from && f >= o.first_frame && (f - o.first_frame) % o.frame_stride == 0;
      if (!wanted) continue;
      if (!capture.retrieve(frame) || frame.empty()) {
        outcome.unreadable.push_back(f);
        continue;
      }
      DecodedFrame d;
      d.frame = f;
      d.transform = detector.LetterboxFor(frame.size());
      d.letterboxed = ApplyLetterbox(frame, d.transform);
      if (!queue.Push(std::move(d))) break;
    }
  } catch (...) {
    outcome.error = std::current_exception();
  }
  queue.Close();
}

// Whether each packet (frame, in decode order) is a key frame: a demux-only pass (OpenCV's
// raw mode), empty when the video cannot be read that way.
std::vector<bool> KeyFrameFlags(const std::filesystem::path& video) {
  cv::VideoCapture raw;
  std::vector<bool> flags;
  if (!raw.open(video.string(), cv::CAP_FFMPEG, {cv::CAP_PROP_FORMAT, -1})) return flags;
  cv::Mat packet;
  while (raw.read(packet)) flags.push_back(raw.get(cv::CAP_PROP_LRF_HAS_KEY_FRAME) != 0.0);
  return flags;
}

// The decoded frames after an unreadable one and before the next key frame.
std::vector<int> PredictedFromLostFrames(const std::filesystem::path& video, const std::vector<int>& unreadable,
                                         int frames_seen) {
  const std::vector<bool> key = KeyFrameFlags(video);
  if (key.empty()) {
    MVTRACK_LOG_WARN("{}: cannot read its key frames; the frames decoded after an unreadable one are kept",
                     video.string());
    return {};
  }
  std::vector<int> damaged;
  bool lost_reference = false;
  size_t u = 0;
  for (int f = 0; f < frames_seen; ++f) {
    const bool lost = u < unreadable.size() && unreadable[u] == f;
    if (lost) {
      ++u;
      lost_reference = true;
    } else if (static_cast<size_t>(f) < key.size() && key[f]) {
      lost_reference = false;
    } else if (lost_reference) {
      damaged.push_back(f);
    }
  }
  return damaged;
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

std::string FormatFrameRanges(const std::vector<int>& frames, size_t max_ranges) {
  std::string out;
  size_t ranges = 0;
  for (size_t i = 0; i < frames.size();) {
    size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (ranges == max_ranges) return out + fmt::format(", … ({} more frames)", frames.size() - i);
    out += fmt::format("{}{}", ranges ? ", " : "", frames[i]);
    if (j > i) out += fmt::format("-{}", frames[j]);
    ++ranges;
    i = j + 1;
  }
  return out;
}

std::vector<int> VideoDetectionResult::SkippedFrames() const {
  std::vector<int> out = unreadable_frames;
  out.insert(out.end(), damaged_frames.begin(), damaged_frames.end());
  std::sort(out.begin(), out.end());
  return out;
}

std::string VideoDetectionResult::SkippedSummary() const {
  if (unreadable_frames.empty() && damaged_frames.empty()) return "";
  std::string s = fmt::format("{} of {} frames skipped: {} could not be decoded ({})",
                              unreadable_frames.size() + damaged_frames.size(), frames_in_video,
                              unreadable_frames.size(), FormatFrameRanges(unreadable_frames));
  if (!damaged_frames.empty())
    s += fmt::format(", {} decoded from damaged data ({})", damaged_frames.size(), FormatFrameRanges(damaged_frames));
  if (ends_early_at_frame >= 0) s += fmt::format("; the video ends at frame {}", ends_early_at_frame);
  return s;
}

std::string RecordedDetectionSettings(const std::filesystem::path& detections_path) {
  std::ifstream in(detections_path);
  std::string line;
  while (std::getline(in, line) && line.rfind("#", 0) == 0) {
    if (line.rfind(kRecordPrefix, 0) != 0) continue;
    const size_t at = line.find("fingerprint="), input = line.find(" input=");
    if (at != std::string::npos) return line.substr(at, input == std::string::npos ? std::string::npos : input - at);
  }
  return "";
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
  if (!capture.isOpened())
    throw UnreadableVideoError(fmt::format("{}: cannot open the video (missing, cut before its index, or not a "
                                           "video FFmpeg reads)", video_path.string()));
  const int expected = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_COUNT));
  const cv::Size frame_size(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)),
                            static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT)));
  detector.PrepareFor(frame_size);  // before the decode thread letterboxes for it
  VideoDetectionResult result;
  const LetterboxTransform input = detector.LetterboxFor(frame_size.empty() ? cv::Size(1, 1) : frame_size);
  result.record = fmt::format("{} input={}x{}", detector.Record(), input.width_px, input.height_px);

  const std::filesystem::path checkpoint = CheckpointPath(output_path);
  const std::string settings = SettingsKey(o, video_path) + " " + result.record;
  if (const std::string earlier = ReadDetectionCheckpointSettings(checkpoint); !o.restart && !earlier.empty()) {
    const size_t at = earlier.find("fingerprint=");
    if (at != std::string::npos && earlier.substr(at) != result.record)
      throw InputError(fmt::format(
          "{}: the detections so far were made with another model or detection settings ({}; this run: {}). "
          "Run with the same model and detection settings to resume, or with --force to start this camera over",
          checkpoint.string(), earlier.substr(at), result.record));
  }
  std::vector<CheckpointFrame> records = ReadDetectionCheckpoint(checkpoint, settings);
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

  if (outcome.error) std::rethrow_exception(outcome.error);
  if (outcome.frames_seen == 0)
    throw UnreadableVideoError(fmt::format("{}: no frame could be decoded{}", video_path.string(),
                                           expected > 0 ? fmt::format(" (the file says {})", expected) : ""));
  // The output covers the video's stated length: frames it lacks at the end are unreadable too,
  // so that every camera of the trial keeps the same frame count.
  const int stated_end = expected > 0 ? (o.end_frame > 0 ? std::min(o.end_frame, expected) : expected) : 0;
  result.frames_in_video = std::max(outcome.frames_seen, stated_end);
  result.unreadable_frames = std::move(outcome.unreadable);
  if (outcome.frames_seen < stated_end) {
    result.ends_early_at_frame = outcome.frames_seen;
    for (int f = outcome.frames_seen; f < stated_end; ++f) result.unreadable_frames.push_back(f);
  }
  if (!result.unreadable_frames.empty())
    result.damaged_frames = PredictedFromLostFrames(video_path, result.unreadable_frames, outcome.frames_seen);
  // A file cut through its last picture still decodes it, partly: the frame at the cut goes too.
  if (result.ends_early_at_frame > 0 && (result.damaged_frames.empty() || result.damaged_frames.back() !=
                                                                              result.ends_early_at_frame - 1) &&
      std::find(result.unreadable_frames.begin(), result.unreadable_frames.end(), result.ends_early_at_frame - 1) ==
          result.unreadable_frames.end())
    result.damaged_frames.push_back(result.ends_early_at_frame - 1);
  const std::vector<std::string>& names =
      o.output_class_names.empty() ? detector.class_names() : o.output_class_names;
  result.detections = BuildDetections(records, result.frames_in_video, names);
  for (const int f : result.damaged_frames) result.detections.frames[f].clear();
  WriteFileAtomically(output_path, [&](std::ostream& out) {
    // YAML comments: readers skip them; a person (and a later run) sees the model and settings, and
    // why frames are empty.
    if (!result.unreadable_frames.empty())
      out << "# mvtrack detect: " << result.SkippedSummary() << " in " << video_path.filename().string()
          << "; written as []\n";
    out << kRecordPrefix << std::filesystem::path(detector.model().source).filename().string() << " "
        << result.record << "\n";
    WriteTsdDetections(out, result.detections);
  });
  std::error_code ec;
  std::filesystem::remove(checkpoint, ec);
  if (ec)  // the output is complete; the next run removes the stale checkpoint
    MVTRACK_LOG_WARN("{}: cannot remove the checkpoint: {}", checkpoint.string(), ec.message());
  if (!result.unreadable_frames.empty())
    MVTRACK_LOG_WARN("{}: {}; they are written without detections ([]) in {}", video_path.string(),
                     result.SkippedSummary(), output_path.string());
  return result;
}

}  // namespace mvtrack
