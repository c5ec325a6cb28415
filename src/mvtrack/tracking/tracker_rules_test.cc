// The tracker's rules for data it did not simulate itself (issue 14): depth only from two
// cameras, the tracking volume, class-aware duplicates, births that need two cameras, and the
// heavy-tailed update.

#include <algorithm>

#include <gtest/gtest.h>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker.h"

namespace mvtrack {
namespace {

constexpr int kFrames = 300;

SceneConfig Classes() { return test::MakeScene({{"cereal", true}, {"plate", false}}); }

std::vector<Eigen::Vector3d> Still(const Eigen::Vector3d& p) { return std::vector<Eigen::Vector3d>(kFrames, p); }

TEST(RobustSigma, InflatesOnlyOutlyingDetections) {
  EXPECT_DOUBLE_EQ(RobustSigmaPx(2.0, 1.5, 4.0), 2.0);
  EXPECT_DOUBLE_EQ(RobustSigmaPx(2.0, 10.0, 4.0), 2.0 * std::sqrt(14.0 / 6.0));
  EXPECT_DOUBLE_EQ(RobustSigmaPx(2.0, 10.0, 0.0), 2.0);  // dof 0: Gaussian
  EXPECT_GT(RobustSigmaPx(1.0, 13.0, 4.0), RobustSigmaPx(1.0, 6.0, 4.0));
}

// From frame 100 only camera 0 sees a resting cereal box, its boxes drifting by 0.1 px per
// frame; the other cameras still detect a plate elsewhere, so they miss the box: the track ends
// after max_single_camera_s, its depth along camera 0's ray held until then. Where the other
// cameras detect nothing at all (blind, not missing it), the resting track lives on.
TEST(TrackerRules, OneCameraHoldsDepthAndEndsTheTrack) {
  const auto cameras = test::RingCameras(5);
  const Eigen::Vector3d truth(0.8, -0.8, 0.8);
  const Eigen::Vector3d plate(-0.8, 0.8, 0.8);
  for (const bool others_see_the_plate : {true, false}) {
    SCOPED_TRACE(others_see_the_plate ? "the other cameras miss it" : "the other cameras are blind");
    std::vector<test::SyntheticObject> objects = {{"cereal", Still(truth)}};
    if (others_see_the_plate) objects.push_back({"plate", Still(plate)});
    auto dets = test::ProjectObjects(cameras, objects, kFrames, 0.5, 21);
    for (size_t c = 1; c < cameras.size(); ++c) {
      const int cereal = dets[c].InternClass("cereal");
      for (int f = 100; f < kFrames; ++f)
        std::erase_if(dets[c].frames[f], [&](const Detection& d) { return d.class_id == cereal; });
    }
    const int cereal0 = dets[0].InternClass("cereal");
    for (int f = 100; f < kFrames; ++f)
      for (Detection& d : dets[0].frames[f])
        if (d.class_id == cereal0) d.x_centre_px += 0.1 * (f - 100);
    const TrackerResult r = TrackObjects(cameras, dets, Classes(), TrackerOptions());
    const auto it = std::find_if(r.tracklets.begin(), r.tracklets.end(),
                                 [](const Tracklet& t) { return t.class_name == "cereal"; });
    ASSERT_NE(it, r.tracklets.end());
    EXPECT_EQ(r.tracklets.size(), others_see_the_plate ? 2u : 1u);
    const Tracklet& t = *it;
    if (others_see_the_plate) {
      // Ended after max_single_camera_s (2 s = 60 frames) without a second camera.
      EXPECT_LE(t.points.back().frame, 100 + 60);
      EXPECT_EQ(r.report.tracks_ended_single_camera, 1);
    } else {
      EXPECT_EQ(t.points.back().frame, kFrames - 1);
      EXPECT_EQ(r.report.tracks_ended_single_camera, 0);
    }
    // Along camera 0's ray the track kept its depth (within 2 cm) while one camera measured it.
    const Eigen::Vector3d centre = cameras[0].centre_in_world();
    const double true_depth = (truth - centre).norm();
    for (const TrajectoryPoint& p : t.points)
      EXPECT_NEAR((p.position_in_world - centre).norm(), true_depth, 0.02) << p.frame;
  }
}

TEST(TrackerRules, TracksEndWhereTheVolumeEndsAndKeepTheirPartInside) {
  const auto cameras = test::RingCameras(5);
  // Carried from the table through x = 1.5 m, where the configured volume ends.
  const auto path = test::RestMoveRest({0.8, -0.8, 0.8}, {2.5, -0.8, 0.8}, 100, 200, kFrames);
  const auto dets = test::ProjectObjects(cameras, {{"cereal", path}}, kFrames, 0.5, 5);
  TrackerOptions options;
  options.volume.min_m = {-1.0, -2.0, 0.0};
  options.volume.max_m = {1.5, 1.0, 2.0};
  const TrackerResult r = TrackObjects(cameras, dets, Classes(), options);
  ASSERT_GE(r.tracklets.size(), 1u);
  EXPECT_GE(r.report.tracks_ended_outside_volume, 1);
  for (const Tracklet& t : r.tracklets)
    for (const TrajectoryPoint& p : t.points) EXPECT_LE(p.position_in_world.x(), 1.5) << p.frame;
  EXPECT_EQ(r.tracklets[0].points.front().frame, 0);
}

TEST(TrackerRules, DuplicateDistanceDependsOnTheClass) {
  const auto cameras = test::RingCameras(5);
  // Two objects 0.28 m apart: two plates are two objects, two boxes of a unique class are one.
  const Eigen::Vector3d a(0.7, -0.8, 0.8), b(0.98, -0.8, 0.8);
  const auto plates = test::ProjectObjects(cameras, {{"plate", Still(a)}, {"plate", Still(b)}}, kFrames, 0.5, 3);
  EXPECT_EQ(TrackObjects(cameras, plates, Classes(), TrackerOptions()).tracklets.size(), 2u);
  const auto cereal = test::ProjectObjects(cameras, {{"cereal", Still(a)}, {"cereal", Still(b)}}, kFrames, 0.5, 3);
  const TrackerResult r = TrackObjects(cameras, cereal, Classes(), TrackerOptions());
  EXPECT_EQ(r.tracklets.size(), 1u);
}

// A plate carried onto another (stacked): the two tracks are one place's duplicates after a
// second. The carried plate's track is the better supported one (the resting plate appears 1 s
// later), but it is the one that came there: it ends where they met, and the resting plate's
// track keeps its identity to the end (on the independent simulator a carried plate's track
// slid onto a resting plate and took its identity; s951t01's IDF1 0.807 -> 0.884).
TEST(TrackerRules, TheTrackThatArrivesIsTheDuplicateThatEnds) {
  const auto cameras = test::RingCameras(5);
  const Eigen::Vector3d a(0.4, -0.8, 0.8), b(0.9, -0.8, 0.8);
  auto dets = test::ProjectObjects(
      cameras, {{"plate", test::RestMoveRest(a, b, 100, 130, kFrames)}, {"plate", Still(b)}}, kFrames, 0.3, 5);
  const int first_b_frame = 30;
  for (auto& cam : dets)
    for (int f = 0; f < first_b_frame; ++f)
      cam.frames[f].erase(cam.frames[f].begin() + 1, cam.frames[f].end());  // b is not there yet
  TrackerOptions options;
  options.linking.enabled = false;
  options.input.duplicate_box_iou = 1.0;  // both plates' boxes kept: two tracks that meet
  const TrackerResult r = TrackObjects(cameras, dets, Classes(), options);
  ASSERT_EQ(r.tracklets.size(), 2u);
  EXPECT_EQ(r.report.tracks_merged, 1);
  const Tracklet& carried = r.tracklets[0].points.front().frame == 0 ? r.tracklets[0] : r.tracklets[1];
  const Tracklet& resting = &carried == &r.tracklets[0] ? r.tracklets[1] : r.tracklets[0];
  EXPECT_NEAR(resting.points.front().frame, first_b_frame, 15);
  EXPECT_EQ(resting.points.back().frame, kFrames - 1);
  EXPECT_LT((resting.points.back().position_in_world - b).norm(), 0.02);
  // The carried plate's track keeps its part until they met (it reached b at frame 130).
  EXPECT_GT(carried.points.back().frame, 110);
  EXPECT_LT(carried.points.back().frame, 140);
}

TEST(TrackerRules, AOneCameraGhostNeverBecomesATrack) {
  const auto cameras = test::RingCameras(5);
  auto dets = test::ProjectObjects(cameras, {{"cereal", Still({0.8, -0.8, 0.8})}}, kFrames, 0.5, 8);
  // A persistent false "plate" at one image place of camera 2, and one of camera 3 elsewhere.
  const int plate2 = dets[2].InternClass("plate"), plate3 = dets[3].InternClass("plate");
  for (int f = 0; f < kFrames; ++f) {
    dets[2].frames[f].push_back({plate2, 200.0, 150.0, 40, 40, 0.95});
    dets[3].frames[f].push_back({plate3, 1000.0, 600.0, 40, 40, 0.95});
  }
  const TrackerResult r = TrackObjects(cameras, dets, Classes(), TrackerOptions());
  ASSERT_EQ(r.tracklets.size(), 1u);
  EXPECT_EQ(r.tracklets[0].class_name, "cereal");
}

TEST(TrackerRules, DurationsAreSecondsAtAnyFrameRate) {
  // The same 10 s scene at 4 fps and at 60 fps: the object found at both, a 1 s gap bridged
  // at both (max_missed_s), a 5 s gap not.
  const auto cameras = test::RingCameras(4);
  for (const double fps : {4.0, 60.0}) {
    const int n = static_cast<int>(10 * fps);
    auto dets = test::ProjectObjects(cameras, {{"cereal", std::vector<Eigen::Vector3d>(n, {0.8, -0.8, 0.8})}}, n,
                                        0.5, 2);
    for (auto& cam : dets)
      for (int f = static_cast<int>(2 * fps); f < static_cast<int>(3 * fps); ++f) cam.frames[f].clear();
    const TrackerResult bridged = TrackObjects(cameras, dets, test::MakeScene({{"cereal", true}}, fps), TrackerOptions());
    EXPECT_EQ(bridged.tracklets.size(), 1u) << fps;
    for (auto& cam : dets)
      for (int f = static_cast<int>(3 * fps); f < static_cast<int>(7 * fps); ++f) cam.frames[f].clear();
    TrackerOptions unlinked;  // the tracker's own rule; tracklet linking would join the two again
    unlinked.linking.enabled = false;
    const TrackerResult split = TrackObjects(cameras, dets, test::MakeScene({{"cereal", true}}, fps), unlinked);
    EXPECT_EQ(split.tracklets.size(), 2u) << fps;
  }
}

}  // namespace
}  // namespace mvtrack
