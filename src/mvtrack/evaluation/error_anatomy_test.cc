// The error anatomy on hand-made cases: threshold 0.15 m (so 'near' is 0.30 m), 30 fps.

#include <gtest/gtest.h>

#include "mvtrack/evaluation/test_scene.h"

namespace mvtrack {
namespace {

using test::AddTrack;
using test::AddTruth;
using test::At;
using test::Evaluate;
using test::Fixed;

TEST(ErrorAnatomy, SortsEachMissAndFalsePositiveByWhatIsNearIt) {
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  // A cup at rest, frames 0..9, whose track sits 0.2 m off it: 10 misses with a track of its
  // class near, and 10 false positives near an object of their class.
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 11, "cup", 0, 9, Fixed(At(0.2)));
  // A plate carried at 3 m/s (0.1 m a frame), frames 0..4, never tracked: 5 moving misses with
  // none near.
  AddTruth(truth, 2, "plate", 0, 4, [](int f) { return At(5.0 + 0.1 * f, 0.0, 0.0); });
  // A bowl at rest, frames 0..9, tracked well in frames 0..5 and a "plate" track on it in
  // frames 6..9 (the detector's confusion): 4 misses at rest with no bowl track near, and 4
  // false positives on an object of another class.
  AddTruth(truth, 3, "bowl", 0, 9, Fixed(At(0, 3)));
  AddTrack(tracks, 12, "bowl", 0, 5, Fixed(At(0, 3)));
  AddTrack(tracks, 13, "plate", 6, 9, Fixed(At(0.05, 3)));
  // A ghost fork, 2 m from anything, frames 0..2.
  AddTrack(tracks, 14, "fork", 0, 2, Fixed(At(0, -2)));

  const MetricSet m = Evaluate(truth, tracks).overall;
  const ErrorAnatomy& e = m.errors;
  EXPECT_DOUBLE_EQ(e.near_m, 0.30);
  EXPECT_EQ(e.missed_at_rest, 14);
  EXPECT_EQ(e.missed_at_rest_track_near, 10);
  EXPECT_EQ(e.missed_moving, 5);
  EXPECT_EQ(e.missed_moving_track_near, 0);
  EXPECT_EQ(e.false_positives_near_own_class, 10);
  EXPECT_EQ(e.false_positives_on_other_class, 4);
  EXPECT_EQ(e.false_positives_ghost, 3);
  // The sorted errors are exactly CLEAR-MOT's.
  EXPECT_EQ(e.missed_at_rest + e.missed_moving, m.clear.false_negatives);
  EXPECT_EQ(e.false_positives_near_own_class + e.false_positives_on_other_class + e.false_positives_ghost,
            m.clear.false_positives);
}

TEST(ErrorAnatomy, IsInTheReportsTextAndJson) {
  std::vector<GroundTruthRow> truth;
  std::vector<Tracklet> tracks;
  AddTruth(truth, 1, "cup", 0, 9, Fixed(At(0)));
  AddTrack(tracks, 11, "cup", 0, 9, Fixed(At(0.2)));
  const EvaluationReport report = Evaluate(truth, tracks);
  EXPECT_NE(report.ToText().find("FN 10: at rest 10 (10 with a track of its class near, 0 with none)"),
            std::string::npos)
      << report.ToText();
  EXPECT_NE(report.ToText().find("FP 10: near an object of its class 10"), std::string::npos);
  EXPECT_NE(report.ToJson().find("\"missed_at_rest_track_near\": 10"), std::string::npos) << report.ToJson();
}

}  // namespace
}  // namespace mvtrack
