#pragma once
// Helpers of the measurement-model tests (measurement_model_test.cc, measurement_boxes_test.cc,
// measurement_depth_test.cc).

#include <functional>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "mvtrack/tracking/measurement_model.h"
#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/track.h"

namespace mvtrack::test {

inline std::vector<ClassConfig> PersonAndCup() {
  ClassConfig person{"person", false, Eigen::Vector3d(0.5, 0.5, 1.7)};
  ClassConfig cup{"cup", false, Eigen::Vector3d(0.08, 0.08, 0.1)};
  return {person, cup};
}

// d f / d x by central differences, column by column.
inline Eigen::Matrix<double, 2, 3> NumericJacobian(const std::function<Eigen::Vector2d(const Eigen::Vector3d&)>& f,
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

inline Gaussian3 Position(const Eigen::Vector3d& mean, const Eigen::Vector3d& sigma_m) {
  Gaussian3 g;
  g.mean = mean;
  g.cov = sigma_m.cwiseProduct(sigma_m).asDiagonal();
  return g;
}

// A track of `class_index` at `p` with position covariance `cov`, in the default motion
// model (rest_move), with one step (frame 0) not yet measured.
inline Track MakeTrack(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov, int class_index = 0) {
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
inline void MeasureOnce(MeasurementModel* model, const std::vector<Camera>& cameras, int camera,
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

}  // namespace mvtrack::test
