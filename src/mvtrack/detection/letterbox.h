#pragma once
// Letterboxing as ultralytics does it: scale the image to fit, keep the aspect ratio, pad
// with grey (114) on both sides; and the inverse mapping of boxes to original pixels.

#include <opencv2/core.hpp>

namespace mvtrack {

struct LetterboxTransform {
  double scale = 1.0;  // letterboxed px per original px
  int pad_left_px = 0;
  int pad_top_px = 0;
  int resized_width_px = 0;   // the image part, before padding
  int resized_height_px = 0;
  int original_width_px = 0;
  int original_height_px = 0;
  int width_px = 0;  // the letterboxed image
  int height_px = 0;

  // Original-pixel coordinate of a letterboxed-pixel coordinate.
  double XToOriginal(double x_px) const { return (x_px - pad_left_px) / scale; }
  double YToOriginal(double y_px) const { return (y_px - pad_top_px) / scale; }
};

// The transform that fits `original` into `target` (width, height). When `minimal_padding`
// (a model with dynamic input shape), the padding is reduced to what makes each side a
// multiple of `stride`, so a 16:9 frame at imgsz 1280 becomes 1280x736, not 1280x1280.
LetterboxTransform ComputeLetterbox(cv::Size original, cv::Size target, bool minimal_padding,
                                    int stride = 32);

// `image` resized (bilinear) and padded per `transform`.
cv::Mat ApplyLetterbox(const cv::Mat& image, const LetterboxTransform& transform);

}  // namespace mvtrack
