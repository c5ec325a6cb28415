#pragma once
// The pictures `mvtrack view` shows for one camera: frames decoded on demand from the
// camera's video, or one still image (the background canvas) when the trial has no video.
// Frames are served as JPEG; a small LRU cache keeps recent ones, and playback (the next
// frame, or a few frames ahead) reads on without seeking. A frame that cannot be decoded
// (a corrupt or missing part of the file) is served as a placeholder picture that says so,
// logged once, and the frames around it are served as usual: reading on counts a failed
// frame as passed, and after a seek the picture's timestamp says which frame it is (OpenCV's
// own seek counts only the frames it decoded). Thread-safe (one mutex). OpenCV stays private
// to the .cc.

#include <cstdint>
#include <filesystem>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "mvtrack/image/image.h"

namespace mvtrack {

struct FrameSourceOptions {
  int cache_frames = 64;          // JPEGs kept per camera
  int jpeg_quality = 82;          // 1..100
  int max_forward_skip = 48;      // read on (without decoding to JPEG) instead of seeking
  template <typename V>
  void VisitFields(V& v) {
    v("cache_frames", cache_frames, "JPEG frames kept per camera");
    v("jpeg_quality", jpeg_quality, "JPEG quality 1..100");
    v("max_forward_skip", max_forward_skip, "frames read on instead of seeking [frames]");
  }
  // Throws OptionError for a cache below 1, a quality outside 1..100, a negative skip.
  void Check() const;
};

struct FrameSourceStats {
  int64_t requests = 0;
  int64_t cache_hits = 0;
  int64_t decoded = 0;  // frames decoded to an image (not counting those skipped over)
  int64_t seeks = 0;
  int64_t unreadable = 0;  // requests answered with the placeholder of an undecodable frame
};

class FrameSource {
 public:
  // Frames of `video`. Throws FileError when OpenCV cannot open it or it has no frame.
  FrameSource(const std::filesystem::path& video, const FrameSourceOptions& options);
  // The same `still` for every frame (a trial without this camera's video).
  FrameSource(const ImageBgr8& still, const FrameSourceOptions& options);
  ~FrameSource();
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;

  bool is_video() const { return is_video_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int num_frames() const { return num_frames_; }  // 0 for a still

  // JPEG of frame `frame` (any frame for a still); the placeholder "frame N: cannot be
  // decoded" for a frame inside the video that does not decode. Throws NotFoundError
  // (ui/web_server.h) for a frame outside the video.
  std::string Jpeg(int frame);
  // The decoded frame itself (uncached), for tests and tools. Throws NotFoundError as Jpeg,
  // and FileError naming the video and the frame when it cannot be decoded.
  ImageBgr8 Decode(int frame);
  // A dark picture of this source's size with `line` written on it, as JPEG.
  std::string PlaceholderJpeg(const std::string& line) const;

  // Frames that failed to decode so far, in the order met.
  std::vector<int> unreadable_frames() const;
  FrameSourceStats stats() const;

 private:
  struct Capture;
  ImageBgr8 DecodeLocked(int frame);

  FrameSourceOptions options_;
  bool is_video_ = false;
  int width_ = 0;
  int height_ = 0;
  int num_frames_ = 0;
  std::filesystem::path video_;
  std::unique_ptr<Capture> capture_;
  std::string still_jpeg_;
  mutable std::mutex mutex_;
  // LRU: most recent at the front.
  std::list<std::pair<int, std::string>> lru_;
  std::unordered_map<int, std::list<std::pair<int, std::string>>::iterator> index_;
  std::vector<int> unreadable_;
  FrameSourceStats stats_;
};

}  // namespace mvtrack
