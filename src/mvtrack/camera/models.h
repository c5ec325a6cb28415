#pragma once
// The pinhole camera with OpenCV's distortion model, templated on the scalar type so one
// function serves Ceres autodiff (ceres::Jet), the EKF and plain double code.
//
// Parameter order (kNumParams = 9), as in OpenCV's camera matrix and distCoeffs:
//   params = [fx, fy, cx, cy, k1, k2, p1, p2, k3]
// Projection of a point in camera coordinates p (z forward, x right, y down):
//   x = p.x/p.z, y = p.y/p.z, r² = x²+y²
//   radial = 1 + k1 r² + k2 r⁴ + k3 r⁶
//   xd = x·radial + 2 p1 x y + p2 (r² + 2x²)
//   yd = y·radial + p1 (r² + 2y²) + 2 p2 x y
//   u = fx·xd + cx,  v = fy·yd + cy
// A point is visible only if p.z > 0 and r² is below the radius where the radial polynomial
// folds back (conventions.md §3; for the TSD r² ≈ 1.18): beyond it, the pixel is meaningless.
//
// Pixels (conventions.md §4): u to the right, v down, origin at the top-left corner of the
// image; continuous, so an image spans 0 ≤ u ≤ width_px, 0 ≤ v ≤ height_px (InImage) and no
// half-pixel shift is applied anywhere.

#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Core>

namespace mvtrack {

// Camera intrinsics: focal lengths and principal point in pixels, OpenCV distortion, image size.
struct Intrinsics {
  static constexpr int kNumParams = 9;
  double fx = 750.0;
  double fy = 750.0;
  double cx = 640.0;
  double cy = 360.0;
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;
  int width_px = 1280;
  int height_px = 720;

  // The 9 parameters in the order written above.
  std::array<double, kNumParams> Params() const { return {fx, fy, cx, cy, k1, k2, p1, p2, k3}; }
  static Intrinsics FromParams(const double* params, int width_px, int height_px);

  // The TSD webcams: f = 750 px, k1 = 0.0903886121, k2 = -0.189294119, 1280x720 (conventions.md §3).
  static Intrinsics Tsd();

  // Largest r² = (x/z)² + (y/z)² for which the radial distortion is still monotonic;
  // +infinity when it never folds back. Cheap (a few dozen polynomial evaluations).
  double MaxRadiusSquared() const;

  bool InImage(double u_px, double v_px) const {
    return u_px >= 0.0 && v_px >= 0.0 && u_px <= width_px && v_px <= height_px;
  }

  // Throws OptionError for non-finite values, non-positive focal lengths or image size.
  void Check() const;

  template <typename V>
  void VisitFields(V& v) {
    v("fx", fx); v("fy", fy); v("cx", cx); v("cy", cy);
    v("k1", k1); v("k2", k2); v("p1", p1); v("p2", p2); v("k3", k3);
    v("width_px", width_px); v("height_px", height_px);
  }
};

// Distorts normalised image coordinates (x, y) = (p.x/p.z, p.y/p.z) with params[4..8].
template <typename T>
inline void Distort(const T* params, const T& x, const T& y, T* xd, T* yd) {
  const T& k1 = params[4];
  const T& k2 = params[5];
  const T& p1 = params[6];
  const T& p2 = params[7];
  const T& k3 = params[8];
  const T r2 = x * x + y * y;
  const T radial = T(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
  *xd = x * radial + T(2) * p1 * x * y + p2 * (r2 + T(2) * x * x);
  *yd = y * radial + p1 * (r2 + T(2) * y * y) + T(2) * p2 * x * y;
}

// Pixel of a point in camera coordinates. Returns false (pixel untouched) when the point is
// behind the camera or beyond `max_r2` (Intrinsics::MaxRadiusSquared()).
template <typename T>
inline bool ImgFromCam(const T* params, const T* point_in_cam, T* pixel,
                       double max_r2 = std::numeric_limits<double>::infinity()) {
  if (!(point_in_cam[2] > T(1e-12))) return false;
  const T x = point_in_cam[0] / point_in_cam[2];
  const T y = point_in_cam[1] / point_in_cam[2];
  if (x * x + y * y > T(max_r2)) return false;
  T xd, yd;
  Distort(params, x, y, &xd, &yd);
  pixel[0] = params[0] * xd + params[2];
  pixel[1] = params[1] * yd + params[3];
  return true;
}

// Normalised, undistorted coordinates (x, y) = (p.x/p.z, p.y/p.z) of a pixel, by Newton
// iteration on the distortion. Returns nullopt when no solution inside `max_r2` is found.
// Round trip ImgFromCam(CamFromImg(u)) = u to better than 1e-9 px over the whole image.
std::optional<Eigen::Vector2d> CamFromImg(const Intrinsics& intrinsics, const Eigen::Vector2d& pixel,
                                          double max_r2);

// Jacobian of the pixel with respect to the point in camera coordinates (2x3), analytic.
// Precondition: the point is visible (ImgFromCam returned true).
Eigen::Matrix<double, 2, 3> ImgFromCamJacobian(const Intrinsics& intrinsics,
                                               const Eigen::Vector3d& point_in_cam);

}  // namespace mvtrack
