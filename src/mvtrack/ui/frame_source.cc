#include "mvtrack/ui/frame_source.h"

#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "mvtrack/ui/web_server.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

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
  int next_frame = 0;  // the frame the next read() returns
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
  if (frame < c.next_frame || frame - c.next_frame > options_.max_forward_skip) {
    c.capture.set(cv::CAP_PROP_POS_FRAMES, frame);
    c.next_frame = frame;
    ++stats_.seeks;
  }
  while (c.next_frame < frame) {  // playback and short jumps: read on
    if (!c.capture.grab()) break;
    ++c.next_frame;
  }
  cv::Mat mat;
  if (c.next_frame != frame || !c.capture.read(mat) || mat.empty() || mat.type() != CV_8UC3) {
    c.next_frame = num_frames_;  // unknown position: the next request seeks
    throw FileError(fmt::format("{}: cannot decode frame {}", video_.string(), frame));
  }
  ++c.next_frame;
  ++stats_.decoded;
  ImageBgr8 image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.bgr.assign(mat.data, mat.data + mat.total() * mat.elemSize());
  return image;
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
  std::string jpeg = EncodeJpeg(AsMat(DecodeLocked(frame)), options_.jpeg_quality);
  lru_.emplace_front(frame, jpeg);
  index_[frame] = lru_.begin();
  while (static_cast<int>(lru_.size()) > options_.cache_frames) {
    index_.erase(lru_.back().first);
    lru_.pop_back();
  }
  return jpeg;
}

FrameSourceStats FrameSource::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace mvtrack
