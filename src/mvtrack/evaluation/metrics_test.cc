// The metric definitions pinned on hand-made cases. Every expected value is derived in the
// comment above it; threshold 0.15 m (default), 30 fps, objects 1 m apart unless stated.

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/evaluation/test_scene.h"

namespace mvtrack {
namespace {

using test::AddTrack;
using test::AddTruth;
using test::At;
using test::Evaluate;
using test::Fixed;

// An offset giving HOTA similarity S = 1 - 0.03375 / 0.15 = 0.775, between the alphas 0.75
// and 0.80: 15 of the 19 alphas (0.05..0.75) accept the pair, 4 (0.80..0.95) do not.
constexpr double kOffset775 = 0.03375;

TEST(Metrics, PerfectTracks) {
  // Two static objects, frames 0..9, tracked exactly: 20 truth points, 20 matches at d = 0.
  // MOTA = 1 - 0/20 = 1, MOTP = 0; IDTP = 20 -> IDF1 = 1; S = 1 everywhere, every alpha has
  // TP = 20, FN = FP = 0 and each pair 10/(10+10-10) = 1 -> DetA = AssA = LocA = HOTA = 1.
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTruth(truth, 2, "cup", 0, 9, Fixed(At(1)));
  AddTrack(tracks, 7, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 8, "cup", 0, 9, Fixed(At(1)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.clear.num_truth, 20);
  EXPECT_DOUBLE_EQ(m.clear.mota, 1.0);
  EXPECT_DOUBLE_EQ(m.clear.motp_cm, 0.0);
  EXPECT_EQ(m.clear.false_positives + m.clear.false_negatives + m.clear.id_switches + m.clear.fragmentations, 0);
  EXPECT_EQ(m.clear.mostly_tracked, 2);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 1.0);
  EXPECT_DOUBLE_EQ(m.hota.hota, 1.0);
  EXPECT_DOUBLE_EQ(m.hota.deta, 1.0);
  EXPECT_DOUBLE_EQ(m.hota.assa, 1.0);
  EXPECT_DOUBLE_EQ(m.hota.loca, 1.0);
  EXPECT_DOUBLE_EQ(m.positions.rms_resting_cm, 0.0);
  EXPECT_TRUE(std::isnan(m.positions.rms_moving_cm));  // nothing moves
  EXPECT_EQ(m.positions.num_final_within, 2);
}

TEST(Metrics, DroppedSegment) {
  // One object, frames 0..9; its track misses frames 4..6 and is 3.375 cm off elsewhere.
  // CLEAR: 7 matches, FN = 3 -> MOTA = 1 - 3/10 = 0.7, MOTP = 3.375 cm; matched pattern
  // 1111000111 has one matched->missed change -> Frag = 1; 7/10 -> partially tracked.
  // IDTP = 7, IDFN = 3, IDFP = 0 -> IDF1 = 14/17.
  // HOTA: A = 7/(10+7-7) = 0.7. 15 alphas: TP 7, FN 3 -> DetA 0.7, AssA 7*0.7/7 = 0.7,
  // HOTA 0.7, LocA 0.775; 4 alphas: TP 0 -> DetA = AssA = HOTA = 0, LocA = 1 (TrackEval's
  // 1e-10/1e-10). Means: HOTA = DetA = AssA = 15*0.7/19, LocA = (15*0.775 + 4)/19.
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 5, "cup", 0, 3, Fixed(At(kOffset775)));
  AddTrack(tracks, 5, "cup", 7, 9, Fixed(At(kOffset775)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.clear.num_matches, 7);
  EXPECT_EQ(m.clear.false_negatives, 3);
  EXPECT_EQ(m.clear.false_positives, 0);
  EXPECT_EQ(m.clear.id_switches, 0);
  EXPECT_EQ(m.clear.fragmentations, 1);
  EXPECT_EQ(m.clear.partially_tracked, 1);
  EXPECT_NEAR(m.clear.mota, 0.7, 1e-12);
  EXPECT_NEAR(m.clear.motp_cm, 3.375, 1e-9);
  EXPECT_EQ(m.identity.idtp, 7);
  EXPECT_EQ(m.identity.idfn, 3);
  EXPECT_NEAR(m.identity.idf1, 14.0 / 17.0, 1e-12);
  EXPECT_NEAR(m.hota.hota, 15 * 0.7 / 19, 1e-9);
  EXPECT_NEAR(m.hota.deta, 15 * 0.7 / 19, 1e-9);
  EXPECT_NEAR(m.hota.assa, 15 * 0.7 / 19, 1e-9);
  EXPECT_NEAR(m.hota.loca, (15 * 0.775 + 4) / 19, 1e-9);
  EXPECT_NEAR(m.hota.hota_at_alpha[14], 0.7, 1e-9);  // alpha 0.75
  EXPECT_DOUBLE_EQ(m.hota.hota_at_alpha[15], 0.0);   // alpha 0.80
  EXPECT_NEAR(m.positions.rms_resting_cm, 3.375, 1e-9);
  EXPECT_EQ(m.positions.num_final_within, 1);  // 3.375 cm <= 5 cm at frame 9
}

TEST(Metrics, IdentitySwap) {
  // Objects A (x=0) and B (x=1), frames 0..9; track 10 is on A in 0..4 and on B in 5..9,
  // track 20 the other way round. CLEAR: frame 5 cannot keep the old pairs (1 m away), the
  // new ones are switches for both -> IDSW = 2, MOTA = 1 - 2/20 = 0.9, MOTP = 0.
  // Identity: every pair shares 5 frames, the best matching has IDTP = 10, IDFP = IDFN = 10
  // -> IDF1 = 20/40 = 0.5. HOTA: every alpha TP = 20 -> DetA = 1; the four pairs have 5
  // matches each: AssA = 4 * 5 * 5/(10+10-5) / 20 = 1/3 -> HOTA = sqrt(1/3). Final: each
  // object's identity track sits on the other object at frame 9 -> 0 of 2 within.
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTruth(truth, 2, "cup", 0, 9, Fixed(At(1)));
  AddTrack(tracks, 10, "cup", 0, 4, Fixed(At(0)));
  AddTrack(tracks, 10, "cup", 5, 9, Fixed(At(1)));
  AddTrack(tracks, 20, "cup", 0, 4, Fixed(At(1)));
  AddTrack(tracks, 20, "cup", 5, 9, Fixed(At(0)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.clear.id_switches, 2);
  EXPECT_EQ(m.clear.false_negatives + m.clear.false_positives, 0);
  EXPECT_NEAR(m.clear.mota, 0.9, 1e-12);
  EXPECT_EQ(m.identity.idtp, 10);
  EXPECT_NEAR(m.identity.idf1, 0.5, 1e-12);
  EXPECT_NEAR(m.hota.deta, 1.0, 1e-12);
  EXPECT_NEAR(m.hota.assa, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.hota.hota, std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_EQ(m.positions.num_final_within, 0);
}

TEST(Metrics, FalseTrack) {
  // One object tracked exactly in 0..9 plus a track at x=3 in frames 0..4 (5 points).
  // CLEAR: FP = 5 -> MOTA = 1 - 5/10 = 0.5. IDTP = 10, IDFP = 5 -> IDF1 = 20/25 = 0.8.
  // HOTA: TP 10, FP 5 -> DetA = 10/15, AssA = 1 -> HOTA = sqrt(2/3).
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 2, "cup", 0, 4, Fixed(At(3)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.num_tracks, 2);
  EXPECT_EQ(m.clear.false_positives, 5);
  EXPECT_NEAR(m.clear.mota, 0.5, 1e-12);
  EXPECT_EQ(m.identity.idfp, 5);
  EXPECT_NEAR(m.identity.idf1, 0.8, 1e-12);
  EXPECT_NEAR(m.hota.deta, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.hota.assa, 1.0, 1e-12);
  EXPECT_NEAR(m.hota.hota, std::sqrt(2.0 / 3.0), 1e-12);
}

TEST(Metrics, DuplicateTrack) {
  // One object, frames 0..9; track 1 exact, track 2 a duplicate 3.375 cm away (S = 0.775).
  // CLEAR: Hungarian takes track 1 (d = 0) and keeps it; track 2 is FP in all 10 frames ->
  // MOTA = 1 - 10/10 = 0, MOTP = 0. Identity: both pairs share 10 frames, IDTP = 10,
  // IDFP = 10 -> IDF1 = 20/30. HOTA: per frame row sum 1.775, so
  // A(t,1) = 10/(20*1.775 - 10) = 0.392 > A(t,2) * 0.775 = 7.75/(35.5 - 7.75) * 0.775: track 1
  // matches at every alpha with S = 1: TP 10, FP 10 -> DetA = 0.5, AssA = 1, HOTA = sqrt(0.5).
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 2, "cup", 0, 9, Fixed(At(kOffset775)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.clear.false_positives, 10);
  EXPECT_EQ(m.clear.id_switches, 0);
  EXPECT_NEAR(m.clear.mota, 0.0, 1e-12);
  EXPECT_NEAR(m.clear.motp_cm, 0.0, 1e-12);
  EXPECT_NEAR(m.identity.idf1, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.hota.deta, 0.5, 1e-12);
  EXPECT_NEAR(m.hota.assa, 1.0, 1e-12);
  EXPECT_NEAR(m.hota.loca, 1.0, 1e-12);
  EXPECT_NEAR(m.hota.hota, std::sqrt(0.5), 1e-12);
}

TEST(Metrics, TrackJustBeyondAndJustWithinThreshold) {
  // 15.1 cm > 15 cm: nothing matches. FN = FP = 10 -> MOTA = 1 - 20/10 = -1, MOTP undefined,
  // IDF1 = 0, S = 0 -> HOTA = 0, mostly lost, final not within.
  std::vector<GroundTruthRow> truth;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  std::vector<Tracklet> beyond;
  AddTrack(beyond, 1, "cup", 0, 9, Fixed(At(0.151)));
  const MetricSet m = Evaluate(truth, beyond).overall;
  EXPECT_EQ(m.clear.false_negatives, 10);
  EXPECT_EQ(m.clear.false_positives, 10);
  EXPECT_NEAR(m.clear.mota, -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(m.clear.motp_cm));
  EXPECT_EQ(m.clear.mostly_lost, 1);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 0.0);
  EXPECT_DOUBLE_EQ(m.hota.hota, 0.0);
  EXPECT_EQ(m.positions.num_final_within, 0);
  // 14.9 cm: all match (MOTA 1, MOTP 14.9 cm), yet S = 1/150 only passes no alpha >= 0.05 ->
  // HOTA = 0; the final position is 14.9 cm > 5 cm away -> not within.
  std::vector<Tracklet> within;
  AddTrack(within, 1, "cup", 0, 9, Fixed(At(0.149)));
  const MetricSet w = Evaluate(truth, within).overall;
  EXPECT_NEAR(w.clear.mota, 1.0, 1e-12);
  EXPECT_NEAR(w.clear.motp_cm, 14.9, 1e-9);
  EXPECT_NEAR(w.identity.idf1, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.hota.hota, 0.0);
  EXPECT_EQ(w.positions.num_final_within, 0);
}

TEST(Metrics, PreviousMatchIsKeptWithinThreshold) {
  // py-motmetrics' rule: frame 0 matches the object (x=0) to track 1 (x=0.10). In frame 1 a
  // track 2 appears exactly on the object; track 1 is still within 15 cm, so the pair is
  // kept (no switch) and track 2 is FP: MOTA = 1 - 1/2 = 0.5, MOTP = 10 cm.
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 1, Fixed(At(0)));
  AddTrack(tracks, 1, "cup", 0, 1, Fixed(At(0.10)));
  AddTrack(tracks, 2, "cup", 1, 1, Fixed(At(0)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.clear.id_switches, 0);
  EXPECT_EQ(m.clear.false_positives, 1);
  EXPECT_NEAR(m.clear.mota, 0.5, 1e-12);
  EXPECT_NEAR(m.clear.motp_cm, 10.0, 1e-9);
}

TEST(Metrics, SwitchAfterAGapIsCounted) {
  // Object matched to track 1 in frames 0..2, unmatched in 3, matched to track 2 in 4..5:
  // the last match (track 1) is remembered across the gap -> IDSW = 1; FN = 1, Frag = 1 ->
  // MOTA = 1 - 2/6.
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 5, Fixed(At(0)));
  AddTrack(tracks, 1, "cup", 0, 2, Fixed(At(0)));
  AddTrack(tracks, 2, "cup", 4, 5, Fixed(At(0)));
  const MetricSet m = Evaluate(truth, tracks).overall;
  EXPECT_EQ(m.clear.id_switches, 1);
  EXPECT_EQ(m.clear.false_negatives, 1);
  EXPECT_EQ(m.clear.fragmentations, 1);
  EXPECT_NEAR(m.clear.mota, 1.0 - 2.0 / 6.0, 1e-12);
}

}  // namespace
}  // namespace mvtrack
