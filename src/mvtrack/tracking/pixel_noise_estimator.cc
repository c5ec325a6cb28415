#include "mvtrack/tracking/pixel_noise_estimator.h"

#include <algorithm>
#include <cmath>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {
// Median of a chi-square with 2 degrees of freedom.
constexpr double kMedianChi2Dof2 = 1.3862943611198906;
// Largest change of a scale in one re-estimate: the gate truncates the innovations a scale
// that is far too small lets through, so the first estimates under-correct and several steps
// get there; a bounded step keeps one unlucky window from swinging the noise.
constexpr double kMaxStep = 2.0;
}  // namespace

PixelNoiseEstimator::PixelNoiseEstimator(int samples_per_estimate) : samples_per_estimate_(samples_per_estimate) {
  MVTRACK_CHECK_MSG(samples_per_estimate > 0, "samples_per_estimate must be > 0, got {}", samples_per_estimate);
}

int PixelNoiseEstimator::Level(double configured_sigma_px) {
  if (!(configured_sigma_px > 0.0)) return 0;
  const int level = static_cast<int>(std::floor(std::log2(configured_sigma_px))) + kLevelOfOnePx;
  return std::clamp(level, 0, kNumLevels - 1);
}

double PixelNoiseEstimator::Scale(int level) const {
  const Pool& p = levels_[std::clamp(level, 0, kNumLevels - 1)];
  return p.estimated ? p.scale : all_.scale;
}

void PixelNoiseEstimator::Add(int level, double d2, double noise_share) {
  if (!std::isfinite(d2) || !(noise_share >= kMinNoiseShare)) return;
  level = std::clamp(level, 0, kNumLevels - 1);
  // d² scales as 1 / scale² where the noise dominates S: each sample is kept as the d² the
  // configured noise (scale 1) would have given, so a pool's samples agree whatever scale
  // was in use when they were taken.
  const double used = Scale(level);
  const double d2_at_unit_scale = d2 * used * used;
  Pool& p = levels_[level];
  p.d2.push_back(d2_at_unit_scale);
  all_.d2.push_back(d2_at_unit_scale);
  ++samples_;
  if (static_cast<int>(p.d2.size()) >= samples_per_estimate_) {
    // A level's first estimate starts from the pooled scale its samples were taken under.
    if (!p.estimated) p.scale = all_.scale;
    Estimate(&p);
  }
  if (static_cast<int>(all_.d2.size()) >= samples_per_estimate_) Estimate(&all_);
}

void PixelNoiseEstimator::Estimate(Pool* pool) {
  std::vector<double>& d2 = pool->d2;
  const auto mid = d2.begin() + static_cast<std::ptrdiff_t>(d2.size() / 2);
  std::nth_element(d2.begin(), mid, d2.end());
  const double median = *mid;
  d2.clear();
  // Where the track's own uncertainty is part of S, d² fell by less than 1 / scale², and the
  // estimate undershoots a too-small noise: the next estimates, under the larger scale,
  // finish the correction (the fixed point is a median d² of 2 ln 2 under the scale in use).
  const double target = std::sqrt(median / kMedianChi2Dof2);
  pool->scale = std::clamp(std::clamp(target, pool->scale / kMaxStep, pool->scale * kMaxStep), kMinScale, kMaxScale);
  pool->estimated = true;
}

PixelNoiseEstimator::Summary PixelNoiseEstimator::Summarise() const {
  Summary s;
  for (int l = 0; l < kNumLevels; ++l)
    if (levels_[l].estimated) s.configured_px_to_scale.emplace_back(std::ldexp(1.0, l - kLevelOfOnePx), levels_[l].scale);
  s.pooled_scale = all_.scale;
  s.pooled_estimated = all_.estimated;
  s.samples = samples_;
  return s;
}

}  // namespace mvtrack
