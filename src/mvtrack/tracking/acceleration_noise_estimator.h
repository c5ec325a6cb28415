#pragma once
// How hard the objects of a sequence accelerate, measured on its own tracks
// (`tracking.motion.acceleration_from_sequence`): the maximum-likelihood white-acceleration
// density of the constant-velocity model, horizontally (the vertical part stays configured: a
// person's height barely changes, and what vertical motion the tracks show is mostly box noise).
//
// One estimate is one expectation-maximisation step (Shumway & Stoffer 1982): the RTS smoother
// of each finished track, run with the model's density q₀, gives the expected squared
// deviation from constant velocity of every frame interval, E[e eᵀ] with e = x_{k+1} − F x_k,
// including the smoother's own uncertainty (its covariances and the lag-one cross-covariance
// P_s(k+1) Gₖᵀ); the density that makes those deviations likeliest is
//   q² = mean over intervals and horizontal axes of ½ tr(Q₁⁻¹ E[e eᵀ]_axis),
// Q₁ = [dt³/3 dt²/2; dt²/2 dt] the process noise of a unit density. Repeated (track again with
// the new density, estimate again) it climbs to the likeliest density; the smoothed states'
// own second differences would not (they are smoothed with q₀ and shrink towards it). Where
// positions are noisy against what one frame's acceleration moves them (5 cm against 3 cm at
// 4 fps) each step closes only a tenth of the way, so AccelerationSearch finds the step's fixed
// point by secant steps instead (4-6 passes where plain steps need tens).
//
// The uncertainty treats tracks, not frames, as independent (a walker's accelerations are
// correlated for seconds): for one step, the ratio estimator's standard error over tracks with
// Student's t at one degree of freedom fewer than tracks. The likeliest density is the step's
// fixed point q = M(q), so a fluctuation of the step's statistic moves it by that fluctuation
// over 1 − M'(q) (AccelerationSearch::em_rate): with noisy positions M' is near 1 and the
// density far less certain than one step's spread.

#include <cstdint>
#include <vector>

#include "mvtrack/tracking/imm_filter.h"
#include "mvtrack/tracking/rts_smoother.h"

namespace mvtrack {

struct AccelerationNoiseEstimate {
  int tracks = 0;
  int64_t intervals = 0;             // frame intervals the estimate rests on
  double sigma_m_per_s2 = 0.0;       // the density's square root: a velocity change of this
                                     // many m/s per axis within a second (0 without intervals)
  double sigma_low_m_per_s2 = 0.0;   // 95 %: Student's t over the tracks, on the density
  double sigma_high_m_per_s2 = 0.0;
};

class AccelerationNoiseEstimator {
 public:
  // `models`: a single constant-velocity model (checked), the one the tracks were filtered
  // with; it must outlive the estimator.
  AccelerationNoiseEstimator(const MotionModels& models, double dt_s);

  // One finished track's filter steps, one per frame (rts_smoother.h), smoothed backwards with
  // the smoother's own step. Tracks shorter than two steps add nothing.
  template <typename Steps>
  void AddTrack(const Steps& steps) {
    if (steps.size() < 2) return;
    Gaussian6 next = steps[steps.size() - 1].filtered.Unpack();  // smoothed state of step k + 1
    for (size_t k = steps.size() - 1; k-- > 0;) {
      Gaussian6 smoothed = next;
      Matrix6d gain;
      if (RtsStepBack(models_, steps[k], steps[k + 1], &smoothed, &gain)) AddInterval(smoothed, next, gain);
      next = smoothed;
    }
    EndTrack();
  }

  AccelerationNoiseEstimate Estimate() const;

 private:
  // The interval k -> k + 1 of the track being added: smoothed states of both ends and the
  // smoother gain G_k between them.
  void AddInterval(const Gaussian6& smoothed, const Gaussian6& next, const Matrix6d& gain);
  void EndTrack();

  const MotionModels& models_;
  Eigen::Matrix2d unit_noise_inverse_;  // Q₁⁻¹
  double track_sum_ = 0.0;              // the track being added
  int64_t track_count_ = 0;
  std::vector<double> sums_;            // per track: Σ ½ tr(Q₁⁻¹ E[e eᵀ]) over intervals and axes
  std::vector<int64_t> counts_;         // per track: intervals × 2
};

// The fixed point of the EM step q -> M(q) (one tracking pass each), by secant steps on
// log M(q) − log q from the configured start: a plain step first, then secants, each at most
// a factor 4 from the one before, and a plain step where the secant would not be a
// contraction's. Done when the next step would move the density by less than `tolerance` (a
// share) or after `max_passes`.
class AccelerationSearch {
 public:
  AccelerationSearch(double start_m_per_s2, double tolerance, int max_passes);

  // The density for the next pass.
  double next() const { return next_; }
  // The pass run at next() estimated `em_sigma` (> 0). Returns whether to run another.
  bool Add(double em_sigma);
  int passes() const { return static_cast<int>(x_.size()); }
  // The density found: the pass whose own step moved it least.
  double best() const;
  // M's slope at the density found (0..0.99; 0 before two passes): the share of the
  // information about the density that the smoothing leaves missing.
  double em_rate() const;

 private:
  double tolerance_;
  int max_passes_;
  double next_;
  std::vector<double> x_, y_;  // log q of each pass, log M(q) − log q
};

// The estimate of the pass at the density found, its interval widened by 1 / (1 − em_rate)
// for the fixed point's sensitivity.
AccelerationNoiseEstimate WidenForMissingInformation(const AccelerationNoiseEstimate& step, double em_rate);

}  // namespace mvtrack
