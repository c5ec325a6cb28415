#include "mvtrack/tracking/assignment.h"

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker_options.h"
#include "mvtrack/util/error.h"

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

// A person 1.7 m tall at `far` and a second one `closer_m` nearer the camera, `aside_m` to
// its side: about on one line of sight.
struct TwoOnOneRay {
  Eigen::Vector3d far, near;
  double far_h = 0.0, near_h = 0.0;  // their box heights [px]
};

TwoOnOneRay PeopleOnOneRay(const Camera& cam, double closer_m, double aside_m) {
  TwoOnOneRay r;
  r.far = Eigen::Vector3d(0.8, -0.8, 0.85);
  const Eigen::Vector3d to_cam = (cam.centre_in_world() - r.far).normalized();
  const Eigen::Vector3d side = to_cam.cross(Eigen::Vector3d::UnitZ()).normalized();
  r.near = r.far + closer_m * to_cam + aside_m * side;
  r.far_h = PredictedBoxHeightPx(cam, r.far, 1.7, MeasuredPoint::kCentre);
  r.near_h = PredictedBoxHeightPx(cam, r.near, 1.7, MeasuredPoint::kCentre);
  return r;
}

// Two people on nearly one ray of the camera, the near one 1.5 m closer: their box centres
// fall a few pixels apart but the near one's box is about twice as tall. The pixels alone pair
// each track with the other's box; with the box-height term each gets its own.
TEST(AssociateGlobal, BoxHeightsTellApartTwoPeopleOnOneRay) {
  const Camera cam = test::RingCameras(4)[0];
  const auto [far, near, far_h, near_h] = PeopleOnOneRay(cam, 1.5, 0.1);
  ASSERT_GT(near_h, 1.8 * far_h);
  std::vector<LinearisedTrack> tracks(2);
  for (int t = 0; t < 2; ++t) {
    tracks[t].visible = LinearisePixel(cam, At(t == 0 ? far : near, 1e-6), &tracks[t].pixel);
    ASSERT_TRUE(tracks[t].visible);
    tracks[t].predicted_height_px = t == 0 ? far_h : near_h;
  }
  // Each box 1.5 sigma from its own track's pixel towards the other's: nearer the other track.
  const Eigen::Vector2d pf = tracks[0].pixel.predicted_px, pn = tracks[1].pixel.predicted_px;
  ASSERT_GT((pn - pf).norm(), 10.0);
  const double sigma_px = 0.4 * (pn - pf).norm();
  PixelObservation far_box{0, 0, pf + 0.6 * (pn - pf), sigma_px}, near_box{0, 0, pn + 0.6 * (pf - pn), sigma_px};
  far_box.box_height_px = 1.05 * far_h;
  near_box.box_height_px = 0.95 * near_h;
  const std::vector<PixelObservation> dets = {far_box, near_box};
  AssociationScratch scratch;
  std::vector<int> match;
  AssociateGlobal(tracks, dets, 13.8, &scratch, &match);
  EXPECT_EQ(match, (std::vector<int>{1, 0}));
  AssociateGlobal(tracks, dets, 13.8, &scratch, &match, BoxTerms{0.2});
  EXPECT_EQ(match, (std::vector<int>{0, 1}));
  // Truncated: the near person's box cut to a tenth of its height by an occluder costs at most
  // 4 more (two sigmas), so it still goes to the near track, the only one it is near.
  near_box.box_height_px = 0.1 * near_h;
  near_box.pixel = pn;
  AssociateGlobal(tracks, std::vector<PixelObservation>{near_box}, 13.8, &scratch, &match, BoxTerms{0.2});
  EXPECT_EQ(match, (std::vector<int>{-1, 0}));
  // Without box heights (0) or predicted heights the term is off.
  std::vector<PixelObservation> no_heights = dets;
  for (PixelObservation& d : no_heights) d.box_height_px = 0.0;
  AssociateGlobal(tracks, no_heights, 13.8, &scratch, &match, BoxTerms{0.2});
  EXPECT_EQ(match, (std::vector<int>{1, 0}));
  for (LinearisedTrack& t : tracks) t.predicted_height_px = 0.0;
  AssociateGlobal(tracks, dets, 13.8, &scratch, &match, BoxTerms{0.2});
  EXPECT_EQ(match, (std::vector<int>{1, 0}));
}

// A far person whose lower body a nearer one hides: the detector's box of the far person
// holds its head and shoulders only (its centre far above the body's), the near person's box
// is whole. Read as whole boxes, the far track takes the near person's box when that person has
// no track of their own; read as possibly cut at the bottom, it takes its own partial box by
// its top, and the near track keeps its whole box.
TEST(AssociateGlobal, ABoxCutAtTheBottomIsMatchedByItsTop) {
  const Camera cam = test::RingCameras(4)[0];
  const auto [far, near, far_h, near_h] = PeopleOnOneRay(cam, 1.2, 0.15);
  std::vector<LinearisedTrack> tracks(2);
  for (int t = 0; t < 2; ++t) {
    const Eigen::Vector3d p = t == 0 ? far : near;
    LinearisedTrack& lin = tracks[t];
    lin.visible = LinearisePixel(cam, At(p, 1e-6), &lin.pixel);
    lin.top_visible = LinearisePixel(cam, At(p + Eigen::Vector3d(0, 0, 0.85), 1e-6), &lin.top);
    lin.top.linearised_at = p;
    ASSERT_TRUE(lin.visible && lin.top_visible);
    lin.predicted_height_px = t == 0 ? far_h : near_h;
  }
  const Eigen::Vector2d far_centre = tracks[0].pixel.predicted_px, far_top = tracks[0].top.predicted_px;
  const Eigen::Vector2d near_centre = tracks[1].pixel.predicted_px;
  // The near box three sigmas from the far track's centre (inside its gate); the far person's
  // partial box, 40 % of its height, hangs from its top.
  const double sigma_px = (near_centre - far_centre).norm() / 3.0;
  PixelObservation near_box{0, 0, near_centre, sigma_px}, partial{0, 0, far_top, sigma_px};
  near_box.box_height_px = near_h;
  near_box.top_px = tracks[1].top.predicted_px;
  near_box.top_known = true;
  partial.box_height_px = 0.4 * far_h;
  partial.top_px = far_top;
  partial.top_known = true;
  partial.pixel = far_top + 0.4 * (far_centre - far_top);  // the centre of the upper 40 % of the body
  ASSERT_GT((partial.pixel - far_centre).norm(), 4.0 * sigma_px);  // outside the far track's gate as a whole box
  const std::vector<PixelObservation> dets = {near_box, partial};
  AssociationScratch scratch;
  std::vector<int> match;
  std::vector<bool> cut;
  const std::vector<LinearisedTrack> far_only = {tracks[0]};
  AssociateGlobal(far_only, dets, 13.8, &scratch, &match, BoxTerms{0.2}, &cut);
  EXPECT_EQ(match, (std::vector<int>{0}));
  EXPECT_EQ(cut, (std::vector<bool>{false}));
  const BoxTerms with_cut{0.2, CutBoxCost(0.12)};
  AssociateGlobal(far_only, dets, 13.8, &scratch, &match, with_cut, &cut);
  EXPECT_EQ(match, (std::vector<int>{1}));
  EXPECT_EQ(cut, (std::vector<bool>{true}));
  AssociateGlobal(tracks, dets, 13.8, &scratch, &match, with_cut, &cut);
  EXPECT_EQ(match, (std::vector<int>{1, 0}));
  EXPECT_EQ(cut, (std::vector<bool>{true, false}));
  // A box taller than the track's class there is never read as cut; nor one whose top is
  // unknown (the image's top edge cut it), nor without box heights.
  partial.top_known = false;
  AssociateGlobal(far_only, std::vector<PixelObservation>{partial}, 13.8, &scratch, &match, with_cut, &cut);
  EXPECT_EQ(match, (std::vector<int>{-1}));
  partial.top_known = true;
  partial.box_height_px = 1.1 * far_h;
  AssociateGlobal(far_only, std::vector<PixelObservation>{partial}, 13.8, &scratch, &match, with_cut, &cut);
  EXPECT_EQ(match, (std::vector<int>{-1}));
  partial.box_height_px = 0.0;
  AssociateGlobal(far_only, std::vector<PixelObservation>{partial}, 13.8, &scratch, &match, with_cut, &cut);
  EXPECT_EQ(match, (std::vector<int>{-1}));
}

// A box can be cut at the bottom only where something covers the bottom: a nearer track's box
// (overlapping across) or the image's bottom edge.
TEST(KeepCutReadingsWhereOccluded, OnlyBehindANearerTrackOrAtTheImageBottom) {
  const Camera cam = test::RingCameras(4)[0];
  const double w = cam.intrinsics().width_px, h = cam.intrinsics().height_px;
  std::vector<LinearisedTrack> tracks(5);
  const auto set = [&](int i, double u, double v, double height_px) {
    tracks[i].visible = tracks[i].top_visible = true;
    tracks[i].pixel.predicted_px = Eigen::Vector2d(u, v);
    tracks[i].predicted_height_px = height_px;
  };
  set(0, 0.3 * w, 0.4 * h, 0.2 * h);                // far, behind track 1
  set(1, 0.3 * w + 0.05 * h, 0.5 * h, 0.3 * h);     // nearer, its box overlapping 0's (half widths 0.075 h)
  set(2, 0.7 * w, 0.4 * h, 0.2 * h);                // as far, nobody in front of it
  set(3, 0.9 * w, h - 0.05 * h, 0.2 * h);           // its box runs past the image's bottom edge
  set(4, 0.3 * w + 0.2 * h, 0.4 * h, 0.2 * h);      // behind 1 too, but beside it (0.15 h apart)
  const std::vector<double> depth_m = {5.0, 3.0, 5.0, 4.0, 5.0};
  KeepCutReadingsWhereOccluded(cam, 0.3, depth_m, &tracks);
  EXPECT_TRUE(tracks[0].top_visible);
  EXPECT_FALSE(tracks[1].top_visible);
  EXPECT_FALSE(tracks[2].top_visible);
  EXPECT_TRUE(tracks[3].top_visible);
  EXPECT_FALSE(tracks[4].top_visible);
}

TEST(CutBoxCost, IsTheLogPriorOddsOfTheReading) {
  EXPECT_NEAR(CutBoxCost(0.5), 0.0, 1e-12);
  EXPECT_NEAR(CutBoxCost(0.12), 2.0 * std::log(0.88 / 0.12), 1e-12);
  EXPECT_EQ(CutBoxCost(0.0), -1.0);
  // The option: a probability, and only with box heights to tell a short box.
  TrackerOptions o;
  o.measurement.cut_box_probability = 0.12;
  EXPECT_THROW(o.Check(), OptionError);
  o.measurement.box_height_log_sigma = 0.2;
  EXPECT_NO_THROW(o.Check());
  o.measurement.cut_box_probability = 1.0;
  EXPECT_THROW(o.Check(), OptionError);
}

TEST(PredictedBoxHeightPx, ProjectsTheUprightExtent) {
  const Camera cam = test::RingCameras(4)[0];
  const Eigen::Vector3d centre(0.8, -0.8, 0.85);
  const double h = PredictedBoxHeightPx(cam, centre, 1.7, MeasuredPoint::kCentre);
  const Eigen::Vector2d top = *cam.ProjectWorld(Eigen::Vector3d(0.8, -0.8, 1.7));
  const Eigen::Vector2d bottom = *cam.ProjectWorld(Eigen::Vector3d(0.8, -0.8, 0.0));
  EXPECT_NEAR(h, (top - bottom).norm(), 1e-9);
  // The bottom centre on the floor spans the same extent.
  EXPECT_NEAR(PredictedBoxHeightPx(cam, Eigen::Vector3d(0.8, -0.8, 0.0), 1.7, MeasuredPoint::kBottom), h, 1e-9);
  // About focal length x height / depth for a camera 3.4 m away looking down at it.
  const double depth = cam.Depth(centre);
  EXPECT_NEAR(h, cam.intrinsics().fy * 1.7 / depth, 0.15 * h);
  EXPECT_EQ(PredictedBoxHeightPx(cam, centre, 0.0, MeasuredPoint::kCentre), 0.0);
  const Eigen::Vector3d behind = cam.centre_in_world() + (cam.centre_in_world() - centre);
  EXPECT_EQ(PredictedBoxHeightPx(cam, behind, 1.7, MeasuredPoint::kCentre), 0.0);
}

TEST(AssociateNearestRay, PicksTheNearestTrackInFront) {
  const Ray ray{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  const std::vector<Eigen::Vector3d> tracks = {{1, 0.05, 0}, {2, 0.02, 0}, {-1, 0, 0}, {3, 0.5, 0}};
  EXPECT_EQ(AssociateNearestRay({ray}, tracks, 0.1), (std::vector<int>{1}));
  EXPECT_EQ(AssociateNearestRay({ray}, tracks, 0.01), (std::vector<int>{-1}));
}

}  // namespace
}  // namespace mvtrack
