// The hypothesiser: the gated cost of a (track, detection) pair of one camera, its box terms
// (the box height's truncated log-ratio, the reading of a box cut at the bottom), and the
// cost matrix of a camera's tracks and detections. The assignment on these costs is
// assignment_test.cc.

#include "mvtrack/tracking/hypothesiser.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "mvtrack/tracking/assignment.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

using test::At;

// A track at pixel (100, 200) whose H P Hᵀ is [[4, 1], [1, 2]] px².
LinearisedTrack HandMadeTrack() {
  LinearisedTrack t;
  t.visible = true;
  t.pixel.predicted_px = Eigen::Vector2d(100.0, 200.0);
  t.pixel.hph << 4.0, 1.0, 1.0, 2.0;
  return t;
}

// With sigma 1 px, S = [[5, 1], [1, 3]], det S = 14; the innovation (2, -1) has
// d² = νᵀ S⁻¹ ν = (3·4 + 2·2 + 5·1) / 14 = 1.5 exactly. The cost is d² + ln det S.
TEST(ScorePair, CostsTheNegativeLogLikelihoodInsideTheGate) {
  const LinearisedTrack t = HandMadeTrack();
  PixelObservation d{0, 0, Eigen::Vector2d(102.0, 199.0), 1.0};
  const PairCost inside = ScorePair(t, d, 13.8, BoxTerms{});
  EXPECT_NEAR(inside.cost, 1.5 + std::log(14.0), 1e-12);
  EXPECT_NEAR(inside.log_det, std::log(14.0), 1e-12);
  EXPECT_FALSE(inside.cut);
  // The gate includes its bound: d² = 1.5 passes a gate of 1.5, not one a hair below.
  EXPECT_NEAR(ScorePair(t, d, 1.5, BoxTerms{}).cost, 1.5 + std::log(14.0), 1e-12);
  const PairCost outside = ScorePair(t, d, 1.4999, BoxTerms{});
  EXPECT_TRUE(std::isinf(outside.cost));
  EXPECT_FALSE(outside.cut);
  // Exactly on the prediction: d² = 0, the cost is ln det S alone.
  d.pixel = t.pixel.predicted_px;
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{}).cost, std::log(14.0), 1e-12);
}

// The gate is taken with the detection's gate sigma, the cost with its sigma_px: a low
// confidence (sigma_px 2, gate sigma 1) neither widens the gate nor enters it.
TEST(ScorePair, GatesOnTheGateSigmaAndCostsOnSigmaPx) {
  const LinearisedTrack t = HandMadeTrack();
  PixelObservation d{0, 0, Eigen::Vector2d(102.0, 199.0), 2.0};
  d.gate_sigma_px = 1.0;
  // Gate: S = [[5, 1], [1, 3]] gives d² = 1.5. Cost: S = [[8, 1], [1, 6]], det 47,
  // d² = (6·4 + 2·2 + 8·1) / 47 = 36 / 47.
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{}).cost, 36.0 / 47.0 + std::log(47.0), 1e-12);
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{}).log_det, std::log(47.0), 1e-12);
  // A gate of 1.4 refuses the pair on its gate d² (1.5), though its cost d² is 0.77.
  EXPECT_TRUE(std::isinf(ScorePair(t, d, 1.4, BoxTerms{}).cost));
  // Without a gate sigma of its own it is gated on sigma_px: d² 0.77 passes 1.4.
  d.gate_sigma_px = 0.0;
  EXPECT_NEAR(ScorePair(t, d, 1.4, BoxTerms{}).cost, 36.0 / 47.0 + std::log(47.0), 1e-12);
  // A gate sigma larger than sigma_px (the paper's widening gate) lets a far box in.
  d.sigma_px = 1.0;
  d.gate_sigma_px = 3.0;
  d.pixel = Eigen::Vector2d(106.0, 197.0);  // 3 times the innovation above, at sigma 1: d² = 1.5 · 9 = 13.5
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{}).cost, 13.5 + std::log(14.0), 1e-9);
  d.gate_sigma_px = 0.0;
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{}).cost, 13.5 + std::log(14.0), 1e-9);
  EXPECT_TRUE(std::isinf(ScorePair(t, d, 13.4, BoxTerms{}).cost));
  d.gate_sigma_px = 3.0;  // S = hph + 9 I = [[13, 1], [1, 11]] at the gate: d² = (11·36 + 2·18 + 13·9) / 142
  EXPECT_NEAR(ScorePair(t, d, (11.0 * 36 + 2 * 18 + 13.0 * 9) / 142.0 + 1e-9, BoxTerms{}).cost,
              13.5 + std::log(14.0), 1e-9);
  EXPECT_TRUE(std::isinf(ScorePair(t, d, (11.0 * 36 + 2 * 18 + 13.0 * 9) / 142.0 - 1e-9, BoxTerms{}).cost));
}

// The box-height term: z = ln(box / predicted) / sigma adds min(z², 4), only where both
// heights are known and the term is on.
TEST(ScorePair, AddsTheTruncatedBoxHeightTerm) {
  LinearisedTrack t = HandMadeTrack();
  PixelObservation d{0, 0, Eigen::Vector2d(102.0, 199.0), 1.0};
  const double base = 1.5 + std::log(14.0);
  t.predicted_height_px = 100.0;
  d.box_height_px = 110.0;
  const double z = std::log(1.1) / 0.2;
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{0.2}).cost, base + z * z, 1e-12);
  // Symmetric in the log: a box 1/1.1 as tall costs the same.
  d.box_height_px = 100.0 / 1.1;
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{0.2}).cost, base + z * z, 1e-12);
  // Half the height is 3.5 sigmas: truncated at 2 (4 in the cost).
  d.box_height_px = 50.0;
  ASSERT_GT(std::pow(std::log(0.5) / 0.2, 2), kBoxHeightTruncationD2);
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{0.2}).cost, base + 4.0, 1e-12);
  // Off: no sigma, no box height, no predicted height.
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{0.0}).cost, base, 1e-12);
  d.box_height_px = 0.0;
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{0.2}).cost, base, 1e-12);
  d.box_height_px = 50.0;
  t.predicted_height_px = 0.0;
  EXPECT_NEAR(ScorePair(t, d, 13.8, BoxTerms{0.2}).cost, base, 1e-12);
  // The gate is on the pixel alone: a perfect height does not let a far box in.
  t.predicted_height_px = 100.0;
  d.box_height_px = 100.0;
  d.pixel = Eigen::Vector2d(110.0, 190.0);
  EXPECT_TRUE(std::isinf(ScorePair(t, d, 13.8, BoxTerms{0.2}).cost));
}

// A box shorter than predicted may be a box cut at the bottom: scored by its top against the
// track's top at the reading's prior cost, without the height term; the cheaper reading counts.
TEST(ScorePair, ReadsAShortBoxAsCutWhereThatIsCheaper) {
  LinearisedTrack t = HandMadeTrack();
  t.predicted_height_px = 100.0;
  t.top_visible = true;
  t.top.predicted_px = Eigen::Vector2d(100.0, 150.0);  // H P Hᵀ 0: S = I at sigma 1
  const double cut_cost = CutBoxCost(0.12);
  ASSERT_NEAR(cut_cost, 2.0 * std::log(0.88 / 0.12), 1e-12);
  PixelObservation d{0, 0, Eigen::Vector2d(100.0, 170.0), 1.0};  // far below the top, far from the centre
  d.box_height_px = 40.0;
  d.top_px = Eigen::Vector2d(101.0, 150.0);  // 1 px from the track's top: d² = 1, ln det S = 0
  d.top_known = true;
  const BoxTerms box{0.2, cut_cost};
  const PairCost cut = ScorePair(t, d, 13.8, box);
  EXPECT_TRUE(cut.cut);
  EXPECT_NEAR(cut.cost, 1.0 + cut_cost, 1e-12);
  EXPECT_NEAR(cut.log_det, 0.0, 1e-12);
  // Near its centre too, as a whole box it costs 1.5 + ln 14 + min(z², 4) = 8.14 (z = ln 0.4 / 0.2 =
  // -4.6: truncated) > 1 + 3.99: still cut.
  d.pixel = Eigen::Vector2d(102.0, 199.0);
  const double whole = 1.5 + std::log(14.0) + 4.0;
  ASSERT_GT(whole, 1.0 + cut_cost);
  EXPECT_TRUE(ScorePair(t, d, 13.8, box).cut);
  EXPECT_NEAR(ScorePair(t, d, 13.8, box).cost, 1.0 + cut_cost, 1e-12);
  // With a cut reading twelve times as unlikely (p = 0.01: 2 ln 99 = 9.19) the whole reading is cheaper.
  const BoxTerms unlikely{0.2, CutBoxCost(0.01)};
  ASSERT_LT(whole, 1.0 + CutBoxCost(0.01));
  const PairCost not_cut = ScorePair(t, d, 13.8, unlikely);
  EXPECT_FALSE(not_cut.cut);
  EXPECT_NEAR(not_cut.cost, whole, 1e-12);
  EXPECT_NEAR(not_cut.log_det, std::log(14.0), 1e-12);
  // No cut reading for a box as tall as predicted, an unknown top, a track without a top, or
  // the reading off (-1); the top is gated like the centre.
  d.pixel = Eigen::Vector2d(100.0, 170.0);
  PixelObservation tall = d;
  tall.box_height_px = 100.0;
  EXPECT_TRUE(std::isinf(ScorePair(t, tall, 13.8, box).cost));
  PixelObservation no_top = d;
  no_top.top_known = false;
  EXPECT_TRUE(std::isinf(ScorePair(t, no_top, 13.8, box).cost));
  LinearisedTrack topless = t;
  topless.top_visible = false;
  EXPECT_TRUE(std::isinf(ScorePair(topless, d, 13.8, box).cost));
  EXPECT_TRUE(std::isinf(ScorePair(t, d, 13.8, BoxTerms{0.2, -1.0}).cost));
  EXPECT_TRUE(std::isinf(ScorePair(t, d, 0.99, box).cost));
}

// Every pair of a camera's tracks and detections, gated; per track the smallest ln det S of
// its candidates, per detection its number of candidates, and whether the pairs are disjoint.
TEST(ScorePairs, FillsTheGatedCostMatrix) {
  const Camera cam = test::RingCameras(4)[0];
  const Eigen::Vector3d a(0.8, -0.8, 0.8), b(0.5, -1.0, 0.8);
  std::vector<LinearisedTrack> tracks(3);
  ASSERT_TRUE(tracks[0].visible = LinearisePixel(cam, At(a, 0.002), &tracks[0].pixel));
  ASSERT_TRUE(tracks[1].visible = LinearisePixel(cam, At(b, 0.001), &tracks[1].pixel));
  tracks[2] = tracks[0];
  tracks[2].visible = false;  // the camera cannot see it: never a candidate
  const Eigen::Vector2d pa = tracks[0].pixel.predicted_px, pb = tracks[1].pixel.predicted_px;
  ASSERT_GT((pa - pb).norm(), 30.0);  // far outside each other's gates (3.7 px)
  const std::vector<PixelObservation> dets = {{0, 0, pb + Eigen::Vector2d(0.5, 0.0), 1.0},
                                              {0, 0, pa + Eigen::Vector2d(0.0, -0.5), 1.0},
                                              {0, 0, Eigen::Vector2d(5.0, 5.0), 1.0}};
  PairCosts out;
  ScorePairs(tracks, dets, 13.8, BoxTerms{}, &out);
  ASSERT_EQ(out.cost.rows(), 3);
  ASSERT_EQ(out.cost.cols(), 3);
  for (int t = 0; t < 3; ++t)
    for (int d = 0; d < 3; ++d) {
      const double expected = tracks[t].visible ? ScorePair(tracks[t], dets[d], 13.8, BoxTerms{}).cost
                                                : std::numeric_limits<double>::infinity();
      EXPECT_EQ(out.cost(t, d), expected) << t << " " << d;
      EXPECT_FALSE(out.cut(t, d));
    }
  EXPECT_TRUE(std::isfinite(out.cost(0, 1)));
  EXPECT_TRUE(std::isfinite(out.cost(1, 0)));
  EXPECT_TRUE(std::isinf(out.cost(0, 0)));
  // The cost of each pair from its own numbers: d² + ln det S.
  double d2 = 0.0, log_det = 0.0;
  PixelMahalanobis(tracks[0].pixel, dets[1].pixel, 1.0, &d2, &log_det);
  EXPECT_NEAR(out.cost(0, 1), d2 + log_det, 1e-12);
  EXPECT_NEAR(out.min_log_det[0], log_det, 1e-12);
  EXPECT_TRUE(std::isinf(out.min_log_det[2]));
  EXPECT_EQ(out.candidates_per_detection, (std::vector<int>{1, 1, 0}));
  EXPECT_TRUE(out.any);
  EXPECT_TRUE(out.disjoint);
  // A second box by track 0: two candidates for one track, the pairs no longer disjoint; the
  // buffers are reused at the new size.
  std::vector<PixelObservation> more = dets;
  more.push_back({0, 0, pa + Eigen::Vector2d(1.0, 0.0), 1.0});
  ScorePairs(tracks, more, 13.8, BoxTerms{}, &out);
  ASSERT_EQ(out.cost.cols(), 4);
  ASSERT_EQ(out.candidates_per_detection.size(), 4u);
  // (The count of detection 3, track 0's second candidate, is not checked: ScorePairs stops
  // counting a detection's candidates once their track has two, as only `disjoint` needs.)
  EXPECT_EQ(out.candidates_per_detection[0], 1);
  EXPECT_EQ(out.candidates_per_detection[1], 1);
  EXPECT_EQ(out.candidates_per_detection[2], 0);
  EXPECT_TRUE(std::isfinite(out.cost(0, 3)));
  EXPECT_FALSE(out.disjoint);
  EXPECT_TRUE(out.any);
  // Two tracks' candidate in common is no disjoint set either.
  std::vector<LinearisedTrack> twins = {tracks[0], tracks[0]};
  ScorePairs(twins, std::span<const PixelObservation>(dets.data() + 1, 1), 13.8, BoxTerms{}, &out);
  EXPECT_EQ(out.candidates_per_detection, (std::vector<int>{2}));
  EXPECT_FALSE(out.disjoint);
  // No pair inside a gate: nothing.
  ScorePairs(tracks, std::span<const PixelObservation>(dets.data() + 2, 1), 13.8, BoxTerms{}, &out);
  EXPECT_FALSE(out.any);
  EXPECT_TRUE(out.disjoint);
  EXPECT_EQ(out.candidates_per_detection, (std::vector<int>{0}));
}

// The scoring through the assignment (moved from assignment_test.cc).
TEST(Hypothesiser, ALowConfidenceDoesNotWidenTheGate) {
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
TEST(Hypothesiser, BoxHeightsTellApartTwoPeopleOnOneRay) {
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
  // The same decision pair by pair: the height term, z = ln(box / predicted) / 0.2, on top of
  // each pixel cost.
  const double own = std::pow(std::log(1.05) / 0.2, 2), swapped = std::min(std::pow(std::log(1.05 * far_h / near_h) / 0.2, 2), 4.0);
  EXPECT_NEAR(ScorePair(tracks[0], far_box, 13.8, BoxTerms{0.2}).cost,
              ScorePair(tracks[0], far_box, 13.8, BoxTerms{}).cost + own, 1e-9);
  EXPECT_NEAR(ScorePair(tracks[1], far_box, 13.8, BoxTerms{0.2}).cost,
              ScorePair(tracks[1], far_box, 13.8, BoxTerms{}).cost + swapped, 1e-9);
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
TEST(Hypothesiser, ABoxCutAtTheBottomIsMatchedByItsTop) {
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
  // The partial box's pair, read by its top: on the track's top with a tiny H P Hᵀ, d² ≈ 0
  // and S ≈ sigma² I, so it costs about ln sigma⁴ + the reading's prior cost.
  const PairCost partial_pair = ScorePair(tracks[0], partial, 13.8, with_cut);
  EXPECT_TRUE(partial_pair.cut);
  EXPECT_NEAR(partial_pair.cost, std::log(std::pow(sigma_px, 4)) + CutBoxCost(0.12), 1e-3);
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

}  // namespace
}  // namespace mvtrack
