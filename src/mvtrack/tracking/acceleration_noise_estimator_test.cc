#include "mvtrack/tracking/acceleration_noise_estimator.h"

#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker.h"

namespace mvtrack {
namespace {

constexpr double kFps = 4.0;  // CMC's rate: a quarter of a second between frames

MotionOptions ConstantVelocity(double sigma_m_per_s2) {
  MotionOptions o;
  o.model = MotionKind::kConstantVelocity;
  o.move_acceleration_noise_m_per_s2 = sigma_m_per_s2;
  o.move_vertical_acceleration_noise_m_per_s2 = 0.1;
  return o;
}

// Walkers whose velocity is a random walk of `true_sigma` per axis (the model's own
// assumption), their positions measured with `noise_m` per axis every frame.
std::vector<std::vector<Eigen::Vector3d>> Walkers(double true_sigma, double noise_m, int tracks, int frames,
                                                  uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 1.0 / kFps;
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (int t = 0; t < tracks; ++t) {
    Eigen::Vector3d p(n01(rng), n01(rng), 0.9), v(n01(rng), n01(rng), 0.0);
    std::vector<Eigen::Vector3d> z;
    for (int k = 0; k < frames; ++k) {
      z.push_back(p + noise_m * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
      // Exact discretisation of white acceleration: (dp, dv) ~ N(0, σ² [dt³/3 dt²/2; dt²/2 dt]) by its Cholesky factor.
      for (int axis = 0; axis < 2; ++axis) {
        const double a = n01(rng), b = n01(rng);
        const double dp = true_sigma * std::sqrt(dt * dt * dt / 3.0) * a;
        const double dv = true_sigma * (dt * dt / 2.0 / std::sqrt(dt * dt * dt / 3.0) * a + std::sqrt(dt) / 2.0 * b);
        p[axis] += v[axis] * dt + dp;
        v[axis] += dv;
      }
    }
    out.push_back(z);
  }
  return out;
}

// A Kalman filter of the positions with `models`, its steps as the tracker records them.
std::vector<FilterStep> Filter(const MotionModels& models, const std::vector<Eigen::Vector3d>& z, double noise_m) {
  const MotionModel& m = models.models[0];
  std::vector<FilterStep> steps;
  Gaussian6 g;
  g.mean.head<3>() = z[0];
  g.cov = Matrix6d::Identity();
  g.cov.topLeftCorner<3, 3>() *= noise_m * noise_m;
  Eigen::Matrix<double, 3, 6> h = Eigen::Matrix<double, 3, 6>::Zero();
  h.leftCols<3>().setIdentity();
  const Eigen::Matrix3d r = noise_m * noise_m * Eigen::Matrix3d::Identity();
  for (size_t k = 0; k < z.size(); ++k) {
    FilterStep step;
    step.frame = static_cast<int>(k);
    step.num_cameras = 2;
    if (k > 0) {
      step.model = 0;
      step.start = PackedGaussian6::Pack(g);
      Gaussian6 predicted;
      m.Predict(g, &predicted);
      const Eigen::Matrix3d s = h * predicted.cov * h.transpose() + r;
      const Eigen::Matrix<double, 6, 3> gain = predicted.cov * h.transpose() * s.inverse();
      g.mean = predicted.mean + gain * (z[k] - predicted.mean.head<3>());
      g.cov = (Matrix6d::Identity() - gain * h) * predicted.cov;
      g.cov = 0.5 * (g.cov + g.cov.transpose());
    }
    step.filtered = PackedGaussian6::Pack(g);
    steps.push_back(step);
  }
  return steps;
}

AccelerationNoiseEstimate EmStep(const std::vector<std::vector<Eigen::Vector3d>>& walkers, double sigma,
                                 double noise_m) {
  const MotionModels models = MakeMotionModels(ConstantVelocity(sigma), 1.0 / kFps);
  AccelerationNoiseEstimator estimator(models, 1.0 / kFps);
  for (const auto& z : walkers) estimator.AddTrack(Filter(models, z, noise_m));
  return estimator.Estimate();
}

// One EM step from a wrong start lands between the start and the truth, a small part of the
// way: the smoothed tracks lean on the density they were smoothed with.
TEST(AccelerationNoiseEstimator, OneStepMovesTowardsTheTruth) {
  const double truth = 0.4, noise_m = 0.05;
  const auto walkers = Walkers(truth, noise_m, 40, 240, 7);
  for (const double start : {0.1, 2.0}) {
    const AccelerationNoiseEstimate e = EmStep(walkers, start, noise_m);
    EXPECT_EQ(e.tracks, 40);
    EXPECT_EQ(e.intervals, 40 * 239);
    const double moved = (e.sigma_m_per_s2 - start) / (truth - start);
    EXPECT_GT(moved, 0.05) << start;
    EXPECT_LT(moved, 0.5) << start;
  }
}

// The search reaches the walkers' true density from either side within a few passes, where
// plain EM steps need tens, and the widened interval covers it.
TEST(AccelerationSearch, FindsTheTrueDensityFromEitherSideInAFewPasses) {
  const double truth = 0.4, noise_m = 0.05;
  const auto walkers = Walkers(truth, noise_m, 40, 240, 7);
  for (const double start : {0.1, 0.5, 2.0}) {
    AccelerationSearch search(start, 0.01, 8);
    AccelerationNoiseEstimate e;
    while (true) {
      e = EmStep(walkers, search.next(), noise_m);
      const bool again = search.Add(e.sigma_m_per_s2);
      if (!again) break;
    }
    EXPECT_LE(search.passes(), 6) << start;
    EXPECT_NEAR(search.best(), truth, 0.03) << start;
    EXPECT_GT(search.em_rate(), 0.5) << start;  // the positions' noise hides most of a frame's acceleration
    const AccelerationNoiseEstimate widened = WidenForMissingInformation(e, search.em_rate());
    EXPECT_LT(widened.sigma_low_m_per_s2, truth) << start;
    EXPECT_GT(widened.sigma_high_m_per_s2, truth) << start;
    EXPECT_LT(widened.sigma_high_m_per_s2 - widened.sigma_low_m_per_s2, 0.1) << start;
    EXPECT_GT(widened.sigma_high_m_per_s2 - widened.sigma_low_m_per_s2,
              1.5 * (e.sigma_high_m_per_s2 - e.sigma_low_m_per_s2));
  }
}

// Walkers twice as lively give a density about twice as large: the estimate follows the data.
TEST(AccelerationSearch, FollowsTheWalkers) {
  const double noise_m = 0.03;
  for (const double truth : {0.3, 0.6}) {
    const auto walkers = Walkers(truth, noise_m, 30, 200, 11);
    AccelerationSearch search(0.5, 0.02, 8);
    while (search.Add(EmStep(walkers, search.next(), noise_m).sigma_m_per_s2)) {
    }
    EXPECT_NEAR(search.best(), truth, 0.1 * truth);
  }
}

// At the fixed point at once: one pass.
TEST(AccelerationSearch, StopsWhenAPassMovesTheDensityLessThanTheTolerance) {
  AccelerationSearch search(0.5, 0.02, 8);
  EXPECT_FALSE(search.Add(0.505));
  EXPECT_EQ(search.passes(), 1);
  EXPECT_DOUBLE_EQ(search.best(), 0.505);
  EXPECT_EQ(search.em_rate(), 0.0);
  AccelerationSearch capped(0.5, 0.02, 2);
  EXPECT_TRUE(capped.Add(1.0));
  EXPECT_DOUBLE_EQ(capped.next(), 1.0);  // a plain step first
  EXPECT_FALSE(capped.Add(1.5));
  EXPECT_DOUBLE_EQ(capped.best(), 1.5);
}

TEST(AccelerationNoiseEstimator, NothingToMeasure) {
  const MotionModels models = MakeMotionModels(ConstantVelocity(0.5), 1.0 / kFps);
  AccelerationNoiseEstimator estimator(models, 1.0 / kFps);
  EXPECT_EQ(estimator.Estimate().sigma_m_per_s2, 0.0);
  estimator.AddTrack(std::vector<FilterStep>(1));  // one step: no interval
  EXPECT_EQ(estimator.Estimate().tracks, 0);
}

// Three objects each going round a circle of 0.5 m at a speed that makes its acceleration
// `acceleration_m_per_s2` (v² / r), seen by four cameras at 10 fps for 20 s.
TrackerReport TrackCircles(double acceleration_m_per_s2, bool from_sequence) {
  const auto cameras = test::RingCameras(4);
  constexpr int kFrames = 200;
  constexpr double kCirclesFps = 10.0, kRadius = 0.5;
  const double omega = std::sqrt(acceleration_m_per_s2 / kRadius);
  std::vector<test::SyntheticObject> objects;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d centre(0.8 + 1.3 * (i - 1), -0.8 + 0.4 * (i - 1), 0.75);
    test::SyntheticObject o{"ball", {}};
    for (int f = 0; f < kFrames; ++f) {
      const double a = omega * f / kCirclesFps + 2.0 * i;
      o.positions.push_back(centre + kRadius * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
    }
    objects.push_back(o);
  }
  const auto dets = test::ProjectObjects(cameras, objects, kFrames, 1.0, 5);
  TrackerOptions options;
  options.motion.model = MotionKind::kConstantVelocity;
  options.motion.move_acceleration_noise_m_per_s2 = 1.0;
  options.motion.acceleration_from_sequence = from_sequence;
  return TrackObjects(cameras, dets, test::MakeScene({{"ball", false}}, kCirclesFps), options).report;
}

// The tracker measures the accelerations on its own tracks and tracks with them: livelier
// objects, a larger density (three times for four times the acceleration); the reported
// interval holds the density used. Off, the configured density stays.
TEST(AccelerationFromSequence, TheTrackerMeasuresHowHardItsObjectsAccelerate) {
  const TrackerReport calm = TrackCircles(0.2, true), lively = TrackCircles(0.8, true);
  for (const TrackerReport* r : {&calm, &lively}) {
    EXPECT_TRUE(r->acceleration_from_sequence);
    EXPECT_EQ(r->acceleration.tracks, 3);
    EXPECT_GE(r->acceleration_passes, 2);
    EXPECT_LE(r->acceleration_passes, 8);
    EXPECT_GT(r->acceleration_noise_m_per_s2, r->acceleration.sigma_low_m_per_s2);
    EXPECT_LT(r->acceleration_noise_m_per_s2, r->acceleration.sigma_high_m_per_s2);
  }
  EXPECT_GT(lively.acceleration_noise_m_per_s2, 2.0 * calm.acceleration_noise_m_per_s2);
  const TrackerReport off = TrackCircles(0.8, false);
  EXPECT_FALSE(off.acceleration_from_sequence);
  EXPECT_EQ(off.acceleration_passes, 0);
  EXPECT_EQ(off.acceleration_noise_m_per_s2, 1.0);
}

}  // namespace
}  // namespace mvtrack
