// The measurement model: what a box measures (its centre, bottom or top pixel and noise), the
// cameras as it models them, and the update with a box (and its height). Box heights and cut
// boxes: measurement_boxes_test.cc; the depth with one camera: measurement_depth_test.cc.
#include "mvtrack/tracking/measurement_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/tracking/measurement_test_util.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker_options.h"

namespace mvtrack {
namespace {

using test::MakeTrack;
using test::PersonAndCup;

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


}  // namespace
}  // namespace mvtrack
