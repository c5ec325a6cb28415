#include "colmap/tracking/rts_smoother.h"

#include <cmath>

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
void RtsSmooth(std::vector<FilterStep>* steps) {
  std::vector<FilterStep>& s = *steps;
  Matrix6d gain_t;
  for (int k = static_cast<int>(s.size()) - 2; k >= 0; --k) {
    const PredictionRecord& next = s[k + 1].prediction;
    if (!SolveSpd6(next.predicted.cov, next.cross, &gain_t) || !gain_t.allFinite()) continue;
    const Matrix6d gain = gain_t.transpose();
    Gaussian6& cur = s[k].estimate;
    const Gaussian6& smoothed_next = s[k + 1].estimate;
    cur.mean = next.start.mean + gain * (smoothed_next.mean - next.predicted.mean);
    const Matrix6d delta = smoothed_next.cov - next.predicted.cov;
    cur.cov = next.start.cov + gain * delta * gain_t;
    cur.cov = 0.5 * (cur.cov + cur.cov.transpose());
  }
}

}  // namespace mvtrack
