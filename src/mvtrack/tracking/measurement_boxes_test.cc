// The measurement model's box logic: the box heights a track predicts, its linearisation with
// the box's top, and the reading of a box cut at the bottom.
#include "mvtrack/tracking/measurement_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/tracking/measurement_test_util.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker_options.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using test::NumericJacobian;
using test::PersonAndCup;
using test::Position;

// ---------------------------------------------------------------------------------------------
// Box heights.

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

TEST(PredictedBoxHeightPx, OfTheTopSpansTheHeightBelowIt) {
  const Camera cam = test::RingCameras(4)[1];
  const Eigen::Vector3d feet(0.6, -0.9, 0.0), head(0.6, -0.9, 1.7);
  const double expected = (*cam.ProjectWorld(head) - *cam.ProjectWorld(feet)).norm();
  ASSERT_GT(expected, 100.0);
  EXPECT_NEAR(PredictedBoxHeightPx(cam, head, 1.7, MeasuredPoint::kTop), expected, 1e-9);
  EXPECT_NEAR(PredictedBoxHeightPx(cam, feet, 1.7, MeasuredPoint::kBottom), expected, 1e-9);
  EXPECT_NEAR(PredictedBoxHeightPx(cam, 0.5 * (head + feet), 1.7, MeasuredPoint::kCentre), expected, 1e-9);
}

// A track's linearisation in a camera: its pixel, its box height (its class's, or with
// box_from_floor its own from the floor to twice its centre) and its top, whose Jacobian is
// taken with respect to the tracked centre (with box_from_floor the top rises twice as fast).
// The hand-written Jacobians against central differences.
TEST(MeasurementModel, LinearisesThePixelTheBoxHeightAndTheTop) {
  const Camera cam = test::RingCameras(4)[0];
  const Gaussian3 position = Position({0.8, -0.8, 0.9}, {0.03, 0.02, 0.05});
  const auto project = [&](const Eigen::Vector3d& q) { return *cam.ProjectWorld(q); };
  MeasurementOptions options;
  options.box_height_log_sigma = 0.2;
  options.cut_box_probability = 0.1;
  for (const bool from_floor : {false, true}) {
    SCOPED_TRACE(from_floor ? "box_from_floor" : "class height");
    options.box_from_floor = from_floor;
    const MeasurementModel model(options, PersonAndCup());
    ASSERT_TRUE(model.CutBoxes(0));
    LinearisedTrack lin;
    model.Linearise(cam, 0, position, true, &lin);
    ASSERT_TRUE(lin.visible);
    EXPECT_LT((lin.pixel.predicted_px - project(position.mean)).norm(), 1e-9);
    EXPECT_LT((lin.pixel.jacobian - NumericJacobian(project, position.mean)).norm(), 1e-3);
    EXPECT_LT((lin.pixel.hph - lin.pixel.jacobian * position.cov * lin.pixel.jacobian.transpose()).norm(), 1e-9);
    // The top: 0.85 m above the centre (half the class's 1.7 m), or at twice the centre's height.
    const auto top_of = [&](const Eigen::Vector3d& q) {
      return from_floor ? Eigen::Vector3d(q.x(), q.y(), 2.0 * q.z()) : Eigen::Vector3d(q + Eigen::Vector3d(0, 0, 0.85));
    };
    ASSERT_TRUE(lin.top_visible);
    EXPECT_LT((lin.top.predicted_px - project(top_of(position.mean))).norm(), 1e-9);
    EXPECT_EQ(lin.top.linearised_at, position.mean);
    const Eigen::Matrix<double, 2, 3> numeric_top =
        NumericJacobian([&](const Eigen::Vector3d& q) { return project(top_of(q)); }, position.mean);
    EXPECT_LT((lin.top.jacobian - numeric_top).norm(), 1e-3) << lin.top.jacobian << "\n" << numeric_top;
    EXPECT_GT(numeric_top.norm(), 100.0);
    EXPECT_LT((lin.top.hph - numeric_top * position.cov * numeric_top.transpose()).norm(), 1e-4 * lin.top.hph.norm());
    // The box height: the class's 1.7 m upright, or the floor to twice the centre (1.8 m).
    const Eigen::Vector3d feet(0.8, -0.8, 0.0);
    const Eigen::Vector3d head = from_floor ? Eigen::Vector3d(0.8, -0.8, 1.8) : Eigen::Vector3d(0.8, -0.8, 0.9 + 0.85);
    const Eigen::Vector3d foot = from_floor ? feet : Eigen::Vector3d(0.8, -0.8, 0.9 - 0.85);
    EXPECT_NEAR(lin.predicted_height_px, (project(head) - project(foot)).norm(), 1e-6);
    EXPECT_NEAR(model.PredictedHeightPx(cam, 0, position.mean), lin.predicted_height_px, 1e-9);
    // Without cut boxes no top; without box heights no height.
    model.Linearise(cam, 0, position, false, &lin);
    EXPECT_FALSE(lin.top_visible);
    EXPECT_GT(lin.predicted_height_px, 0.0);
  }
  options = MeasurementOptions();
  const MeasurementModel plain(options, PersonAndCup());
  LinearisedTrack lin;
  plain.Linearise(cam, 0, position, plain.CutBoxes(0), &lin);
  EXPECT_TRUE(lin.visible);
  EXPECT_EQ(lin.predicted_height_px, 0.0);
  EXPECT_FALSE(lin.top_visible);
  // Behind the camera: not visible, no height, no top.
  const Gaussian3 behind = Position(cam.centre_in_world() + (cam.centre_in_world() - position.mean), {0.01, 0.01, 0.01});
  options.box_height_log_sigma = 0.2;
  options.cut_box_probability = 0.1;
  const MeasurementModel with_boxes(options, PersonAndCup());
  with_boxes.Linearise(cam, 0, behind, true, &lin);
  EXPECT_FALSE(lin.visible);
  EXPECT_EQ(lin.predicted_height_px, 0.0);
  EXPECT_FALSE(lin.top_visible);
}

TEST(MeasurementModel, CutBoxesNeedBoxHeightsTheCentreAndAClassHeight) {
  MeasurementOptions options;
  std::vector<ClassConfig> classes = PersonAndCup();
  classes.push_back({"sheet", false, Eigen::Vector3d(0.3, 0.2, 0.0)});
  EXPECT_FALSE(MeasurementModel(options, classes).CutBoxes(0));
  options.box_height_log_sigma = 0.2;
  EXPECT_FALSE(MeasurementModel(options, classes).CutBoxes(0));  // probability 0: off
  options.cut_box_probability = 0.1;
  const MeasurementModel model(options, classes);
  EXPECT_TRUE(model.CutBoxes(0));
  EXPECT_TRUE(model.CutBoxes(1));
  EXPECT_FALSE(model.CutBoxes(2));  // no height
  EXPECT_DOUBLE_EQ(model.box_terms().height_log_sigma, 0.2);
  EXPECT_NEAR(model.box_terms().cut_box_cost, 2.0 * std::log(0.9 / 0.1), 1e-12);
  EXPECT_NEAR(model.WidthOverHeight(0), 0.5 / 1.7, 1e-15);
  options.point = MeasuredPoint::kBottom;
  EXPECT_FALSE(MeasurementModel(options, classes).CutBoxes(0));
  options.point = MeasuredPoint::kTop;
  EXPECT_FALSE(MeasurementModel(options, classes).CutBoxes(0));
}

// ---------------------------------------------------------------------------------------------
// Boxes cut at the bottom (moved from assignment_test.cc, with the occlusion test's bounds).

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

// The bounds: the predicted box's bottom at the image's bottom less kImageBorderPx (720 - 2)
// or below; a nearer visible track whose box's half width and this one's sum to more than
// their horizontal distance.
TEST(MayBeCutAtTheBottom, AtTheImageBottomOrBehindANearerOverlappingTrack) {
  const Camera cam = test::RingCameras(4)[0];
  std::vector<LinearisedTrack> tracks(2);
  for (LinearisedTrack& t : tracks) t.visible = true;
  tracks[0].pixel.predicted_px = Eigen::Vector2d(400.0, 618.0);
  tracks[0].predicted_height_px = 200.0;  // its bottom at 718: cut by the image's edge
  tracks[1].pixel.predicted_px = Eigen::Vector2d(900.0, 300.0);
  tracks[1].predicted_height_px = 100.0;
  std::vector<double> depth_m = {5.0, 6.0};
  EXPECT_TRUE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 0));
  tracks[0].predicted_height_px = 199.9;  // its bottom at 717.95
  EXPECT_FALSE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 0));
  // Track 1 nearer than track 0, their boxes' half widths 0.5 · 0.3 · (100 + 100) = 30 px.
  tracks[0].pixel.predicted_px = Eigen::Vector2d(400.0, 300.0);
  tracks[0].predicted_height_px = 100.0;
  depth_m = {5.0, 4.0};
  tracks[1].pixel.predicted_px = Eigen::Vector2d(429.9, 320.0);
  EXPECT_TRUE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 0));
  EXPECT_FALSE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 1));  // the nearer is not behind the farther
  tracks[1].pixel.predicted_px = Eigen::Vector2d(370.1, 320.0);
  EXPECT_TRUE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 0));
  tracks[1].pixel.predicted_px = Eigen::Vector2d(430.0, 320.0);
  EXPECT_FALSE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 0));
  // As far, or invisible, it hides nothing.
  tracks[1].pixel.predicted_px = Eigen::Vector2d(410.0, 320.0);
  depth_m = {5.0, 5.0};
  EXPECT_FALSE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 0));
  depth_m = {5.0, 4.0};
  EXPECT_TRUE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 0));
  tracks[1].visible = false;
  EXPECT_FALSE(MayBeCutAtTheBottom(cam, 0.3, depth_m, tracks, 0));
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


}  // namespace
}  // namespace mvtrack
