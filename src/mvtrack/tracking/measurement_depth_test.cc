// The measurement model's single_camera_depth: what fixes a track's depth when one camera
// measures it (hold, height_prior, free).
#include "mvtrack/tracking/measurement_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/tracking/measurement_test_util.h"
#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker_options.h"

namespace mvtrack {
namespace {

using test::MakeTrack;
using test::MeasureOnce;
using test::PersonAndCup;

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
