#pragma once
// The detections' pixel noise, estimated from the data (tracking.measurement.estimate_noise).
//
// The configured measurement model (sigma_px, box_sigma_fraction, confidence_exponent) is a
// guess of how far a box centre lies from the projection of its object; detectors differ by
// factors of several (a fraction of a pixel to a few pixels for tableware at the same
// confidences, tens of pixels for a person detector's boxes). Too small a noise makes a resting
// track reject its own object's boxes as motion (the IMM switches to moving, its gate opens and
// it takes a neighbour's box). The estimator watches the innovations of established tracks and
// scales the configured noise up until they are consistent with it: the median of
// d² = eᵀ S⁻¹ e (S = H P Hᵀ + σ² I, 2 dof) is that of a chi-square with 2 degrees of freedom,
// 2 ln 2. The scale is kept per noise level (the configured sigma in factors of two), because
// a detector's confidence and box size need not change its noise the way the configured model
// says; a level without enough samples yet uses the scale of all levels together.
//
// The configured noise is a floor (scales >= 1). Innovations see less than the noise that
// matters: mostly resting objects, whose boxes are steadier than those of a moving one (a
// detector lags and blurs, and its lower confidence there widens the configured noise), and a
// walker's box wanders with the gait, slowly, so the track follows part of it (the estimate can
// be half the noise measured against the truth). Lowered to that, the noise would cut moving
// objects' tracks and swap people in a crowd (docs/results.md). Deterministic: the samples are
// taken in frame order.

#include <cstdint>
#include <vector>

namespace mvtrack {

class PixelNoiseEstimator {
 public:
  static constexpr int kNumLevels = 16;
  static constexpr int kLevelOfOnePx = 4;  // level l holds configured sigmas in [2^(l-4), 2^(l-3)) px

  // `samples_per_estimate`: innovations a level (and the pool of all levels) collects before
  // its scale is re-estimated. Must be > 0.
  explicit PixelNoiseEstimator(int samples_per_estimate);

  // The level of a configured noise sigma_px (> 0): floor(log2 sigma) + kLevelOfOnePx,
  // clamped to [0, kNumLevels).
  static int Level(double configured_sigma_px);

  // The factor the configured noise of `level` is multiplied by: 1 until estimated.
  double Scale(int level) const;

  // One innovation of an established track: its d² under the scaled noise of `level`, and
  // the noise's share of S, sigma² / (sigma² + tr(H P Hᵀ) / 2). Innovations the track's own
  // uncertainty dominates (share below kMinNoiseShare) say little about the detector and are
  // not used: their d² hardly changes with the scale, and following them drives it to zero.
  void Add(int level, double d2, double noise_share);
  static constexpr double kMinNoiseShare = 0.8;
  // Bounds of a scale: the configured noise is a floor (above), and noise beyond 16 times it
  // is no longer the configured model's detector, which a tracker should not silently become.
  static constexpr double kMinScale = 1.0, kMaxScale = 16.0;

  // What was estimated, for the report: per level that was estimated, its scale; the pooled
  // scale (what the other levels use) and whether it was estimated; the innovations used.
  struct Summary {
    std::vector<std::pair<double, double>> configured_px_to_scale;  // level's sigma (2^(l-4) px), scale
    double pooled_scale = 1.0;
    bool pooled_estimated = false;
    int64_t samples = 0;
  };
  Summary Summarise() const;

 private:
  struct Pool {
    std::vector<double> d2;
    double scale = 1.0;
    bool estimated = false;
  };
  // Re-estimates a pool's scale from its samples and clears them.
  static void Estimate(Pool* pool);

  int samples_per_estimate_;
  Pool levels_[kNumLevels];
  Pool all_;
  int64_t samples_ = 0;
};

}  // namespace mvtrack
