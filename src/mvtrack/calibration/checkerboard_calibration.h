#pragma once
// One camera's intrinsics from checkerboard images (`mvtrack calibrate-intrinsics`): OpenCV's
// checkerboard detection (findChessboardCornersSB, or findChessboardCorners + cornerSubPix)
// and calibrateCamera with the TSD model (fx, fy, cx, cy, k1, k2; optionally p1, p2 and k3),
// with the standard deviations OpenCV derives from the Jacobian, per-view RMS errors and a
// picture of the detected corners (coverage of the image).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/camera/models.h"

namespace mvtrack {

struct CheckerboardBoard {
  int cols = 9;  // inner corners along a row (OpenCV's patternSize.width)
  int rows = 6;  // inner corners along a column
  double square_mm = 25.0;
  // Throws OptionError for fewer than 2 corners either way, equal cols and rows (a square
  // board's orientation is ambiguous) or a non-positive square size.
  void Check() const;
};

// "9x6" → cols 9, rows 6. Throws OptionError for anything else.
CheckerboardBoard ParseBoardSize(const std::string& cols_x_rows, double square_mm);

struct CheckerboardView {
  std::string name;  // file name, or "frame N" of a video
  bool found = false;
  std::vector<Eigen::Vector2d> corners_px;  // cols · rows, OpenCV's order, when found
  double rms_px = 0.0;                      // after calibration, when found and used
};

// The images of a folder (png, jpg, jpeg, bmp, tif; sorted by name) or `video_frames` frames
// spread evenly over a video, with the board detected in each. Throws FileError for an
// unreadable input, a folder without images, or images of different sizes.
struct CheckerboardDetections {
  int width_px = 0;
  int height_px = 0;
  std::vector<CheckerboardView> views;
  std::filesystem::path first_found;  // an image in which the board was found (folder input)
  int first_found_frame = -1;         // the frame of a video input
  int NumFound() const;
};
CheckerboardDetections DetectCheckerboards(const std::filesystem::path& images_or_video, const CheckerboardBoard& board,
                                           const CheckerboardOptions& options);

struct CheckerboardCalibration {
  Intrinsics intrinsics;
  // 1-sigma of [fx, fy, cx, cy, k1, k2, p1, p2, k3] (0 for a parameter held at zero).
  std::array<double, Intrinsics::kNumParams> sigma{};
  double rms_px = 0.0;  // over every corner of every used view
  int num_views = 0;
  std::vector<std::string> warnings;
};

// Calibrates from the views with a detected board (updates their rms_px). Throws DataError
// when fewer than options.min_views views show the board.
CheckerboardCalibration CalibrateFromCheckerboards(CheckerboardDetections* detections, const CheckerboardBoard& board,
                                                   const CheckerboardOptions& options);

// Text report: intrinsics with standard deviations, RMS, per-view errors, warnings.
std::string FormatCheckerboardReport(const CheckerboardDetections& detections, const CheckerboardCalibration& result);

// PNG: the first image that showed the board (or a grey canvas), every view's corners drawn
// in its own colour with the board outline, and the RMS.
void WriteCheckerboardPicture(const std::filesystem::path& png, const std::filesystem::path& images_or_video,
                              const CheckerboardDetections& detections, const CheckerboardCalibration& result,
                              const CheckerboardBoard& board);

}  // namespace mvtrack
