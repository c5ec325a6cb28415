#include "colmap/tracking/rts_smoother.h"

#include <cmath>

#include "colmap/util/error.h"

namespace mvtrack {
namespace {

// Solves a X = b for symmetric positive definite `a` by Cholesky, written out for 6x6: Eigen's
// fixed-size LDLT/LLT solve with a matrix right-hand side goes through its general blocked
// kernels, which cost more than the rest of the smoother. False when `a` is not positive
// definite (X untouched).
bool SolveSpd6(const Matrix6d& a, const Matrix6d& b, Matrix6d* x) {
  Matrix6d l = Matrix6d::Zero();
  for (int j = 0; j < 6; ++j) {
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 0.0)) return false;
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < 6; ++i) {
      double v = a(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v / l(j, j);
    }
  }
  for (int c = 0; c < 6; ++c) {
    double y[6];
    for (int i = 0; i < 6; ++i) {
      double v = b(i, c);
      for (int k = 0; k < i; ++k) v -= l(i, k) * y[k];
      y[i] = v / l(i, i);
    }
    for (int i = 5; i >= 0; --i) {
      double v = y[i];
      for (int k = i + 1; k < 6; ++k) v -= l(k, i) * (*x)(k, c);
      (*x)(i, c) = v / l(i, i);
    }
  }
  return true;
}

}  // namespace

// With x_0, P_0 the state at k the prediction started from (the filtered state for a single
// model, the mixed state of the chosen model for the IMM), x_p, P_p the prediction for k+1
// and C = Cov(x_{k+1}, x_k) = F P_0, the smoother gain is G = Cᵀ P_p⁻¹ = P_0 Fᵀ P_p⁻¹; then
//   x_s(k) = x_0 + G (x_s(k+1) − x_p),  P_s(k) = P_0 + G (P_s(k+1) − P_p) Gᵀ.
void RtsStepBack(const MotionModels& models, const FilterStep& step, const FilterStep& next, Gaussian6* smoothed) {
  MVTRACK_CHECK(next.model >= 0 && next.model < models.num_models);
  const MotionModel& model = models.models[next.model];
  const Gaussian6 start = next.start.Unpack();
  Gaussian6 predicted;
  model.Predict(start, &predicted);
  const Matrix6d cross = model.Transition(start.cov);
  Matrix6d gain_t;
  if (!SolveSpd6(predicted.cov, cross, &gain_t) || !gain_t.allFinite()) {
    *smoothed = step.filtered.Unpack();
    return;
  }
  const Matrix6d gain = gain_t.transpose();
  smoothed->mean = start.mean + gain * (smoothed->mean - predicted.mean);
  const Matrix6d delta = smoothed->cov - predicted.cov;
  smoothed->cov = start.cov + gain * delta * gain_t;
  smoothed->cov = 0.5 * (smoothed->cov + smoothed->cov.transpose());
}

}  // namespace mvtrack
