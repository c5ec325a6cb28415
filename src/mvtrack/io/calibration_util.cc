#include "mvtrack/io/calibration_util.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "mvtrack/camera/pose_conversions.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// Relative size below which a skew or off-diagonal entry counts as an exact zero.
constexpr double kZeroTolerance = 1e-9;
constexpr int kMaxModelCoefficients = 5;  // k1 k2 p1 p2 k3

}  // namespace

Intrinsics IntrinsicsFromMatrix(const Eigen::Matrix3d& k_in, const std::vector<double>& distortion, int width_px,
                                int height_px, bool image_size_known, const std::string& source, int line,
                                const std::string& context) {
  if (!k_in.allFinite()) throw ParseError(source, line, context + ": camera matrix: expected finite numbers");
  if (std::abs(k_in(2, 2)) < kZeroTolerance)
    throw ParseError(source, line, context + ": camera matrix: expected K[2][2] = 1");
  const Eigen::Matrix3d k = k_in / k_in(2, 2);
  const double scale = std::max(std::abs(k(0, 0)), 1.0);
  if (std::abs(k(1, 0)) > kZeroTolerance * scale || std::abs(k(2, 0)) > kZeroTolerance ||
      std::abs(k(2, 1)) > kZeroTolerance)
    throw ParseError(source, line,
                     fmt::format("{}: camera matrix: expected upper triangular [[fx,0,cx],[0,fy,cy],[0,0,1]], "
                                 "got lower row(s) [{}, {}, {}], [{}, {}, {}]",
                                 context, k(1, 0), k(1, 1), k(1, 2), k(2, 0), k(2, 1), k(2, 2)));
  if (!(k(0, 0) > 0) || !(k(1, 1) > 0))
    throw ParseError(source, line,
                     fmt::format("{}: camera matrix: expected positive focal lengths, got fx={}, fy={}", context,
                                 k(0, 0), k(1, 1)));
  if (std::abs(k(0, 1)) > kZeroTolerance * scale)
    throw ParseError(source, line,
                     fmt::format("{}: camera matrix: skew {} is not supported by the camera model", context, k(0, 1)));
  for (size_t i = 0; i < distortion.size(); ++i) {
    if (!std::isfinite(distortion[i]))
      throw ParseError(source, line, fmt::format("{}: distortion[{}]: expected a finite number", context, i));
    if (i >= static_cast<size_t>(kMaxModelCoefficients) && distortion[i] != 0.0)
      throw ParseError(source, line,
                       fmt::format("{}: distortion[{}] = {}: only k1, k2, p1, p2, k3 are supported (the rest must "
                                   "be 0)",
                                   context, i, distortion[i]));
  }
  if (image_size_known && (width_px <= 0 || height_px <= 0))
    throw ParseError(source, line,
                     fmt::format("{}: expected a positive image size, got {}x{}", context, width_px, height_px));
  Intrinsics in;
  in.fx = k(0, 0);
  in.fy = k(1, 1);
  in.cx = k(0, 2);
  in.cy = k(1, 2);
  double* coeffs[kMaxModelCoefficients] = {&in.k1, &in.k2, &in.p1, &in.p2, &in.k3};
  for (size_t i = 0; i < distortion.size() && i < static_cast<size_t>(kMaxModelCoefficients); ++i)
    *coeffs[i] = distortion[i];
  if (image_size_known) {
    in.width_px = width_px;
    in.height_px = height_px;
  }
  return in;
}

Rigid3d WorldFromCamFromRvecTvec(const Eigen::Vector3d& rvec, const Eigen::Vector3d& tvec, double metres_per_unit) {
  return WorldFromCamFromOpenCv({rvec, tvec * metres_per_unit});
}

void RvecTvecFromWorldFromCam(const Rigid3d& world_from_cam, double metres_per_unit, Eigen::Vector3d* rvec,
                              Eigen::Vector3d* tvec) {
  const OpenCvPose pose = OpenCvFromWorldFromCam(world_from_cam);
  *rvec = pose.rvec;
  *tvec = pose.tvec / metres_per_unit;
}

void CheckCameraNames(const std::vector<ImportedCamera>& cameras, const std::string& source) {
  std::set<std::string> seen;
  for (const ImportedCamera& c : cameras) {
    if (c.name.empty()) throw ParseError(source, 0, "a camera has an empty name");
    if (!seen.insert(c.name).second) throw ParseError(source, 0, fmt::format("camera '{}' appears twice", c.name));
  }
}

std::string CameraNameOrDefault(const CalibrationReadOptions& options, size_t index, const std::string& fallback) {
  return index < options.camera_names.size() ? options.camera_names[index] : fallback;
}

}  // namespace mvtrack
