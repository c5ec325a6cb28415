#include "mvtrack/tracking/rts_smoother.h"

#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/tracker_options.h"

namespace mvtrack {
namespace {

Matrix6d RandomSpd(std::mt19937* rng, double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix6d a;
  for (int i = 0; i < 36; ++i) a(i) = n(*rng);
  return scale * (a * a.transpose() + 0.5 * Matrix6d::Identity());
}

// The textbook RTS step with the full matrices: G = P_0 Fᵀ P_p⁻¹.
Gaussian6 ReferenceStep(const MotionModel& model, const Gaussian6& start, const Gaussian6& smoothed_next) {
  const Matrix6d& f = model.transition;
  const Vector6d x_p = f * start.mean;
  const Matrix6d p_p = f * start.cov * f.transpose() + model.process_noise;
  const Matrix6d gain = start.cov * f.transpose() * p_p.inverse();
  Gaussian6 out;
  out.mean = start.mean + gain * (smoothed_next.mean - x_p);
  out.cov = start.cov + gain * (smoothed_next.cov - p_p) * gain.transpose();
  return out;
}

TEST(RtsStepBack, EqualsTheTextbookStepForBothModels) {
  TrackerOptions options;
  const MotionModels models = MakeMotionModels(options.motion, 1.0 / 30.0);
  EXPECT_TRUE(models.models[kRestModel].HoldsVelocityAtZero());
  EXPECT_FALSE(models.models[kMoveModel].HoldsVelocityAtZero());
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int model = 0; model < 2; ++model) {
    for (int trial = 0; trial < 20; ++trial) {
      Gaussian6 start, next_smoothed;
      for (int i = 0; i < 6; ++i) {
        start.mean(i) = n(rng);
        next_smoothed.mean(i) = n(rng);
      }
      start.cov = RandomSpd(&rng, 1e-4);
      next_smoothed.cov = RandomSpd(&rng, 1e-5);
      FilterStep step, next;
      step.filtered = PackedGaussian6::Pack(start);
      next.model = model;
      next.start = PackedGaussian6::Pack(start);
      Gaussian6 smoothed = next_smoothed;
      RtsStepBack(models, step, next, &smoothed);
      const Gaussian6 expected = ReferenceStep(models.models[model], start, next_smoothed);
      EXPECT_LT((smoothed.mean - expected.mean).norm(), 1e-9 * (1.0 + expected.mean.norm())) << model;
      EXPECT_LT((smoothed.cov - expected.cov).norm(), 1e-9 * expected.cov.norm()) << model;
      EXPECT_EQ(smoothed.cov, smoothed.cov.transpose());
    }
  }
}

TEST(RtsStepBack, KeepsTheFilteredStateWhenThePredictionIsNotPositiveDefinite) {
  TrackerOptions options;
  options.motion.model = MotionKind::kRandomWalk;
  MotionModels models = MakeMotionModels(options.motion, 1.0 / 30.0);
  models.models[0].process_noise.setZero();
  FilterStep step, next;
  Gaussian6 filtered;
  filtered.mean << 1, 2, 3, 0, 0, 0;
  step.filtered = PackedGaussian6::Pack(filtered);
  Gaussian6 singular;
  singular.cov.setZero();
  next.model = 0;
  next.start = PackedGaussian6::Pack(singular);
  Gaussian6 smoothed;
  smoothed.mean.setConstant(9.0);
  RtsStepBack(models, step, next, &smoothed);
  EXPECT_EQ(smoothed.mean, filtered.mean);
}

// The smoothing component: smoothed states when enabled (the backward pass moves a step towards
// its successor), the filter's own otherwise, for every step.
TEST(EmitTrackStates, SmoothsWhenEnabledAndWritesTheFilteredStatesOtherwise) {
  const MotionModels models = MakeMotionModels(MotionOptions(), 1.0 / 30.0);
  std::vector<FilterStep> steps(2);
  Gaussian6 first, second;
  first.cov = 1e-4 * Matrix6d::Identity();
  second.mean(0) = 0.01;
  second.cov = 1e-6 * Matrix6d::Identity();
  steps[0].filtered = PackedGaussian6::Pack(first);
  steps[1].filtered = PackedGaussian6::Pack(second);
  steps[1].model = kRestModel;
  steps[1].start = steps[0].filtered;
  std::vector<Gaussian6> off(2), on(2), reference(2);
  SmoothingOptions options;
  options.enabled = false;
  EmitTrackStates(options, models, steps, [&](size_t k, const Gaussian6& g) { off[k] = g; });
  EXPECT_EQ(off[0].mean, first.mean);
  EXPECT_EQ(off[1].mean, second.mean);
  options.enabled = true;
  EmitTrackStates(options, models, steps, [&](size_t k, const Gaussian6& g) { on[k] = g; });
  RtsSmooth(models, steps, [&](size_t k, const Gaussian6& g) { reference[k] = g; });
  EXPECT_EQ(on[0].mean, reference[0].mean);
  EXPECT_EQ(on[1].mean, second.mean);  // the last step is its own filtered state
  // The uncertain first step is drawn almost all the way to the certain second one.
  EXPECT_GT(on[0].mean(0), 0.009);
  EXPECT_LT(on[0].mean(0), 0.0101);
}

TEST(PositiveSemidefinite, ZeroesEigenvaluesThatRoundingLeftBelowZero) {
  // A valid covariance comes back as it was.
  Eigen::Matrix3d valid;
  valid << 0.04, 0.01, 0.0, 0.01, 0.02, 0.001, 0.0, 0.001, 0.0025;
  EXPECT_TRUE(PositiveSemidefinite(valid).isApprox(valid, 1e-15));
  // One that is singular (a variance of zero) too.
  Eigen::Matrix3d singular = valid;
  singular.row(2).setZero();
  singular.col(2).setZero();
  EXPECT_TRUE(PositiveSemidefinite(singular).isApprox(singular, 1e-15));
  // The smoother's output once: a tiny negative variance, which the trajectory reader refuses.
  Eigen::Matrix3d rounded = singular;
  rounded(2, 2) = -6.5e-11;
  rounded(0, 2) = rounded(2, 0) = 1e-12;
  const Eigen::Matrix3d fixed = PositiveSemidefinite(rounded);
  EXPECT_GE(fixed.diagonal().minCoeff(), 0.0);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(fixed);
  EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-18);
  EXPECT_LT((fixed - rounded).norm(), 1e-9);
  EXPECT_TRUE(fixed.isApprox(fixed.transpose(), 0.0));
}

}  // namespace
}  // namespace mvtrack
