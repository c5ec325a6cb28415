#pragma once
// Offline smoothing (conventions.md §10): a backward Rauch–Tung–Striebel pass over a finished track.
// For the IMM each forward step records the model most probable after that frame's
// measurements and that model's mixed state at the previous frame (imm_filter.h:
// MostProbableModel, ImmState::last_start); the pass smooths through that model, starting
// from the combined estimate of the last step. The model's prediction and cross-covariance
// are recomputed from the start state, so a step stays small (two packed Gaussians).

#include <cstdint>
#include <vector>

#include "mvtrack/tracking/imm_filter.h"

namespace mvtrack {

struct FilterStep {
  int frame = 0;
  int num_cameras = 0;  // cameras whose detections updated this step
  uint64_t cameras = 0;  // their bits (CameraBit; cameras beyond 64 have none)
  int model = -1;       // model of the prediction into this step; -1: none (the first step)
  PackedGaussian6 filtered;  // the filter's combined estimate after this frame's updates
  PackedGaussian6 start;     // `model`'s mixed state at the previous step
};

// One step of the backward pass: on entry `smoothed` is step k+1's smoothed state
// (`next`), on return step k's (`step`). When the prediction into k+1 cannot be inverted
// (not positive definite) step k keeps its filtered estimate and the step returns false.
// `gain`, when given, receives the smoother gain G_k (its columns beyond the model's moving
// part zero for the resting model): Cov(x_{k+1}, x_k | all) = P_s(k+1) G_kᵀ.
bool RtsStepBack(const MotionModels& models, const FilterStep& step, const FilterStep& next, Gaussian6* smoothed,
                 Matrix6d* gain = nullptr);

// A position covariance as it is written: symmetric, no eigenvalue below zero. The backward
// pass adds a difference of covariances, which can leave an eigenvalue a rounding error below
// zero (a variance of -6e-11 m² was seen, and the trajectory reader refused the file:
// docs/reliability.md); such eigenvalues become zero. A valid covariance comes back as it was, symmetrised.
Eigen::Matrix3d PositiveSemidefinite(const Eigen::Matrix3d& cov);

// `tracking: smoothing:`.
struct SmoothingOptions {
  bool enabled = true;

  template <typename V>
  void VisitFields(V& v) {
    v("enabled", enabled, "run the RTS smoother over finished tracks (an offline estimate from the whole track)");
  }
};

// Calls emit(k, smoothed state of step k) for every step, last to first. `Steps` is any
// random-access sequence of FilterStep (std::vector, ChunkedVector).
template <typename Steps, typename Emit>
void RtsSmooth(const MotionModels& models, const Steps& steps, Emit&& emit) {
  if (steps.empty()) return;
  Gaussian6 smoothed = steps.back().filtered.Unpack();
  emit(steps.size() - 1, smoothed);
  for (size_t k = steps.size() - 1; k-- > 0;) {
    RtsStepBack(models, steps[k], steps[k + 1], &smoothed);
    emit(k, smoothed);
  }
}

// A finished track's states as they are written: emit(k, state of step k) for every step,
// smoothed (options.enabled) or as the filter left them.
template <typename Steps, typename Emit>
void EmitTrackStates(const SmoothingOptions& options, const MotionModels& models, const Steps& steps, Emit&& emit) {
  if (options.enabled) {
    RtsSmooth(models, steps, emit);
    return;
  }
  for (size_t k = 0; k < steps.size(); ++k) emit(k, steps[k].filtered.Unpack());
}

}  // namespace mvtrack
