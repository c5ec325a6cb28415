#include "mvtrack/camera/models.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace mvtrack {
namespace {

TEST(Intrinsics, TsdFoldRadiusMatchesSpec) {
  // conventions.md §3: the k1, k2 polynomial folds back beyond r² ≈ 1.18; image corners are at 0.96.
  const double max_r2 = Intrinsics::Tsd().MaxRadiusSquared();
  EXPECT_NEAR(max_r2, 1.181, 0.002);
  Intrinsics none;
  EXPECT_TRUE(std::isinf(none.MaxRadiusSquared()));
}

TEST(ImgFromCam, BehindAndBeyondFoldAreNotVisible) {
  const auto params = Intrinsics::Tsd().Params();
  const double max_r2 = Intrinsics::Tsd().MaxRadiusSquared();
  double pixel[2];
  const double behind[3] = {0.1, 0.1, -1.0};
  EXPECT_FALSE(ImgFromCam(params.data(), behind, pixel, max_r2));
  // r² = 1.44 > 1.18: the folded pixel would land inside the image, but it is not visible.
  const double beyond[3] = {1.2, 0.0, 1.0};
  EXPECT_FALSE(ImgFromCam(params.data(), beyond, pixel, max_r2));
  const double inside[3] = {0.5, 0.3, 1.0};
  EXPECT_TRUE(ImgFromCam(params.data(), inside, pixel, max_r2));
}

TEST(CamFromImg, RoundTripOverWholeTsdImage) {
  // With the TSD k1, k2 the distorted radius peaks at the fold (r² = 1.18, distorted radius
  // 0.916 = 687 px from the centre), while the image corners lie 734 px out: no world point
  // can appear in the corners. Every pixel inside the reachable disc must round-trip; every
  // pixel outside must be rejected rather than mapped to a folded ray.
  const Intrinsics in = Intrinsics::Tsd();
  const auto params = in.Params();
  const double max_r2 = in.MaxRadiusSquared();
  const double rmax = std::sqrt(max_r2) * (1 + in.k1 * max_r2 + in.k2 * max_r2 * max_r2) * in.fx;
  EXPECT_NEAR(rmax, 687.0, 1.0);
  double worst = 0.0;
  int reachable = 0, unreachable = 0;
  std::vector<Eigen::Vector2d> pixels;
  for (double v = 0; v <= in.height_px; v += 4)
    for (double u = 0; u <= in.width_px; u += 4) pixels.emplace_back(u, v);
  // The rim of the reachable disc along the diagonal, and the corners.
  const Eigen::Vector2d diag = Eigen::Vector2d(640, 360).normalized();
  for (double r = rmax - 1.0; r < rmax - 1e-3; r += 0.1) pixels.push_back(Eigen::Vector2d(640, 360) - r * diag);
  for (const auto& c : {Eigen::Vector2d(0, 0), Eigen::Vector2d(1280, 0), Eigen::Vector2d(0, 720),
                        Eigen::Vector2d(1280, 720)})
    pixels.push_back(c);
  for (const Eigen::Vector2d& px : pixels) {
    const double radius = (px - Eigen::Vector2d(in.cx, in.cy)).norm();
    const auto xy = CamFromImg(in, px, max_r2);
    if (radius > rmax + 1e-6) {
      EXPECT_FALSE(xy.has_value()) << px.transpose();
      ++unreachable;
      continue;
    }
    ASSERT_TRUE(xy.has_value()) << px.transpose() << " radius " << radius;
    ++reachable;
    const double p[3] = {xy->x(), xy->y(), 1.0};
    double pixel[2];
    ASSERT_TRUE(ImgFromCam(params.data(), p, pixel, max_r2));
    worst = std::max(worst, std::hypot(pixel[0] - px.x(), pixel[1] - px.y()));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(reachable, 50000);
  EXPECT_GT(unreachable, 100);
}

TEST(CamFromImg, WithTangentialDistortion) {
  Intrinsics in;
  in.fx = 900;
  in.fy = 880;
  in.k1 = -0.2;
  in.k2 = 0.05;
  in.p1 = 0.001;
  in.p2 = -0.002;
  in.k3 = 0.01;
  const auto params = in.Params();
  const double max_r2 = in.MaxRadiusSquared();
  for (double v = 0; v <= 720; v += 40) {
    for (double u = 0; u <= 1280; u += 40) {
      const auto xy = CamFromImg(in, Eigen::Vector2d(u, v), max_r2);
      ASSERT_TRUE(xy.has_value());
      const double p[3] = {xy->x(), xy->y(), 1.0};
      double pixel[2];
      ASSERT_TRUE(ImgFromCam(params.data(), p, pixel, max_r2));
      EXPECT_NEAR(pixel[0], u, 1e-6);
      EXPECT_NEAR(pixel[1], v, 1e-6);
    }
  }
}

TEST(ImgFromCamJacobian, MatchesAutodiff) {
  Intrinsics in = Intrinsics::Tsd();
  in.p1 = 0.002;
  in.p2 = -0.001;
  in.k3 = 0.01;
  in.fy = 760;
  using Jet = ceres::Jet<double, 3>;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.2, 2.0), Eigen::Vector3d(-0.8, 0.4, 1.1),
                                  Eigen::Vector3d(0.0, 0.0, 3.0)}) {
    const auto params = in.Params();
    Jet jparams[Intrinsics::kNumParams];
    for (int i = 0; i < Intrinsics::kNumParams; ++i) jparams[i] = Jet(params[i]);
    const Jet jp[3] = {Jet(p.x(), 0), Jet(p.y(), 1), Jet(p.z(), 2)};
    Jet pixel[2];
    ASSERT_TRUE(ImgFromCam(jparams, jp, pixel));
    const Eigen::Matrix<double, 2, 3> analytic = ImgFromCamJacobian(in, p);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(analytic(r, c), pixel[r].v[c], 1e-9 * (1 + std::abs(analytic(r, c))));
  }
}

}  // namespace
}  // namespace mvtrack
