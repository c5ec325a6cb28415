#pragma once
// Checks shared by the calibration readers (internal to the io module).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/calibration_import.h"

namespace mvtrack {

// Intrinsics from a camera matrix K and OpenCV distortion coefficients (k1, k2, p1, p2, k3,
// then k4.. which must be 0). Throws ParseError(source, line, "<context>: …") for a K that
// is not [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0 (skew below 1e-9·fx is
// accepted as 0), a non-finite value, more than 5 non-zero coefficients, or a non-positive
// image size (when known).
Intrinsics IntrinsicsFromMatrix(const Eigen::Matrix3d& k, const std::vector<double>& distortion, int width_px,
                                int height_px, bool image_size_known, const std::string& source, int line,
                                const std::string& context);

// world_from_cam from OpenCV rvec/tvec (world→camera) with tvec in file units.
Rigid3d WorldFromCamFromRvecTvec(const Eigen::Vector3d& rvec, const Eigen::Vector3d& tvec, double metres_per_unit);
// rvec, tvec (file units) of world_from_cam in metres.
void RvecTvecFromWorldFromCam(const Rigid3d& world_from_cam, double metres_per_unit, Eigen::Vector3d* rvec,
                              Eigen::Vector3d* tvec);

// Throws ParseError when two cameras share a name or a name is empty.
void CheckCameraNames(const std::vector<ImportedCamera>& cameras, const std::string& source);

// The i-th name from the options, else `fallback`.
std::string CameraNameOrDefault(const CalibrationReadOptions& options, size_t index, const std::string& fallback);

}  // namespace mvtrack
