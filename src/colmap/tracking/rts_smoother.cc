#include "colmap/tracking/rts_smoother.h"

#include <Eigen/Dense>

namespace mvtrack {

// With x_0, P_0 the state at k the prediction started from (the filtered state for a single
// model, the mixed state of the chosen model for the IMM), x_p, P_p the prediction for k+1
// and C = Cov(x_{k+1}, x_k) = F P_0, the smoother gain is G = Cᵀ P_p⁻¹ = P_0 Fᵀ P_p⁻¹; then
//   x_s(k) = x_0 + G (x_s(k+1) − x_p),  P_s(k) = P_0 + G (P_s(k+1) − P_p) Gᵀ.
void RtsSmooth(std::vector<FilterStep>* steps) {
  std::vector<FilterStep>& s = *steps;
  for (int k = static_cast<int>(s.size()) - 2; k >= 0; --k) {
    const PredictionRecord& next = s[k + 1].prediction;
    const Eigen::LDLT<Matrix6d> ldlt(next.predicted.cov);
    const Matrix6d gain = ldlt.solve(next.cross).transpose();
    if (!gain.allFinite()) continue;
    Gaussian6& cur = s[k].estimate;
    const Gaussian6& smoothed_next = s[k + 1].estimate;
    cur.mean = next.start.mean + gain * (smoothed_next.mean - next.predicted.mean);
    cur.cov = next.start.cov + gain * (smoothed_next.cov - next.predicted.cov) * gain.transpose();
    cur.cov = 0.5 * (cur.cov + cur.cov.transpose());
  }
}

}  // namespace mvtrack
