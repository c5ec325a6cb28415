#include "mvtrack/camera/camera.h"

#include <gtest/gtest.h>

#include "mvtrack/camera/pose_conversions.h"

namespace mvtrack {
namespace {

Camera TableSide() {
  return Camera("table-side", Intrinsics::Tsd(), WorldFromCamFromTsd({2.12, -0.74, 1.69, -1.657, -0.459, 0.019}));
}

TEST(Camera, RayThroughProjectionHitsThePoint) {
  const Camera cam = TableSide();
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.38, -1.6, 0.73), Eigen::Vector3d(1.18, 0, 0.73),
                                  Eigen::Vector3d(0.8, -0.8, 1.2)}) {
    const auto pixel = cam.ProjectWorld(x);
    ASSERT_TRUE(pixel.has_value());
    const auto ray = cam.RayFromPixel(*pixel);
    ASSERT_TRUE(ray.has_value());
    const Eigen::Vector3d to_point = x - ray->origin_in_world;
    const double off_ray = (to_point - to_point.dot(ray->direction_in_world) * ray->direction_in_world).norm();
    EXPECT_LT(off_ray, 1e-9);
    EXPECT_GT(to_point.dot(ray->direction_in_world), 0.0);
    EXPECT_NEAR(ray->direction_in_world.norm(), 1.0, 1e-12);
  }
}

TEST(Camera, WorldJacobianMatchesNumericDifferences) {
  const Camera cam = TableSide();
  const Eigen::Vector3d x(0.8, -0.8, 1.0);
  Eigen::Matrix<double, 2, 3> j;
  ASSERT_TRUE(cam.ProjectWorld(x, &j).has_value());
  const double h = 1e-6;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[c] = h;
    const Eigen::Vector2d numeric = (*cam.ProjectWorld(x + d) - *cam.ProjectWorld(x - d)) / (2 * h);
    EXPECT_NEAR(j(0, c), numeric.x(), 1e-4 * (1 + std::abs(numeric.x())));
    EXPECT_NEAR(j(1, c), numeric.y(), 1e-4 * (1 + std::abs(numeric.y())));
  }
}

TEST(Camera, PointBehindIsNotVisibleAndDepthIsNegative) {
  const Camera cam = TableSide();
  const Eigen::Vector3d behind(4.0, -0.74, 2.5);  // camera at x=2.12 looks towards -x
  EXPECT_FALSE(cam.ProjectWorld(behind).has_value());
  EXPECT_LT(cam.Depth(behind), 0.0);
}

}  // namespace
}  // namespace mvtrack
