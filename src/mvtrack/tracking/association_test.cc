#include "mvtrack/tracking/association.h"

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

Gaussian6 At(const Eigen::Vector3d& p, double sigma_m) {
  Gaussian6 g;
  g.mean.head<3>() = p;
  g.cov = sigma_m * sigma_m * Matrix6d::Identity();
  return g;
}

TEST(AssociateGlobal, NeverAssignsOneDetectionTwice) {
  const Camera cam = test::RingCameras(4)[0];
  const Eigen::Vector3d p(0.8, -0.8, 0.8);
  // Two tracks 1 cm apart, one detection between them.
  const std::vector<Gaussian6> tracks = {At(p, 0.02), At(p + Eigen::Vector3d(0.01, 0, 0), 0.02)};
  const std::vector<PixelObservation> dets = {{0, 0, *cam.ProjectWorld(p + Eigen::Vector3d(0.004, 0, 0)), 1.0}};
  const auto match = AssociateGlobal(cam, tracks, dets, 13.8);
  ASSERT_EQ(match.size(), 2u);
  EXPECT_EQ((match[0] == 0) + (match[1] == 0), 1);
}

TEST(AssociateGlobal, GlobalOptimumBeatsGreedyAndGatesOutliers) {
  const Camera cam = test::RingCameras(4)[0];
  const Eigen::Vector3d a(0.8, -0.8, 0.8), b(0.8, -0.8, 0.85);
  const std::vector<Gaussian6> tracks = {At(a, 0.01), At(b, 0.01), At(Eigen::Vector3d(0.2, -1.5, 0.8), 0.01)};
  // Detections listed in the opposite order, plus one far from every track.
  const std::vector<PixelObservation> dets = {{0, 0, *cam.ProjectWorld(b), 1.0},
                                              {0, 0, *cam.ProjectWorld(a), 1.0},
                                              {0, 0, *cam.ProjectWorld(Eigen::Vector3d(1.5, 0.3, 0.8)), 1.0}};
  const auto match = AssociateGlobal(cam, tracks, dets, 13.8);
  EXPECT_EQ(match, (std::vector<int>{1, 0, -1}));
}

TEST(AssociateGlobal, AMissingDetectionLeavesItsTrackUnassigned) {
  // Track B's own detection is there, track A's is missing (occluded); a second detection
  // lies on B's far side. Taking the most pairs would give A B's detection and push B onto
  // the far one (4.8 + 10.2 in d²); global nearest neighbour keeps B on its own and leaves A
  // unassigned (0 + the 13.8 gate).
  const Camera cam = test::RingCameras(4)[0];
  const Eigen::Vector3d a(0.8, -0.8, 0.8), b = a + Eigen::Vector3d(0.01, 0, 0);
  const Eigen::Vector2d pa = *cam.ProjectWorld(a), pb = *cam.ProjectWorld(b);
  const Eigen::Vector2d unit = (pb - pa).normalized();
  const double sigma_px = (pb - pa).norm() / 2.2;
  const std::vector<Gaussian6> tracks = {At(a, 1e-6), At(b, 1e-6)};
  const std::vector<PixelObservation> dets = {{0, 0, pb, sigma_px}, {0, 0, pb + 3.2 * sigma_px * unit, sigma_px}};
  EXPECT_EQ(AssociateGlobal(cam, tracks, dets, 13.8), (std::vector<int>{-1, 0}));
  // With a wide gate, A's miss costs more than the pair: both are assigned.
  EXPECT_EQ(AssociateGlobal(cam, tracks, dets, 30.0), (std::vector<int>{0, 1}));
}

TEST(AssociateGlobal, ALowConfidenceDoesNotWidenTheGate) {
  // A box 6 geometric sigmas from the track: outside a 13.8 gate (3.7 sigmas) even when its
  // low confidence made its sigma_px 20 times larger (which would put it at 0.3 sigma).
  const Camera cam = test::RingCameras(4)[0];
  const Eigen::Vector3d a(0.8, -0.8, 0.8);
  const Eigen::Vector2d pa = *cam.ProjectWorld(a);
  PixelObservation far{0, 0, pa + Eigen::Vector2d(6.0, 0.0), 20.0};
  far.gate_sigma_px = 1.0;
  EXPECT_EQ(AssociateGlobal(cam, {At(a, 1e-6)}, std::vector<PixelObservation>{far}, 13.8), (std::vector<int>{-1}));
  // Within the geometric gate the confident box wins over the unconfident one, though the
  // unconfident one is nearer in its own (wide) sigma.
  PixelObservation confident{0, 0, pa + Eigen::Vector2d(2.0, 0.0), 1.0};
  PixelObservation unconfident{0, 0, pa + Eigen::Vector2d(1.0, 0.0), 20.0};
  unconfident.gate_sigma_px = 1.0;
  EXPECT_EQ(AssociateGlobal(cam, {At(a, 1e-6)}, std::vector<PixelObservation>{unconfident, confident}, 13.8),
            (std::vector<int>{1}));
  // Without a gate sigma of its own the box gates on sigma_px, as before.
  far.gate_sigma_px = 0.0;
  EXPECT_EQ(AssociateGlobal(cam, {At(a, 1e-6)}, std::vector<PixelObservation>{far}, 13.8), (std::vector<int>{0}));
}

TEST(AssociateGlobal, TracksBehindTheCameraAreNeverAssigned) {
  const Camera cam = test::RingCameras(4)[0];
  const Eigen::Vector3d behind = cam.centre_in_world() + (cam.centre_in_world() - Eigen::Vector3d(0.8, -0.8, 0.75));
  const std::vector<PixelObservation> dets = {{0, 0, Eigen::Vector2d(640, 360), 50.0}};
  const auto match = AssociateGlobal(cam, {At(behind, 1.0)}, dets, 13.8);
  EXPECT_EQ(match, (std::vector<int>{-1}));
}

TEST(AssociateNearestRay, PicksTheNearestTrackInFront) {
  const Ray ray{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  const std::vector<Eigen::Vector3d> tracks = {{1, 0.05, 0}, {2, 0.02, 0}, {-1, 0, 0}, {3, 0.5, 0}};
  EXPECT_EQ(AssociateNearestRay({ray}, tracks, 0.1), (std::vector<int>{1}));
  EXPECT_EQ(AssociateNearestRay({ray}, tracks, 0.01), (std::vector<int>{-1}));
}

}  // namespace
}  // namespace mvtrack
