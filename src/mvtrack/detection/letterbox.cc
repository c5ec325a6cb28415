#include "mvtrack/detection/letterbox.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {
constexpr int kPadValue = 114;  // ultralytics' letterbox grey
}  // namespace

LetterboxTransform ComputeLetterbox(cv::Size original, cv::Size target, bool minimal_padding,
                                    int stride) {
  MVTRACK_CHECK(original.width > 0 && original.height > 0 && target.width > 0 && target.height > 0);
  MVTRACK_CHECK(stride > 0);
  LetterboxTransform t;
  t.original_width_px = original.width;
  t.original_height_px = original.height;
  t.scale = std::min(static_cast<double>(target.width) / original.width,
                     static_cast<double>(target.height) / original.height);
  t.resized_width_px = static_cast<int>(std::lround(original.width * t.scale));
  t.resized_height_px = static_cast<int>(std::lround(original.height * t.scale));
  double dw = target.width - t.resized_width_px;
  double dh = target.height - t.resized_height_px;
  if (minimal_padding) {
    dw = std::fmod(dw, stride);
    dh = std::fmod(dh, stride);
  }
  dw /= 2.0;
  dh /= 2.0;
  // ultralytics rounds (d - 0.1) and (d + 0.1) so an odd padding puts the extra pixel
  // on the right/bottom.
  t.pad_left_px = static_cast<int>(std::lround(dw - 0.1));
  t.pad_top_px = static_cast<int>(std::lround(dh - 0.1));
  const int right = static_cast<int>(std::lround(dw + 0.1));
  const int bottom = static_cast<int>(std::lround(dh + 0.1));
  t.width_px = t.resized_width_px + t.pad_left_px + right;
  t.height_px = t.resized_height_px + t.pad_top_px + bottom;
  return t;
}

cv::Mat ApplyLetterbox(const cv::Mat& image, const LetterboxTransform& t) {
  MVTRACK_CHECK(!image.empty());
  cv::Mat resized;
  if (image.cols == t.resized_width_px && image.rows == t.resized_height_px) {
    resized = image;
  } else {
    cv::resize(image, resized, cv::Size(t.resized_width_px, t.resized_height_px), 0, 0,
               cv::INTER_LINEAR);
  }
  cv::Mat out;
  cv::copyMakeBorder(resized, out, t.pad_top_px, t.height_px - t.resized_height_px - t.pad_top_px,
                     t.pad_left_px, t.width_px - t.resized_width_px - t.pad_left_px,
                     cv::BORDER_CONSTANT, cv::Scalar::all(kPadValue));
  return out;
}

}  // namespace mvtrack
