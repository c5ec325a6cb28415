#include "mvtrack/camera/pose_conversions.h"

#include <random>

#include <gtest/gtest.h>

#include "mvtrack/camera/camera.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

double RotationAngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

TEST(TsdPose, RoundTripRandomAndSingular) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> tilt(-M_PI / 2, M_PI / 2);
  std::vector<TsdPose> poses;
  for (int i = 0; i < 200; ++i) poses.push_back({1, 2, 3, angle(rng), tilt(rng), angle(rng)});
  // Straight down (three TSD cameras), straight up, and near-singular.
  poses.push_back({0, 0, 5, 0, -M_PI / 2, M_PI / 2});
  poses.push_back({1, -1, 3, M_PI / 2, -M_PI / 2, 0});
  poses.push_back({1, -1, 3, 0.3, M_PI / 2, -0.2});
  poses.push_back({1, -1, 3, 0.3, -M_PI / 2 + 1e-10, -0.2});
  poses.push_back({0.08, -0.21, 4.87, -97.33, -1.65, 98.90});  // paper Table 1b, unnormalised
  for (const TsdPose& p : poses) {
    const Rigid3d world_from_cam = WorldFromCamFromTsd(p);
    const TsdPose back = TsdFromWorldFromCam(world_from_cam);
    const Rigid3d again = WorldFromCamFromTsd(back);
    EXPECT_LT(RotationAngleBetween(world_from_cam.rotation, again.rotation), 1e-8)
        << p.pan << " " << p.tilt << " " << p.roll;
    EXPECT_LE(std::abs(back.tilt), M_PI / 2 + 1e-12);
    EXPECT_DOUBLE_EQ(back.x, p.x);
    EXPECT_DOUBLE_EQ(back.z, p.z);
  }
}

TEST(TsdPose, NonSingularAnglesAreRecoveredExactly) {
  const TsdPose p{2.1, -0.7, 1.7, -1.65, -0.46, 0.02};
  const TsdPose back = TsdFromWorldFromCam(WorldFromCamFromTsd(p));
  EXPECT_NEAR(back.pan, p.pan, 1e-12);
  EXPECT_NEAR(back.tilt, p.tilt, 1e-12);
  EXPECT_NEAR(back.roll, p.roll, 1e-12);
}

TEST(TsdPose, KnownProjections) {
  // Values from issue 2, computed independently.
  const Camera side("table-side", Intrinsics::Tsd(),
                    WorldFromCamFromTsd({2.117528853584487, -0.7398618646873091, 1.690495559991424,
                                         -1.6568928834078864, -0.45895759920252227, 0.01891162193798448}));
  const auto a = side.ProjectWorld(Eigen::Vector3d(0.38, -1.6, 0.73));
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->x(), 378.714, 0.01);
  EXPECT_NEAR(a->y(), 387.674, 0.01);
  const auto b = side.ProjectWorld(Eigen::Vector3d(1.18, 0, 0.73));
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR(b->x(), 1145.846, 0.01);
  EXPECT_NEAR(b->y(), 641.467, 0.01);
  const Camera ceiling("ceiling", Intrinsics::Tsd(),
                       WorldFromCamFromTsd({0.06082829201501025, -0.28003894352519576, 4.8802643780959265,
                                            0.09679689287110299, -1.4804966488079672, 1.4792875838270683}));
  const auto c = ceiling.ProjectWorld(Eigen::Vector3d(0, 0, 0));
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->x(), 664.513, 0.01);
  EXPECT_NEAR(c->y(), 375.758, 0.01);
}

TEST(OpenCvPose, RoundTripAndConvention) {
  const Rigid3d world_from_cam = WorldFromCamFromTsd({2.1, -0.7, 1.7, -1.65, -0.46, 0.02});
  const OpenCvPose cv = OpenCvFromWorldFromCam(world_from_cam);
  const Rigid3d back = WorldFromCamFromOpenCv(cv);
  EXPECT_LT(back.rotation.angularDistance(world_from_cam.rotation), 1e-12);
  EXPECT_LT((back.translation - world_from_cam.translation).norm(), 1e-12);
  // tvec is cam_from_world: the world origin in camera coordinates.
  const Eigen::Vector3d origin_in_cam = world_from_cam.Inverse() * Eigen::Vector3d::Zero();
  EXPECT_LT((cv.tvec - origin_in_cam).norm(), 1e-12);
}

TEST(ProjectionMatrix, DecompositionRecoversKAndPose) {
  Intrinsics in;
  in.fx = 812.5;
  in.fy = 790.0;
  in.cx = 633.0;
  in.cy = 351.0;
  const Rigid3d world_from_cam = WorldFromCamFromTsd({0.5, -2.5, 3, -0.26, -0.78, 0.05});
  for (const double scale : {1.0, -3.7, 1e-3}) {
    const Eigen::Matrix<double, 3, 4> p = scale * ProjectionMatrix(in, world_from_cam);
    const DecomposedProjection d = DecomposeProjectionMatrix(p);
    EXPECT_NEAR(d.intrinsics.fx, in.fx, 1e-6);
    EXPECT_NEAR(d.intrinsics.fy, in.fy, 1e-6);
    EXPECT_NEAR(d.intrinsics.cx, in.cx, 1e-6);
    EXPECT_NEAR(d.intrinsics.cy, in.cy, 1e-6);
    EXPECT_NEAR(d.skew, 0.0, 1e-6);
    EXPECT_LT(d.world_from_cam.rotation.angularDistance(world_from_cam.rotation), 1e-9);
    EXPECT_LT((d.world_from_cam.translation - world_from_cam.translation).norm(), 1e-9);
  }
  EXPECT_THROW(DecomposeProjectionMatrix(Eigen::Matrix<double, 3, 4>::Zero()), DataError);
}

}  // namespace
}  // namespace mvtrack
