// The assignment: one camera's detections to its tracks (global minimum cost with unassigned
// tracks at their gate's cost, the second best for the beam search) and the paper's
// nearest-ray rule. The pair costs it works on are hypothesiser_test.cc; box heights, cut
// boxes and their occlusion test measurement_model_test.cc.

#include "mvtrack/tracking/assignment.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

using test::At;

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

// The cost of the chosen assignment and the second best (multi-hypothesis tracking): one
// track 1 sigma from one box and 3 sigmas from another. Best: the near box, d² + ln det S =
// 1 + ln 81 for S = 9 px² I; second: the far box, 9 + ln 81. With the far box outside the
// gate the second best is the track unassigned: no pair, cost 0.
TEST(AssociateGlobal, ReportsTheCostOfItsChoiceAndTheSecondBest) {
  const Camera cam = test::RingCameras(4)[0];
  const Eigen::Vector3d a(0.8, -0.8, 0.8);
  std::vector<LinearisedTrack> tracks(1);
  tracks[0].visible = LinearisePixel(cam, At(a, 1e-9), &tracks[0].pixel);
  ASSERT_TRUE(tracks[0].visible);
  const Eigen::Vector2d pa = tracks[0].pixel.predicted_px;
  const double sigma_px = 3.0;
  std::vector<PixelObservation> dets = {{0, 0, pa + Eigen::Vector2d(0.0, 3.0 * sigma_px), sigma_px},
                                        {0, 0, pa + Eigen::Vector2d(sigma_px, 0.0), sigma_px}};
  AssociationScratch scratch;
  std::vector<int> match;
  AssociationChoice choice;
  AssociateGlobal(tracks, dets, 13.8, &scratch, &match, {}, nullptr, &choice);
  EXPECT_EQ(match, (std::vector<int>{1}));
  EXPECT_NEAR(choice.cost, 1.0 + std::log(81.0), 1e-6);
  EXPECT_EQ(choice.pairs, 1);
  ASSERT_TRUE(choice.has_alternative);
  EXPECT_EQ(choice.alternative, (std::vector<int>{0}));
  EXPECT_NEAR(choice.alternative_cost, 9.0 + std::log(81.0), 1e-6);
  EXPECT_EQ(choice.alternative_pairs, 1);
  EXPECT_EQ(choice.alternative_cut, (std::vector<bool>{false}));
  dets[0].pixel = pa + Eigen::Vector2d(0.0, 4.0 * sigma_px);
  AssociateGlobal(tracks, dets, 13.8, &scratch, &match, {}, nullptr, &choice);
  EXPECT_EQ(match, (std::vector<int>{1}));
  ASSERT_TRUE(choice.has_alternative);
  EXPECT_EQ(choice.alternative, (std::vector<int>{-1}));
  EXPECT_EQ(choice.alternative_cost, 0.0);
  EXPECT_EQ(choice.alternative_pairs, 0);
  // Not asked for, there is no second best.
  choice.find_alternative = false;
  AssociateGlobal(tracks, dets, 13.8, &scratch, &match, {}, nullptr, &choice);
  EXPECT_EQ(match, (std::vector<int>{1}));
  EXPECT_FALSE(choice.has_alternative);
  choice.find_alternative = true;
  // Two tracks, two boxes: the second best swaps them or leaves one unassigned, whichever the
  // assignment ranks next; it is never the best again.
  tracks.push_back(tracks[0]);
  LinearisePixel(cam, At(a + Eigen::Vector3d(0.0, 0.0, 0.02), 1e-9), &tracks[1].pixel);
  const Eigen::Vector2d pb = tracks[1].pixel.predicted_px;
  dets = {{0, 0, pb + Eigen::Vector2d(0.5, 0.0), sigma_px}, {0, 0, pa + Eigen::Vector2d(0.5, 0.0), sigma_px}};
  AssociateGlobal(tracks, dets, 13.8, &scratch, &match, {}, nullptr, &choice);
  EXPECT_EQ(match, (std::vector<int>{1, 0}));
  ASSERT_TRUE(choice.has_alternative);
  EXPECT_NE(choice.alternative, match);
  EXPECT_EQ(choice.pairs, 2);
  // Without candidates there is nothing to choose.
  AssociateGlobal(tracks, std::vector<PixelObservation>{}, 13.8, &scratch, &match, {}, nullptr, &choice);
  EXPECT_FALSE(choice.has_alternative);
  EXPECT_EQ(choice.cost, 0.0);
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
