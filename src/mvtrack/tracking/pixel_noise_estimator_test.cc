#include "mvtrack/tracking/pixel_noise_estimator.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace mvtrack {
namespace {

// d² of a 2-D innovation of true noise `true_px` under an assumed noise `assumed_px`.
double D2(std::mt19937& rng, double true_px, double assumed_px) {
  std::normal_distribution<double> n(0.0, true_px);
  const double x = n(rng), y = n(rng);
  return (x * x + y * y) / (assumed_px * assumed_px);
}

TEST(PixelNoiseEstimator, LevelsAreFactorsOfTwo) {
  EXPECT_EQ(PixelNoiseEstimator::Level(1.0), 4);
  EXPECT_EQ(PixelNoiseEstimator::Level(1.99), 4);
  EXPECT_EQ(PixelNoiseEstimator::Level(2.0), 5);
  EXPECT_EQ(PixelNoiseEstimator::Level(0.35), 2);
  EXPECT_EQ(PixelNoiseEstimator::Level(1e-9), 0);
  EXPECT_EQ(PixelNoiseEstimator::Level(1e9), PixelNoiseEstimator::kNumLevels - 1);
}

// The estimator is fed the innovations a tracker would see under its current scale: the
// scale converges to true / configured per level where the configured noise is too small, and
// stays 1 where it is too large (the configured noise is a floor).
TEST(PixelNoiseEstimator, ScalesConvergeToTheTrueNoisePerLevel) {
  std::mt19937 rng(7);
  PixelNoiseEstimator est(400);
  const double configured_a = 0.35, true_a = 1.6;  // configured too small (level 2)
  const double configured_b = 20.0, true_b = 3.0;  // configured too large (level 8)
  const int la = PixelNoiseEstimator::Level(configured_a), lb = PixelNoiseEstimator::Level(configured_b);
  const int unseen = PixelNoiseEstimator::Level(4.0);
  EXPECT_DOUBLE_EQ(est.Scale(la), 1.0);
  EXPECT_FALSE(est.Summarise().pooled_estimated);
  for (int i = 0; i < 10000; ++i) est.Add(la, D2(rng, true_a, configured_a * est.Scale(la)), 1.0);
  EXPECT_NEAR(est.Scale(la), true_a / configured_a, 0.1 * true_a / configured_a);
  // A level without samples of its own uses the pooled scale, here level a's.
  EXPECT_NEAR(est.Scale(unseen), est.Scale(la), 0.1 * est.Scale(la));
  for (int i = 0; i < 10000; ++i) {
    est.Add(la, D2(rng, true_a, configured_a * est.Scale(la)), 1.0);
    est.Add(lb, D2(rng, true_b, configured_b * est.Scale(lb)), 1.0);
  }
  EXPECT_NEAR(est.Scale(la), true_a / configured_a, 0.1 * true_a / configured_a);
  EXPECT_DOUBLE_EQ(est.Scale(lb), 1.0);
  // Innovations the track's uncertainty dominates are not used.
  est.Add(la, 1e6, 0.5);
  const PixelNoiseEstimator::Summary s = est.Summarise();
  ASSERT_EQ(s.configured_px_to_scale.size(), 2u);
  EXPECT_DOUBLE_EQ(s.configured_px_to_scale[0].first, 0.25);
  EXPECT_DOUBLE_EQ(s.configured_px_to_scale[1].first, 16.0);
  EXPECT_EQ(s.samples, 30000);
  EXPECT_TRUE(s.pooled_estimated);
}

// A correct configured noise stays (within the estimate's spread), and a quarter of the
// innovations being outliers (wrong boxes) moves it little: the median is robust.
TEST(PixelNoiseEstimator, RightNoiseStaysAndOutliersMoveItLittle) {
  std::mt19937 rng(3);
  PixelNoiseEstimator est(400);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double s = 2.0 * est.Scale(5);
    est.Add(5, u(rng) < 0.25 ? D2(rng, 40.0, s) : D2(rng, 2.0, s), 1.0);
  }
  EXPECT_GT(est.Scale(5), 0.95);
  EXPECT_LT(est.Scale(5), 1.35);
}

}  // namespace
}  // namespace mvtrack
