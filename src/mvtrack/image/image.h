#pragma once
// Images as the modules exchange them: 8-bit BGR buffers (calibration pictures, the web UI's
// frames and backgrounds, the simulator's rendered videos), PNG encoding, and a camera's
// empty-scene background: the per-pixel temporal median of frames spread evenly over its
// video (conventions.md §10: a median, not the paper's mean, so a person who passes through
// disappears instead of leaving a ghost). OpenCV stays private to the .cc.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace mvtrack {

// 8-bit BGR image, row-major, 3 bytes per pixel.
struct ImageBgr8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bgr;
  bool empty() const { return width == 0 || height == 0; }
};

// Median of `num_frames` frames taken at evenly spaced positions (first to last) of the video.
// Throws FileError when the video cannot be opened or yields no frame. Frames that cannot be
// decoded are skipped; the median is over those read.
ImageBgr8 MedianBackground(const std::filesystem::path& video, int num_frames);

// Per-pixel, per-channel median of same-sized frames (the lower middle value for an even
// count). Throws DataError for no frames or frames of different sizes.
ImageBgr8 MedianOfFrames(const std::vector<ImageBgr8>& frames);

// Writes a PNG atomically; throws FileError on failure.
void WritePng(const std::filesystem::path& path, const ImageBgr8& image);
// PNG bytes (e.g. for an HTTP response).
std::vector<std::uint8_t> EncodePng(const ImageBgr8& image);

}  // namespace mvtrack
