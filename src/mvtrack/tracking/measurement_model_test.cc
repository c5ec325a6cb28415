// The measurement model: what a box measures (its centre, bottom or top pixel and noise), the
// box heights a track predicts, the reading of a box cut at the bottom, the update with a box
// (and its height), and what fixes a track's depth when one camera sees it.

#include "mvtrack/tracking/measurement_model.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker_options.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

std::vector<ClassConfig> PersonAndCup() {
  ClassConfig person{"person", false, Eigen::Vector3d(0.5, 0.5, 1.7)};
  ClassConfig cup{"cup", false, Eigen::Vector3d(0.08, 0.08, 0.1)};
  return {person, cup};
}

// d f / d x by central differences, column by column.
Eigen::Matrix<double, 2, 3> NumericJacobian(const std::function<Eigen::Vector2d(const Eigen::Vector3d&)>& f,
                                            const Eigen::Vector3d& x, double h = 1e-6) {
  Eigen::Matrix<double, 2, 3> j;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d lo = x, hi = x;
    lo(i) -= h;
    hi(i) += h;
    j.col(i) = (f(hi) - f(lo)) / (2.0 * h);
  }
  return j;
}

Gaussian3 Position(const Eigen::Vector3d& mean, const Eigen::Vector3d& sigma_m) {
  Gaussian3 g;
  g.mean = mean;
  g.cov = sigma_m.cwiseProduct(sigma_m).asDiagonal();
  return g;
}

// A track of `class_index` at `p` with position covariance `cov`, in the default motion
// model (rest_move), with one step (frame 0) not yet measured.
Track MakeTrack(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov, int class_index = 0) {
  const MotionOptions motion;
  Track t;
  t.class_index = class_index;
  t.state = MakeInitialState(MakeMotionModels(motion, 1.0 / 30.0), motion, p, cov);
  FilterStep step;
  step.frame = 0;
  t.steps.push_back(step);
  return t;
}

// What the tracker does for one detection of `camera` (tracker.cc: Tracker::Update): the
// models' means before the frame's first update, the update, the count.
void MeasureOnce(MeasurementModel* model, const std::vector<Camera>& cameras, int camera,
                 const Eigen::Vector2d& pixel, double sigma_px, Track* t) {
  if (t->steps.back().num_cameras == 0) {
    for (int j = 0; j < t->state.num_models; ++j) t->mean_before_update[j] = t->state.models[j].mean;
    t->first_update_camera = camera;
  }
  PixelInnovation lin;
  ASSERT_TRUE(LinearisePixel(cameras[camera], t->state.CombinedPosition(), &lin));
  const PixelObservation o{camera, t->class_index, pixel, sigma_px};
  model->Update(cameras[camera], lin, o, true, false, &t->state);
  ++t->steps.back().num_cameras;
}

// ---------------------------------------------------------------------------------------------
// Observe: the measured pixel and its noise.

TEST(MeasurementModel, ObserveTakesTheCentreBottomOrTopAndTheBoxNoise) {
  MeasurementOptions options;
  options.sigma_px = 0.5;
  options.box_sigma_fraction = 0.01;
  options.confidence_exponent = 2.0;
  const Detection d{0, 600.0, 300.0, 40.0, 90.0, 0.8};
  // hypot(0.5, 0.01 sqrt(40 · 90)) = hypot(0.5, 0.6) = sqrt(0.61), times (2 - 0.8)² = 1.44.
  const double geometric = std::sqrt(0.61), sigma = geometric * 1.44;
  {
    const MeasurementModel centre(options, PersonAndCup());
    const PixelObservation o = centre.Observe(d, 3, 1);
    EXPECT_EQ(o.camera, 3);
    EXPECT_EQ(o.class_index, 1);
    EXPECT_DOUBLE_EQ(o.pixel.x(), 600.0);
    EXPECT_DOUBLE_EQ(o.pixel.y(), 300.0);
    EXPECT_DOUBLE_EQ(centre.MeasuredY(d), 300.0);
    EXPECT_NEAR(o.sigma_px, sigma, 1e-12);
    EXPECT_NEAR(o.gate_sigma_px, sigma, 1e-12);  // confidence_widens_gate
    EXPECT_DOUBLE_EQ(o.box_height_px, 90.0);
    EXPECT_TRUE(o.top_known);
    EXPECT_DOUBLE_EQ(o.top_px.x(), 600.0);
    EXPECT_DOUBLE_EQ(o.top_px.y(), 255.0);
  }
  {
    options.point = MeasuredPoint::kBottom;
    const MeasurementModel bottom(options, PersonAndCup());
    const PixelObservation o = bottom.Observe(d, 0, 0);
    EXPECT_DOUBLE_EQ(o.pixel.x(), 600.0);
    EXPECT_DOUBLE_EQ(o.pixel.y(), 345.0);
    EXPECT_DOUBLE_EQ(bottom.MeasuredY(d), 345.0);
    EXPECT_NEAR(o.sigma_px, sigma, 1e-12);
    EXPECT_DOUBLE_EQ(o.box_height_px, 90.0);
    EXPECT_FALSE(o.top_known);  // the bottom's tracks have no top
  }
  {
    options.point = MeasuredPoint::kTop;
    options.confidence_widens_gate = false;
    const MeasurementModel top(options, PersonAndCup());
    const PixelObservation o = top.Observe(d, 0, 0);
    EXPECT_DOUBLE_EQ(o.pixel.y(), 255.0);
    EXPECT_DOUBLE_EQ(top.MeasuredY(d), 255.0);
    EXPECT_NEAR(o.sigma_px, sigma, 1e-12);
    EXPECT_NEAR(o.gate_sigma_px, geometric, 1e-12);  // the gate without the confidence factor
    EXPECT_TRUE(o.top_known);
    EXPECT_DOUBLE_EQ(o.top_px.y(), 255.0);
  }
  // A box whose top the image's top edge cut (within kImageBorderPx) has lost its top; a
  // confidence above 1 counts as 1; negative sizes as 0.
  options.point = MeasuredPoint::kCentre;
  const MeasurementModel centre(options, PersonAndCup());
  EXPECT_FALSE(centre.Observe({0, 600.0, 41.0, 40.0, 78.0, 0.8}, 0, 0).top_known);  // top at y = 2
  EXPECT_TRUE(centre.Observe({0, 600.0, 41.5, 40.0, 78.0, 0.8}, 0, 0).top_known);   // top at y = 2.5
  EXPECT_NEAR(centre.Observe({0, 600.0, 300.0, 40.0, 90.0, 1.3}, 0, 0).sigma_px, geometric, 1e-12);
  const PixelObservation degenerate = centre.Observe({0, 600.0, 300.0, -4.0, -9.0, 1.0}, 0, 0);
  EXPECT_NEAR(degenerate.sigma_px, 0.5, 1e-12);
  EXPECT_EQ(degenerate.box_height_px, 0.0);
}

// The cameras as the model sees them: as calibrated, or (lens_distortion false, the paper's)
// pinholes with the same focal lengths, centre and pose.
TEST(ModelledCameras, WithoutLensDistortionArePinholes) {
  const std::vector<Camera> cameras = test::RingCameras(3);
  ASSERT_NE(cameras[0].intrinsics().k1, 0.0);  // the TSD intrinsics are distorted
  MeasurementOptions options;
  const std::vector<Camera> as_calibrated = ModelledCameras(options, cameras);
  options.lens_distortion = false;
  const std::vector<Camera> pinholes = ModelledCameras(options, cameras);
  ASSERT_EQ(as_calibrated.size(), 3u);
  ASSERT_EQ(pinholes.size(), 3u);
  const Eigen::Vector3d corner(0.1, -1.6, 0.75);  // far from the image centre
  for (size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(as_calibrated[c].intrinsics().k1, cameras[c].intrinsics().k1);
    EXPECT_EQ(*as_calibrated[c].ProjectWorld(corner), *cameras[c].ProjectWorld(corner));
    const Intrinsics& in = pinholes[c].intrinsics();
    EXPECT_EQ(pinholes[c].name(), cameras[c].name());
    EXPECT_EQ(in.k1, 0.0);
    EXPECT_EQ(in.k2, 0.0);
    EXPECT_EQ(in.k3, 0.0);
    EXPECT_EQ(in.p1, 0.0);
    EXPECT_EQ(in.p2, 0.0);
    EXPECT_EQ(in.fx, cameras[c].intrinsics().fx);
    EXPECT_LT((pinholes[c].centre_in_world() - cameras[c].centre_in_world()).norm(), 1e-12);
    // u = fx x / z + cx, v = fy y / z + cy in the camera's frame.
    const Eigen::Vector3d q = cameras[c].cam_from_world() * corner;
    const Eigen::Vector2d pinhole(in.fx * q.x() / q.z() + in.cx, in.fy * q.y() / q.z() + in.cy);
    EXPECT_LT((*pinholes[c].ProjectWorld(corner) - pinhole).norm(), 1e-9);
    EXPECT_GT((*cameras[c].ProjectWorld(corner) - pinhole).norm(), 0.1);  // the distortion there
  }
}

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

// ---------------------------------------------------------------------------------------------
// Update: the pixel, and the height of a whole box the image does not clip.

struct BoxScene {
  Camera cam;
  Eigen::Vector3d person{0.8, -0.8, 0.85};  // a person 1.7 m tall: the centre at 0.85 m
  Eigen::Vector2d pixel;
  double box_px = 0.0;   // the box from the floor to 1.7 m
  double bottom_px = 0.0;
  BoxScene() {
    const Camera ring = test::RingCameras(4)[0];
    pixel = *ring.ProjectWorld(person);
    box_px = (*ring.ProjectWorld({0.8, -0.8, 1.7}) - *ring.ProjectWorld({0.8, -0.8, 0.0})).norm();
    bottom_px = pixel.y() + 0.5 * box_px;
    // An image whose bottom edge less its border lies within a pixel below the box's bottom.
    Intrinsics intr = ring.intrinsics();
    intr.height_px = static_cast<int>(std::floor(bottom_px)) + 3;
    cam = Camera("cam0", intr, ring.world_from_cam());
  }
  PixelObservation Box(int class_index = 0) const {
    PixelObservation o{0, class_index, pixel, 0.5};
    o.box_height_px = box_px;
    o.top_px = Eigen::Vector2d(pixel.x(), pixel.y() - 0.5 * box_px);
    o.top_known = true;
    return o;
  }
};

TEST(MeasurementModel, UpdateUsesTheHeightOfWholeUnclippedBoxesOnly) {
  const BoxScene s;
  ASSERT_GT(s.box_px, 200.0);
  const double image_bottom = s.cam.intrinsics().height_px - kImageBorderPx;
  ASSERT_GT(image_bottom, s.bottom_px);
  ASSERT_LE(image_bottom, s.bottom_px + 1.0);
  MeasurementOptions options;
  options.box_height_log_sigma = 0.1;
  options.box_from_floor = true;
  options.robust_dof = 0.0;
  options.estimate_noise = false;
  // The track 20 cm too far along the camera's ray: the pixel alone cannot tell the depth, the
  // box's height can.
  const Eigen::Vector3d ray = (s.person - s.cam.centre_in_world()).normalized();
  const Eigen::Vector3d start = s.person + 0.2 * ray;
  const Track initial = MakeTrack(start, 0.1 * 0.1 * Eigen::Matrix3d::Identity());
  PixelInnovation lin;
  ASSERT_TRUE(LinearisePixel(s.cam, initial.state.CombinedPosition(), &lin));
  // The expected states, from the filter's own functions: the pixel update alone, and it
  // followed by the box-height update (truncated at two sigmas).
  ImmState pixel_only = initial.state;
  ImmPixelUpdate(lin, s.pixel, 0.5, &pixel_only);
  ImmState with_height = pixel_only;
  ASSERT_TRUE(ImmFloorBoxHeightUpdate(s.cam, s.box_px, 0.1, kBoxHeightTruncationD2, &with_height));
  const auto expect_state = [](const ImmState& got, const ImmState& want) {
    for (int j = 0; j < want.num_models; ++j) {
      EXPECT_LT((got.models[j].mean - want.models[j].mean).norm(), 1e-12) << j;
      EXPECT_LT((got.models[j].cov - want.models[j].cov).norm(), 1e-12) << j;
    }
    EXPECT_LT((got.probability - want.probability).norm(), 1e-12);
  };
  {
    MeasurementModel model(options, PersonAndCup());
    ImmState state = initial.state;
    EXPECT_TRUE(model.Update(s.cam, lin, s.Box(), true, false, &state));
    expect_state(state, with_height);
    // The height brought the depth closer to the truth than the pixel alone (20 cm along the
    // ray): 12 cm with a log-ratio sigma of 0.1 against the track's 10 cm.
    const double depth_error = std::abs((state.CombinedPosition().mean - s.person).dot(ray));
    const double pixel_depth_error = std::abs((pixel_only.CombinedPosition().mean - s.person).dot(ray));
    EXPECT_NEAR(pixel_depth_error, 0.2, 0.01);
    EXPECT_LT(depth_error, 0.7 * pixel_depth_error);
  }
  const auto pixel_update_only = [&](const MeasurementOptions& o, const PixelObservation& box, bool whole) {
    MeasurementModel model(o, PersonAndCup());
    ImmState state = initial.state;
    EXPECT_FALSE(model.Update(s.cam, lin, box, whole, false, &state));
    return state;
  };
  // A box read as cut at the bottom (not whole) measures no height.
  expect_state(pixel_update_only(options, s.Box(), false), pixel_only);
  // Nor one whose top the image cut.
  PixelObservation no_top = s.Box();
  no_top.top_known = false;
  expect_state(pixel_update_only(options, no_top, true), pixel_only);
  // Nor one the image's bottom edge (less its border) clips: the box's bottom at the edge.
  PixelObservation clipped = s.Box();
  clipped.box_height_px = 2.0 * (image_bottom - s.pixel.y()) + 1e-9;
  {
    MeasurementModel model(options, PersonAndCup());
    ImmState state = initial.state;
    EXPECT_FALSE(model.Update(s.cam, lin, clipped, true, false, &state));
    clipped.box_height_px = 2.0 * (image_bottom - s.pixel.y()) - 1e-6;  // just inside: a whole box
    state = initial.state;
    EXPECT_TRUE(model.Update(s.cam, lin, clipped, true, false, &state));
  }
  // Nor any box without box_from_floor, or of a track of the box's bottom.
  MeasurementOptions class_heights = options;
  class_heights.box_from_floor = false;
  expect_state(pixel_update_only(class_heights, s.Box(), true), pixel_only);
  MeasurementOptions bottoms = options;
  bottoms.point = MeasuredPoint::kBottom;
  expect_state(pixel_update_only(bottoms, s.Box(), true), pixel_only);
}

// The robust update inflates the noise of an outlying box: RobustSigmaPx of its d².
TEST(MeasurementModel, UpdateIsRobustToOutlyingBoxes) {
  const BoxScene s;
  // A track known to a millimetre: the noise dominates its innovations (they may feed the
  // noise estimate).
  const Track initial = MakeTrack(s.person, 0.001 * 0.001 * Eigen::Matrix3d::Identity());
  PixelInnovation lin;
  ASSERT_TRUE(LinearisePixel(s.cam, initial.state.CombinedPosition(), &lin));
  ASSERT_LT(0.5 * lin.hph.trace(), 0.25);
  const PixelObservation far{0, 0, s.pixel + Eigen::Vector2d(8.0, 0.0), 1.0};
  double d2 = 0.0, log_det = 0.0;
  PixelMahalanobis(lin, far.pixel, 1.0, &d2, &log_det);
  ASSERT_GT(d2, 2.0);
  MeasurementOptions options;
  options.estimate_noise = false;
  MeasurementModel model(options, PersonAndCup());
  ImmState state = initial.state;
  model.Update(s.cam, lin, far, true, false, &state);
  ImmState expected = initial.state;
  ImmPixelUpdate(lin, far.pixel, 1.0 * std::sqrt((4.0 + d2) / 6.0), &expected);
  for (int j = 0; j < 2; ++j) EXPECT_LT((state.models[j].mean - expected.models[j].mean).norm(), 1e-12);
  // Only established tracks' innovations are the detector's noise.
  options.estimate_noise = true;
  MeasurementModel estimating(options, PersonAndCup());
  state = initial.state;
  estimating.Update(s.cam, lin, far, true, false, &state);
  EXPECT_EQ(estimating.NoiseSummary().samples, 0);
  estimating.Update(s.cam, lin, far, true, true, &state);
  EXPECT_EQ(estimating.NoiseSummary().samples, 1);
}

// ---------------------------------------------------------------------------------------------
// ApplyDepthModel: single_camera_depth.

// hold: a frame one camera measured moves the track only across that camera's ray: the
// update's change of each model's position and velocity along the ray is undone, the rest kept.
TEST(ApplyDepthModel, HoldUndoesTheAlongRayMotionOfASingleCameraUpdate) {
  const std::vector<Camera> cameras = test::RingCameras(3);
  MeasurementOptions options;
  options.estimate_noise = false;
  ASSERT_EQ(options.single_camera_depth, SingleCameraDepth::kHold);  // the default
  MeasurementModel model(options, PersonAndCup());
  // A covariance elongated off the ray: the pixel update moves the track along the ray too.
  Eigen::Matrix3d cov;
  cov << 4e-4, 1.5e-4, 1e-4, 1.5e-4, 2e-4, 0.5e-4, 1e-4, 0.5e-4, 1e-4;
  Track t = MakeTrack({0.8, -0.8, 0.8}, cov, 1);
  const Eigen::Vector2d pixel = *cameras[1].ProjectWorld({0.8, -0.8, 0.8}) + Eigen::Vector2d(4.0, -3.0);
  MeasureOnce(&model, cameras, 1, pixel, 1.0, &t);
  ASSERT_EQ(t.first_update_camera, 1);
  const ImmState updated = t.state;
  const Eigen::Vector3d ray = (updated.CombinedPosition().mean - cameras[1].centre_in_world()).normalized();
  const Eigen::Vector3d before = t.mean_before_update[0].head<3>();
  const Eigen::Vector3d moved = updated.models[0].mean.head<3>() - before;
  ASSERT_GT(std::abs(moved.dot(ray)), 1e-3);  // the update slid it a millimetre or more along the ray
  model.ApplyDepthModel(cameras, &t);
  for (int j = 0; j < 2; ++j) {
    const Vector6d delta = updated.models[j].mean - t.mean_before_update[j];
    Vector6d expected = updated.models[j].mean;
    expected.head<3>() -= ray * ray.dot(delta.head<3>());
    expected.tail<3>() -= ray * ray.dot(delta.tail<3>());
    EXPECT_LT((t.state.models[j].mean - expected).norm(), 1e-12) << j;
    // Along the ray it is where it was; across, where the update put it.
    const Vector6d held = t.state.models[j].mean - t.mean_before_update[j];
    EXPECT_NEAR(ray.dot(held.head<3>()), 0.0, 1e-12);
    EXPECT_NEAR(ray.dot(held.tail<3>()), 0.0, 1e-12);
    EXPECT_LT((held.head<3>() - (delta.head<3>() - ray * ray.dot(delta.head<3>()))).norm(), 1e-12);
    EXPECT_EQ(t.state.models[j].cov, updated.models[j].cov);  // the covariance is the update's
  }
  // Its distance from the camera is what it was before the update (to second order).
  EXPECT_NEAR((t.state.CombinedPosition().mean - cameras[1].centre_in_world()).norm(),
              (before - cameras[1].centre_in_world()).norm(), 1e-4);
  // A frame two cameras measured keeps its update: they fix the depth.
  Track two = MakeTrack({0.8, -0.8, 0.8}, cov, 1);
  MeasureOnce(&model, cameras, 1, pixel, 1.0, &two);
  MeasureOnce(&model, cameras, 2, *cameras[2].ProjectWorld({0.81, -0.8, 0.8}), 1.0, &two);
  const ImmState both = two.state;
  model.ApplyDepthModel(cameras, &two);
  for (int j = 0; j < 2; ++j) EXPECT_EQ(two.state.models[j].mean, both.models[j].mean);
}

// height_prior: every frame each model's z is pulled to its class's height (half its height
// for the centre, the floor for the bottom, its height for the top) with height_prior_sigma_m,
// a scalar Kalman update: z + s_z² / (s_z² + s²) (prior - z), var s_z² s² / (s_z² + s²).
TEST(ApplyDepthModel, HeightPriorPullsTheHeightToTheClasssWithItsSigma) {
  const std::vector<Camera> cameras = test::RingCameras(3);
  MeasurementOptions options;
  options.single_camera_depth = SingleCameraDepth::kHeightPrior;
  options.height_prior_sigma_m = 0.1;
  const struct {
    MeasuredPoint point;
    double prior_z;
  } cases[] = {{MeasuredPoint::kCentre, 0.85}, {MeasuredPoint::kBottom, 0.0}, {MeasuredPoint::kTop, 1.7}};
  for (const auto& c : cases) {
    SCOPED_TRACE(EnumToString(c.point));
    options.point = c.point;
    const MeasurementModel model(options, PersonAndCup());
    // z = 1 with sigma 0.1 (as the prior's): the mean goes halfway, the variance halves.
    Track t = MakeTrack({0.7, -0.9, 1.0}, Eigen::Vector3d(0.04, 0.05, 0.1).cwiseAbs2().asDiagonal());
    const Eigen::Vector2d probability = t.state.probability;
    for (const int cameras_this_frame : {0, 2}) {  // whatever measured the track this frame
      t.steps.back().num_cameras = cameras_this_frame;
      Track copy = t;
      model.ApplyDepthModel(cameras, &copy);
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(copy.state.models[j].mean.z(), 0.5 * (1.0 + c.prior_z), 1e-12);
        EXPECT_NEAR(copy.state.models[j].cov(2, 2), 0.005, 1e-15);
        EXPECT_NEAR(copy.state.models[j].mean.x(), 0.7, 1e-15);  // uncorrelated with z: untouched
        EXPECT_NEAR(copy.state.models[j].mean.y(), -0.9, 1e-15);
        EXPECT_NEAR(copy.state.models[j].cov(0, 0), 0.04 * 0.04, 1e-15);
      }
      EXPECT_EQ(copy.state.probability, probability);
    }
  }
  // The cup's centre (0.1 m tall): 0.05 m.
  options.point = MeasuredPoint::kCentre;
  const MeasurementModel model(options, PersonAndCup());
  Track cup = MakeTrack({0.7, -0.9, 0.25}, 0.1 * 0.1 * Eigen::Matrix3d::Identity(), 1);
  model.ApplyDepthModel(cameras, &cup);
  EXPECT_NEAR(cup.state.CombinedPosition().mean.z(), 0.15, 1e-12);
}

// Under height_prior one camera places a person: its pixel says which ray, the height prior
// where on it. A track started 20 % nearer the camera along the ray of a person standing still
// (its centre at the class's 0.85 m) ends, after three seconds of that camera alone, where the
// ray meets that height. Under hold the same track keeps its wrong depth.
TEST(ApplyDepthModel, HeightPriorMakesOneCameraFixTheDepthWhereItsRayMeetsThatHeight) {
  const std::vector<Camera> cameras = test::RingCameras(3);
  const Camera& cam = cameras[0];
  const Eigen::Vector3d person(0.8, -0.8, 0.85);
  const Eigen::Vector2d pixel = *cam.ProjectWorld(person);
  // Where the pixel's ray meets z = 0.85, computed from the ray.
  const Ray ray = *cam.RayFromPixel(pixel);
  const double along = (0.85 - ray.origin_in_world.z()) / ray.direction_in_world.z();
  const Eigen::Vector3d meets = ray.origin_in_world + along * ray.direction_in_world;
  ASSERT_LT((meets - person).norm(), 1e-6);
  const Eigen::Vector3d start = cam.centre_in_world() + 0.8 * (person - cam.centre_in_world());
  const double start_range = (start - cam.centre_in_world()).norm();
  ASSERT_GT((start - person).norm(), 0.6);
  const MotionOptions motion;
  const MotionModels models = MakeMotionModels(motion, 1.0 / 30.0);
  const auto run = [&](SingleCameraDepth depth) {
    MeasurementOptions options;
    options.single_camera_depth = depth;
    options.estimate_noise = false;
    MeasurementModel model(options, PersonAndCup());
    Track t = MakeTrack(start, 0.3 * 0.3 * Eigen::Matrix3d::Identity());
    for (int f = 0; f < 90; ++f) {
      if (f > 0) {
        ImmPredict(models, &t.state);
        FilterStep step;
        step.frame = f;
        t.steps.push_back(step);
      }
      MeasureOnce(&model, cameras, 0, pixel, 0.5, &t);
      model.ApplyDepthModel(cameras, &t);
    }
    return t.state.CombinedPosition().mean;
  };
  const Eigen::Vector3d prior = run(SingleCameraDepth::kHeightPrior);
  EXPECT_LT((prior - meets).norm(), 0.01) << prior.transpose();
  EXPECT_NEAR(prior.z(), 0.85, 0.01);
  const Eigen::Vector3d held = run(SingleCameraDepth::kHold);
  EXPECT_NEAR((held - cam.centre_in_world()).norm(), start_range, 0.01) << held.transpose();
  EXPECT_GT((held - person).norm(), 0.6);
  // Both on the pixel's ray.
  for (const Eigen::Vector3d& p : {prior, held}) EXPECT_LT((*cam.ProjectWorld(p) - pixel).norm(), 0.5);
}

// The documented decision (measurement_model.h, single_camera_depth): the height prior and
// the hold are one choice, so they cannot both act. A track that one camera measured this
// frame, whose update slid it 10 cm along that camera's ray to the class's height: height_prior
// keeps that depth (the prior has nothing to correct, and nothing is held); hold would undo it.
TEST(ApplyDepthModel, HeightPriorDoesNotHoldTheDepth) {
  const std::vector<Camera> cameras = test::RingCameras(3);
  const Eigen::Vector3d p(0.8, -0.8, 0.85);  // the person class's centre height
  const Eigen::Vector3d ray = (p - cameras[0].centre_in_world()).normalized();
  Track t = MakeTrack(p, 0.05 * 0.05 * Eigen::Matrix3d::Identity());
  t.steps.back().num_cameras = 1;
  t.first_update_camera = 0;
  for (int j = 0; j < 2; ++j) {
    t.mean_before_update[j] = t.state.models[j].mean;
    t.mean_before_update[j].head<3>() -= 0.1 * ray;
  }
  const auto apply = [&](SingleCameraDepth depth) {
    MeasurementOptions options;
    options.single_camera_depth = depth;
    Track copy = t;
    MeasurementModel(options, PersonAndCup()).ApplyDepthModel(cameras, &copy);
    return copy;
  };
  const Track prior = apply(SingleCameraDepth::kHeightPrior);
  const Track held = apply(SingleCameraDepth::kHold);
  const Track free = apply(SingleCameraDepth::kFree);
  for (int j = 0; j < 2; ++j) {
    EXPECT_LT((prior.state.models[j].mean.head<3>() - p).norm(), 1e-12) << j;
    EXPECT_LT(prior.state.models[j].cov(2, 2), t.state.models[j].cov(2, 2));  // the prior did act
    EXPECT_LT((held.state.models[j].mean.head<3>() - t.mean_before_update[j].head<3>()).norm(), 1e-12) << j;
    // free: the update as it came, depth and all.
    EXPECT_EQ(free.state.models[j].mean, t.state.models[j].mean);
    EXPECT_EQ(free.state.models[j].cov, t.state.models[j].cov);
  }
}

// free (the paper's): a single camera's update moves the track along its ray; nothing undoes
// it, and no height is imposed.
TEST(ApplyDepthModel, FreeLeavesTheUpdate) {
  const std::vector<Camera> cameras = test::RingCameras(3);
  MeasurementOptions options;
  options.single_camera_depth = SingleCameraDepth::kFree;
  options.estimate_noise = false;
  MeasurementModel model(options, PersonAndCup());
  Eigen::Matrix3d cov;
  cov << 4e-4, 1.5e-4, 1e-4, 1.5e-4, 2e-4, 0.5e-4, 1e-4, 0.5e-4, 1e-4;
  Track t = MakeTrack({0.8, -0.8, 1.2}, cov);
  MeasureOnce(&model, cameras, 1, *cameras[1].ProjectWorld({0.8, -0.8, 1.2}) + Eigen::Vector2d(4.0, -3.0), 1.0, &t);
  const ImmState updated = t.state;
  const Eigen::Vector3d ray = (updated.CombinedPosition().mean - cameras[1].centre_in_world()).normalized();
  ASSERT_GT(std::abs((updated.models[0].mean - t.mean_before_update[0]).head<3>().dot(ray)), 1e-3);
  model.ApplyDepthModel(cameras, &t);
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(t.state.models[j].mean, updated.models[j].mean);
    EXPECT_EQ(t.state.models[j].cov, updated.models[j].cov);
  }
  EXPECT_EQ(t.state.probability, updated.probability);
}

}  // namespace
}  // namespace mvtrack
