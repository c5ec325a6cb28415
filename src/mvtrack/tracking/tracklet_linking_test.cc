#include "mvtrack/tracking/tracklet_linking.h"

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// A tracklet of `cls` at `x` (metres, on a line) over frames [first, last], each point known to
// 1 cm per axis (a resting object's written sigma).
Tracklet Line(int id, const std::string& cls, int first, int last, double x0, double x1, int num_cameras = 0) {
  Tracklet t;
  t.id = id;
  t.class_name = cls;
  for (int f = first; f <= last; ++f) {
    TrajectoryPoint p;
    p.frame = f;
    p.position_in_world = Eigen::Vector3d(x0 + (x1 - x0) * (f - first) / std::max(1, last - first), 0, 0.75);
    p.covariance_m2 = 1e-4 * Eigen::Matrix3d::Identity();
    p.num_cameras = num_cameras;
    t.points.push_back(p);
  }
  return t;
}

TEST(LinkTracklets, JoinsAnObjectLostForAWhileAndNothingElse) {
  TrackletLinkOptions o;  // 0.2 m + 1 m/s, gaps up to 10 s, 1 s overlap
  std::vector<Tracklet> t = {
      Line(0, "plate", 0, 99, 0.0, 0.0),      // a plate, carried away at frame 100 ...
      Line(1, "plate", 160, 299, 1.5, 1.5),   // ... put down 1.5 m away 2 s later (reach 3.2 m)
      Line(2, "cup", 0, 299, 1.6, 1.6),       // another class, never joined
      Line(3, "plate", 0, 299, 6.0, 6.0),     // a second plate that stays
      Line(4, "plate", 250, 299, 6.5, 6.5),   // born 0.5 m beside the second plate while it lives (overlap 50
                                              // frames > 1 s; 6.5 m from the first): a different object
  };
  const TrackletLinkReport r = LinkTracklets(o, 30.0, &t);
  EXPECT_EQ(r.links, 1);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].class_name, "plate");
  EXPECT_EQ(t[0].points.size(), 100u + 140u);  // the gap stays a gap
  EXPECT_EQ(t[0].points.front().frame, 0);
  EXPECT_EQ(t[0].points[99].frame, 99);
  EXPECT_EQ(t[0].points[100].frame, 160);
  EXPECT_EQ(t[0].points.back().frame, 299);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(t[i].id, i);
  EXPECT_EQ(t[3].points.front().frame, 250);
}

TEST(LinkTracklets, TooFarOrTooLateStaysApartAndOverlapKeepsTheLaterPoints) {
  TrackletLinkOptions o;
  // 3.5 m in 2 s is beyond 0.2 + 1.5 m/s · 2 s; a start 11 s later is beyond the gap.
  std::vector<Tracklet> far = {Line(0, "plate", 0, 99, 0, 0), Line(1, "plate", 160, 200, 3.5, 3.5)};
  EXPECT_EQ(LinkTracklets(o, 30.0, &far).links, 0);
  std::vector<Tracklet> late = {Line(0, "plate", 0, 99, 0, 0), Line(1, "plate", 100 + 330, 500, 0.1, 0.1)};
  o.longer_gaps = false;
  EXPECT_EQ(LinkTracklets(o, 30.0, &late).links, 0);
  o.longer_gaps = true;
  // A duplicate born 10 frames before the first ends, at its place: joined, frames 90..99
  // taken from the later tracklet.
  std::vector<Tracklet> overlap = {Line(0, "plate", 0, 99, 0, 0), Line(1, "plate", 90, 200, 0.05, 0.05)};
  EXPECT_EQ(LinkTracklets(o, 30.0, &overlap).links, 1);
  ASSERT_EQ(overlap.size(), 1u);
  ASSERT_EQ(overlap[0].points.size(), 201u);
  EXPECT_DOUBLE_EQ(overlap[0].points[90].position_in_world.x(), 0.05);
  EXPECT_DOUBLE_EQ(overlap[0].points[89].position_in_world.x(), 0.0);
  // Two ends competing for one start: the nearer one gets it.
  std::vector<Tracklet> two = {Line(0, "fork", 0, 99, 0.0, 0.0), Line(1, "fork", 0, 99, 0.5, 0.5),
                               Line(2, "fork", 130, 200, 0.45, 0.45)};
  EXPECT_EQ(LinkTracklets(o, 30.0, &two).links, 1);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_DOUBLE_EQ(two[1].points.front().position_in_world.x(), 0.5);
  EXPECT_EQ(two[1].points.back().frame, 200);
  EXPECT_EQ(two[0].points.back().frame, 99);
  o.enabled = false;
  std::vector<Tracklet> off = {Line(0, "plate", 0, 99, 0, 0), Line(1, "plate", 100, 200, 0, 0)};
  EXPECT_EQ(LinkTracklets(o, 30.0, &off).links, 0);
  EXPECT_EQ(off.size(), 2u);
  o.distance_m = 0.0;
  EXPECT_THROW(o.Check(), OptionError);
}

// A fork's track that lost it when it was picked up stays where it lay on one camera's boxes
// (a ghost there) for 1.5 s, while the fork is carried 1.5 m away and found again. The gap
// counts from the last frame two cameras fixed the first track (reach 0.2 + 1.7 s · 1 m/s),
// and the joined tracklet leaves out the single-camera tail.
TEST(LinkTracklets, TheGapCountsFromTheLastFrameTwoCamerasFixed) {
  TrackletLinkOptions o;
  Tracklet lost = Line(0, "fork", 0, 144, 0.0, 0.0, 3);
  for (TrajectoryPoint& p : lost.points)
    if (p.frame >= 100) p.num_cameras = p.frame % 2;  // one camera or none after frame 99
  std::vector<Tracklet> t = {lost, Line(1, "fork", 150, 250, 1.5, 1.6, 3)};
  EXPECT_EQ(LinkTracklets(o, 30.0, &t).links, 1);
  ASSERT_EQ(t.size(), 1u);
  ASSERT_EQ(t[0].points.size(), 100u + 101u);
  EXPECT_EQ(t[0].points[99].frame, 99);
  EXPECT_EQ(t[0].points[100].frame, 150);
  // Measured by two cameras to its end at frame 144, the same first track is 6 frames from the
  // start: 1.5 m is beyond 0.2 m + 0.2 s · 1 m/s, two objects.
  std::vector<Tracklet> fixed = {Line(0, "fork", 0, 144, 0.0, 0.0, 2), Line(1, "fork", 150, 250, 1.5, 1.6, 3)};
  EXPECT_EQ(LinkTracklets(o, 30.0, &fixed).links, 0);
}

// longer_gaps: a fork lost for 25 s (carried where one camera alone saw it) and found 1 m away
// is joined in a later round (gaps up to 20 s, then 40 s); without longer_gaps it stays apart.
// The rounds stop at the trial's span, and a max_gap_s of 0 does not double.
TEST(LinkTracklets, LongerGapsJoinWhatIsLeftInDoublingRounds) {
  TrackletLinkOptions o;
  const auto lost_for_25_s = [] { return std::vector<Tracklet>{Line(0, "fork", 0, 99, 0, 0), Line(1, "fork", 850, 999, 1, 1)}; };
  std::vector<Tracklet> t = lost_for_25_s();
  TrackletLinkReport r = LinkTracklets(o, 30.0, &t);
  EXPECT_EQ(r.links, 1);
  EXPECT_EQ(r.links_longer_gaps, 1);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].points.size(), 100u + 150u);
  o.longer_gaps = false;
  t = lost_for_25_s();
  r = LinkTracklets(o, 30.0, &t);
  EXPECT_EQ(r.links, 0);
  EXPECT_EQ(r.links_longer_gaps, 0);
  o.longer_gaps = true;
  o.max_gap_s = 0.0;
  t = lost_for_25_s();
  EXPECT_EQ(LinkTracklets(o, 30.0, &t).links, 0);
}

// Shortest gap first: two forks 0.3 m from a fork found at frame 600, one lost 17 s before
// (its d / reach 0.01), one lost 1.7 s before (0.11). One assignment over every gap would give
// the start to the first; the first round (gaps up to 10 s) gives it to the second, and the
// first is left without (no start of its class after it).
TEST(LinkTracklets, ShorterGapsAreDecidedFirst) {
  const TrackletLinkOptions o;
  std::vector<Tracklet> t = {Line(0, "fork", 0, 99, 0.0, 0.0), Line(1, "fork", 0, 549, 0.6, 0.6),
                             Line(2, "fork", 600, 700, 0.3, 0.3)};
  const TrackletLinkReport r = LinkTracklets(o, 30.0, &t);
  EXPECT_EQ(r.links, 1);
  EXPECT_EQ(r.links_longer_gaps, 0);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].points.back().frame, 99);
  EXPECT_DOUBLE_EQ(t[1].points.front().position_in_world.x(), 0.6);
  EXPECT_EQ(t[1].points.back().frame, 700);
}

// A knife that two cameras rarely detect at once: its track ends, and 8 s later a new one starts
// 1 cm from where it lay. Joined and at one place (1 cm against sigmas of 1 cm), it is written
// through the gap, interpolated and marked as measured by no camera. Put down 10 cm away (10
// sigmas) it was moved: joined, the gap stays a gap. And with fill_gaps_at_rest false, too.
TEST(LinkTracklets, AnObjectAtOnePlaceBeforeAndAfterAGapIsWrittenThroughIt) {
  TrackletLinkOptions o;
  const auto stayed = [](double x_after) {
    return std::vector<Tracklet>{Line(0, "knife", 0, 99, 0.0, 0.0, 2), Line(1, "knife", 340, 599, x_after, x_after, 2)};
  };
  std::vector<Tracklet> t = stayed(0.01);
  TrackletLinkReport r = LinkTracklets(o, 30.0, &t);
  EXPECT_EQ(r.links, 1);
  EXPECT_EQ(r.gaps_filled, 1);
  ASSERT_EQ(t.size(), 1u);
  ASSERT_EQ(t[0].points.size(), 600u);
  for (int f = 0; f < 600; ++f) ASSERT_EQ(t[0].points[f].frame, f);
  const TrajectoryPoint& middle = t[0].points[220];  // halfway between frames 99 and 340
  EXPECT_EQ(middle.num_cameras, 0);
  EXPECT_NEAR(middle.position_in_world.x(), 0.01 * 121.0 / 241.0, 1e-12);
  EXPECT_NEAR(middle.covariance_m2(0, 0), 1e-4, 1e-12);
  EXPECT_EQ(t[0].points[99].num_cameras, 2);
  EXPECT_EQ(t[0].points[340].num_cameras, 2);

  t = stayed(0.10);
  r = LinkTracklets(o, 30.0, &t);
  EXPECT_EQ(r.links, 1);
  EXPECT_EQ(r.gaps_filled, 0);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].points.size(), 100u + 260u);

  o.fill_gaps_at_rest = false;
  t = stayed(0.01);
  r = LinkTracklets(o, 30.0, &t);
  EXPECT_EQ(r.gaps_filled, 0);
  EXPECT_EQ(t[0].points.size(), 100u + 260u);
}

// With the detections' evidence, a gap at one place is written between sightings at most
// reach_s apart, as a live track coasts between measurements. The knife's gap (frames 100-339,
// 8 s at 30 fps, reach 3.3 s = 100 frames): seen every 60 frames from frame 130 to 310, it is
// written through; seen at frame 130 only, just within 100 frames of the earlier end (frames
// 100-129) and nothing after; never seen, nothing (240 frames > 100 between the ends). The
// evidence is asked about the gap's frames and the place between the two ends.
TEST(LinkTracklets, AGapIsWrittenOnlyBetweenSightingsWithinTheMissedTime) {
  const TrackletLinkOptions o;
  const auto stayed = [] {
    return std::vector<Tracklet>{Line(0, "knife", 0, 99, 0.0, 0.0, 2), Line(1, "knife", 340, 599, 0.01, 0.01, 2)};
  };
  const auto seen_at = [](std::vector<int> frames) {
    return [frames](std::vector<RestingGap>* gaps) {
      ASSERT_EQ(gaps->size(), 1u);
      RestingGap& gap = gaps->front();
      EXPECT_EQ(gap.class_name, "knife");
      EXPECT_EQ(gap.begin, 100);
      EXPECT_EQ(gap.end, 340);
      EXPECT_NEAR(gap.position_in_world.x(), 0.005, 1e-12);
      ASSERT_EQ(gap.seen.size(), 240u);
      std::fill(gap.seen.begin(), gap.seen.end(), 0);
      for (int f : frames) gap.seen[static_cast<size_t>(f - gap.begin)] = 1;
    };
  };
  std::vector<Tracklet> t = stayed();
  EXPECT_EQ(LinkTracklets(o, 30.0, &t, seen_at({130, 190, 250, 310}), 100.0 / 30.0).gaps_filled, 1);
  EXPECT_EQ(t[0].points.size(), 600u);
  t = stayed();
  EXPECT_EQ(LinkTracklets(o, 30.0, &t, seen_at({130}), 100.0 / 30.0).gaps_filled, 1);
  ASSERT_EQ(t[0].points.size(), 100u + 31u + 260u);
  EXPECT_EQ(t[0].points[130].frame, 130);
  EXPECT_EQ(t[0].points[131].frame, 340);
  t = stayed();
  const TrackletLinkReport r = LinkTracklets(o, 30.0, &t, seen_at({}), 100.0 / 30.0);
  EXPECT_EQ(r.links, 1);
  EXPECT_EQ(r.gaps_filled, 0);
  EXPECT_EQ(t[0].points.size(), 100u + 260u);
}

// A fork lies at 0 m; its first track ends at frame 99, a second track of the class (an identity
// the linking leaves apart: it began 49 frames before the first ended, more than the 1 s overlap
// allowed, and the later start is 3 cm nearer the first end) holds it 3 cm off from frame 50 to
// 250, and the fork's own track returns at frame 350. Through the gap the fork is written only
// where the other track was not: frames 251-349.
TEST(LinkTracklets, AFilledGapLeavesOutTheFramesAnotherTrackletHeldThePlace) {
  const TrackletLinkOptions o;
  std::vector<Tracklet> t = {Line(0, "fork", 0, 99, 0.0, 0.0, 2), Line(1, "fork", 50, 250, 0.03, 0.03, 2),
                             Line(2, "fork", 350, 599, 0.0, 0.0, 2)};
  const TrackletLinkReport r = LinkTracklets(o, 30.0, &t);
  EXPECT_EQ(r.links, 1);
  EXPECT_EQ(r.gaps_filled, 1);
  ASSERT_EQ(t.size(), 2u);
  const Tracklet& fork = t[0];
  ASSERT_EQ(fork.points.size(), 100u + 99u + 250u);
  EXPECT_EQ(fork.points[99].frame, 99);
  EXPECT_EQ(fork.points[100].frame, 251);
  EXPECT_EQ(fork.points[100].num_cameras, 0);
  EXPECT_EQ(fork.points[198].frame, 349);
  EXPECT_EQ(fork.points[199].frame, 350);
  EXPECT_EQ(t[1].points.size(), 201u);
}

}  // namespace
}  // namespace mvtrack
