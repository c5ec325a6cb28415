#include "mvtrack/image/image.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ostream>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

ImageBgr8 FromMat(const cv::Mat& bgr) {
  ImageBgr8 image;
  image.width = bgr.cols;
  image.height = bgr.rows;
  image.bgr.resize(static_cast<size_t>(bgr.cols) * bgr.rows * 3);
  for (int r = 0; r < bgr.rows; ++r) std::memcpy(image.bgr.data() + static_cast<size_t>(r) * bgr.cols * 3, bgr.ptr(r), bgr.cols * 3);
  return image;
}

}  // namespace

ImageBgr8 MedianOfFrames(const std::vector<ImageBgr8>& frames) {
  if (frames.empty()) throw DataError("median background: no frames");
  const ImageBgr8& first = frames.front();
  for (const ImageBgr8& f : frames)
    if (f.width != first.width || f.height != first.height)
      throw DataError(fmt::format("median background: frames of different sizes ({}x{} and {}x{})", first.width,
                                  first.height, f.width, f.height));
  ImageBgr8 out;
  out.width = first.width;
  out.height = first.height;
  out.bgr.resize(first.bgr.size());
  std::vector<std::uint8_t> values(frames.size());
  const size_t middle = (frames.size() - 1) / 2;
  for (size_t i = 0; i < out.bgr.size(); ++i) {
    for (size_t k = 0; k < frames.size(); ++k) values[k] = frames[k].bgr[i];
    std::nth_element(values.begin(), values.begin() + middle, values.end());
    out.bgr[i] = values[middle];
  }
  return out;
}

ImageBgr8 MedianBackground(const std::filesystem::path& video, int num_frames) {
  cv::VideoCapture capture(video.string());
  if (!capture.isOpened()) throw FileError(fmt::format("{}: cannot open video", video.string()));
  const double count = capture.get(cv::CAP_PROP_FRAME_COUNT);
  const int n = std::max(1, num_frames);
  std::vector<ImageBgr8> frames;
  cv::Mat frame;
  for (int k = 0; k < n; ++k) {
    if (count > 1) {
      const double index = n == 1 ? 0.0 : std::floor(k * (count - 1) / (n - 1));
      capture.set(cv::CAP_PROP_POS_FRAMES, index);
    }
    if (!capture.read(frame) || frame.empty() || frame.type() != CV_8UC3) continue;
    ImageBgr8 image = FromMat(frame);
    if (!frames.empty() && (image.width != frames.front().width || image.height != frames.front().height)) continue;
    frames.push_back(std::move(image));
  }
  if (frames.empty()) throw FileError(fmt::format("{}: no frame could be decoded", video.string()));
  return MedianOfFrames(frames);
}

std::vector<std::uint8_t> EncodePng(const ImageBgr8& image) {
  MVTRACK_CHECK(!image.empty());
  const cv::Mat mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", mat, bytes)) throw FileError("PNG encoding failed");
  return bytes;
}

void WritePng(const std::filesystem::path& path, const ImageBgr8& image) {
  const std::vector<std::uint8_t> bytes = EncodePng(image);
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace mvtrack
