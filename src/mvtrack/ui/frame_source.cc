#include "mvtrack/ui/frame_source.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "mvtrack/ui/web_server.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

// The frame index of the picture just grabbed, from its timestamp; -1 without one.
int TimestampFrame(cv::VideoCapture& capture, double fps) {
  const double ms = capture.get(cv::CAP_PROP_POS_MSEC);
  if (!(fps > 0.0) || !(ms >= 0.0) || ms > 1e12) return -1;
  return static_cast<int>(std::llround(ms * fps / 1000.0));
}

std::string EncodeJpeg(const cv::Mat& image, int quality) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
    throw InternalError("cannot encode a JPEG");
  return std::string(bytes.begin(), bytes.end());
}

cv::Mat AsMat(const ImageBgr8& image) {
  return cv::Mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
}

}  // namespace

struct FrameSource::Capture {
  cv::VideoCapture capture;
  double fps = 0.0;
  int next_frame = 0;          // the frame the next grab() returns
  bool position_known = true;  // false after a seek, until a picture's timestamp tells
};

void FrameSourceOptions::Check() const {
  MVTRACK_CHECK_OPTION(cache_frames >= 1, "viewer.frames.cache_frames must be >= 1, got {}", cache_frames);
  MVTRACK_CHECK_OPTION(jpeg_quality >= 1 && jpeg_quality <= 100,
                       "viewer.frames.jpeg_quality must be in 1..100, got {}", jpeg_quality);
  MVTRACK_CHECK_OPTION(max_forward_skip >= 0, "viewer.frames.max_forward_skip must be >= 0");
}

FrameSource::FrameSource(const std::filesystem::path& video, const FrameSourceOptions& options)
    : options_(options), is_video_(true), video_(video), capture_(std::make_unique<Capture>()) {
  options_.Check();
  if (!capture_->capture.open(video.string(), cv::CAP_FFMPEG))
    throw FileError(fmt::format("{}: cannot open the video", video.string()));
  num_frames_ = static_cast<int>(capture_->capture.get(cv::CAP_PROP_FRAME_COUNT));
  capture_->fps = capture_->capture.get(cv::CAP_PROP_FPS);
  width_ = static_cast<int>(capture_->capture.get(cv::CAP_PROP_FRAME_WIDTH));
  height_ = static_cast<int>(capture_->capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (num_frames_ <= 0 || width_ <= 0 || height_ <= 0)
    throw FileError(fmt::format("{}: the video has no frames", video.string()));
}

FrameSource::FrameSource(const ImageBgr8& still, const FrameSourceOptions& options)
    : options_(options), is_video_(false), width_(still.width), height_(still.height) {
  options_.Check();
  MVTRACK_CHECK(!still.empty());
  still_jpeg_ = EncodeJpeg(AsMat(still), options_.jpeg_quality);
}

FrameSource::~FrameSource() = default;

ImageBgr8 FrameSource::DecodeLocked(int frame) {
  if (frame < 0 || frame >= num_frames_)
    throw NotFoundError(fmt::format("{}: no frame {} (the video has {})", video_.filename().string(), frame,
                                    num_frames_));
  Capture& c = *capture_;
  const auto unreadable = [&] {
    return FileError(fmt::format("{}: frame {} cannot be decoded (corrupt or missing in the file)", video_.string(),
                                 frame));
  };
  if (!c.position_known || frame < c.next_frame || frame - c.next_frame > options_.max_forward_skip) {
    c.capture.set(cv::CAP_PROP_POS_FRAMES, frame);
    c.position_known = false;
    ++stats_.seeks;
  }
  // Playback and short jumps read on; a seek lands at or before `frame`. Bounded: a seek
  // lands within OpenCV's own look-back, reading on within max_forward_skip.
  for (int step = 0; step <= options_.max_forward_skip + 64; ++step) {
    if (!c.capture.grab()) {
      // After a seek the failed frame may lie before `frame` (OpenCV's seek stops at a corrupt
      // one): read on until a picture's timestamp tells. Reading on, this frame failed or an
      // earlier one did, and the count stays exact.
      if (c.position_known && ++c.next_frame > frame) throw unreadable();
      continue;
    }
    int at = c.position_known ? c.next_frame : TimestampFrame(c.capture, c.fps);
    if (at < 0 || at >= num_frames_) at = frame;  // no usable timestamp: trust the seek
    c.next_frame = at + 1;
    c.position_known = true;
    if (at > frame) throw unreadable();  // the decoder passed over it
    if (at < frame) continue;
    cv::Mat mat;
    if (!c.capture.retrieve(mat) || mat.empty() || mat.type() != CV_8UC3) throw unreadable();
    ++stats_.decoded;
    ImageBgr8 image;
    image.width = mat.cols;
    image.height = mat.rows;
    image.bgr.assign(mat.data, mat.data + mat.total() * mat.elemSize());
    return image;
  }
  c.position_known = false;
  throw unreadable();
}

ImageBgr8 FrameSource::Decode(int frame) {
  const std::lock_guard<std::mutex> lock(mutex_);
  MVTRACK_CHECK(is_video_);
  return DecodeLocked(frame);
}

std::string FrameSource::Jpeg(int frame) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.requests;
  if (!is_video_) return still_jpeg_;
  if (const auto it = index_.find(frame); it != index_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second);
    ++stats_.cache_hits;
    return it->second->second;
  }
  std::string jpeg;
  try {
    jpeg = EncodeJpeg(AsMat(DecodeLocked(frame)), options_.jpeg_quality);
  } catch (const FileError& e) {  // NotFoundError (outside the video) propagates
    ++stats_.unreadable;
    if (std::find(unreadable_.begin(), unreadable_.end(), frame) == unreadable_.end()) {
      unreadable_.push_back(frame);
      MVTRACK_LOG_WARN("{}; showing a placeholder", e.what());
    }
    jpeg = PlaceholderJpeg(fmt::format("frame {}: cannot be decoded", frame));
  }
  lru_.emplace_front(frame, jpeg);
  index_[frame] = lru_.begin();
  while (static_cast<int>(lru_.size()) > options_.cache_frames) {
    index_.erase(lru_.back().first);
    lru_.pop_back();
  }
  return jpeg;
}

std::string FrameSource::PlaceholderJpeg(const std::string& line) const {
  cv::Mat image(std::max(height_, 1), std::max(width_, 1), CV_8UC3, cv::Scalar(40, 40, 40));
  const double scale = std::max(0.4, width_ / 900.0);
  int baseline = 0;
  const cv::Size text = cv::getTextSize(line, cv::FONT_HERSHEY_SIMPLEX, scale, 2, &baseline);
  cv::putText(image, line, cv::Point(std::max(0, (image.cols - text.width) / 2), (image.rows + text.height) / 2),
              cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(230, 230, 230), 2, cv::LINE_AA);
  return EncodeJpeg(image, options_.jpeg_quality);
}

std::vector<int> FrameSource::unreadable_frames() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return unreadable_;
}

FrameSourceStats FrameSource::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace mvtrack
