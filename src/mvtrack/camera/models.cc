#include "mvtrack/camera/models.h"

#include <Eigen/LU>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// d(xd, yd) / d(x, y) of Distort().
Eigen::Matrix2d DistortJacobian(const Intrinsics& in, double x, double y) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (in.k1 + r2 * (in.k2 + r2 * in.k3));
  const double dradial_dr2 = in.k1 + r2 * (2.0 * in.k2 + 3.0 * r2 * in.k3);
  Eigen::Matrix2d j;
  j(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * in.p1 * y + 6.0 * in.p2 * x;
  j(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * in.p1 * x + 2.0 * in.p2 * y;
  j(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * in.p1 * x + 2.0 * in.p2 * y;
  j(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * in.p1 * y + 2.0 * in.p2 * x;
  return j;
}

}  // namespace

Intrinsics Intrinsics::FromParams(const double* params, int width_px, int height_px) {
  Intrinsics in;
  in.fx = params[0];
  in.fy = params[1];
  in.cx = params[2];
  in.cy = params[3];
  in.k1 = params[4];
  in.k2 = params[5];
  in.p1 = params[6];
  in.p2 = params[7];
  in.k3 = params[8];
  in.width_px = width_px;
  in.height_px = height_px;
  return in;
}

Intrinsics Intrinsics::Tsd() {
  Intrinsics in;
  in.fx = in.fy = 750.0;
  in.cx = 640.0;
  in.cy = 360.0;
  in.k1 = 0.0903886121;
  in.k2 = -0.189294119;
  in.width_px = 1280;
  in.height_px = 720;
  return in;
}

double Intrinsics::MaxRadiusSquared() const {
  // d/dr [r (1 + k1 r² + k2 r⁴ + k3 r⁶)] = 1 + 3 k1 s + 5 k2 s² + 7 k3 s³ with s = r².
  // The first s where this reaches zero is where the mapping folds back.
  const auto slope = [this](double s) { return 1.0 + s * (3.0 * k1 + s * (5.0 * k2 + s * 7.0 * k3)); };
  // Beyond r² = 100 (84° off axis) no real lens of this model matters; treat as no fold.
  constexpr double kMaxS = 100.0;
  constexpr int kSteps = 2000;
  double prev = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double s = kMaxS * i / kSteps;
    if (slope(s) <= 0.0) {
      double lo = prev, hi = s;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (slope(mid) > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
    prev = s;
  }
  return std::numeric_limits<double>::infinity();
}

void Intrinsics::Check() const {
  for (double v : Params())
    MVTRACK_CHECK_OPTION(std::isfinite(v), "intrinsics: parameters must be finite");
  MVTRACK_CHECK_OPTION(fx > 0 && fy > 0, "intrinsics: focal lengths must be positive (fx={}, fy={})", fx, fy);
  MVTRACK_CHECK_OPTION(width_px > 0 && height_px > 0, "intrinsics: image size must be positive ({}x{})",
                       width_px, height_px);
}

std::optional<Eigen::Vector2d> CamFromImg(const Intrinsics& in, const Eigen::Vector2d& pixel,
                                          double max_r2) {
  const Eigen::Vector2d target((pixel.x() - in.cx) / in.fx, (pixel.y() - in.cy) / in.fy);
  const double params[Intrinsics::kNumParams] = {in.fx, in.fy, in.cx, in.cy, in.k1,
                                                 in.k2, in.p1, in.p2, in.k3};
  Eigen::Vector2d xy = target;
  for (int it = 0; it < 50; ++it) {
    double xd, yd;
    Distort(params, xy.x(), xy.y(), &xd, &yd);
    const Eigen::Vector2d residual(xd - target.x(), yd - target.y());
    if (residual.squaredNorm() < 1e-30) break;
    const Eigen::Matrix2d j = DistortJacobian(in, xy.x(), xy.y());
    Eigen::Vector2d step = j.partialPivLu().solve(residual);
    if (!step.allFinite()) return std::nullopt;  // singular Jacobian: at the fold
    // Damp steps that would jump past the fold radius, where Newton would converge to the
    // wrong (folded) branch.
    while ((xy - step).squaredNorm() > max_r2 && step.norm() > 1e-15) step *= 0.5;
    xy -= step;
  }
  if (!std::isfinite(xy.x()) || !std::isfinite(xy.y()) || xy.squaredNorm() > max_r2) return std::nullopt;
  double xd, yd;
  Distort(params, xy.x(), xy.y(), &xd, &yd);
  if (std::abs(xd - target.x()) * in.fx > 1e-6 || std::abs(yd - target.y()) * in.fy > 1e-6)
    return std::nullopt;
  return xy;
}

Eigen::Matrix<double, 2, 3> ImgFromCamJacobian(const Intrinsics& in, const Eigen::Vector3d& p) {
  const double inv_z = 1.0 / p.z();
  const double x = p.x() * inv_z;
  const double y = p.y() * inv_z;
  Eigen::Matrix<double, 2, 3> dxy_dp;
  dxy_dp << inv_z, 0.0, -x * inv_z, 0.0, inv_z, -y * inv_z;
  Eigen::Matrix2d f = Eigen::Matrix2d::Zero();
  f(0, 0) = in.fx;
  f(1, 1) = in.fy;
  return f * DistortJacobian(in, x, y) * dxy_dp;
}

}  // namespace mvtrack
