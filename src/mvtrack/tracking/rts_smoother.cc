#include "mvtrack/tracking/rts_smoother.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// Solves a X = b for symmetric positive definite `a` by Cholesky, written out: Eigen's
// fixed-size LDLT/LLT solve with a matrix right-hand side goes through its general blocked
// kernels, which cost more than the rest of the smoother. False when `a` is not positive
// definite (X untouched).
template <int N, int M>
bool SolveSpd(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, M>& b,
              Eigen::Matrix<double, N, M>* x) {
  Eigen::Matrix<double, N, N> l = Eigen::Matrix<double, N, N>::Zero();
  for (int j = 0; j < N; ++j) {
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 0.0)) return false;
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < N; ++i) {
      double v = a(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v / l(j, j);
    }
  }
  for (int c = 0; c < M; ++c) {
    double y[N];
    for (int i = 0; i < N; ++i) {
      double v = b(i, c);
      for (int k = 0; k < i; ++k) v -= l(i, k) * y[k];
      y[i] = v / l(i, i);
    }
    for (int i = N - 1; i >= 0; --i) {
      double v = y[i];
      for (int k = i + 1; k < N; ++k) v -= l(k, i) * (*x)(k, c);
      (*x)(i, c) = v / l(i, i);
    }
  }
  return true;
}

// The RTS step given the top N rows of C = F P_0. N = 6 is the general step; N = 3 serves a
// model that holds velocity at zero (the resting model): F = [a I, b I; 0, 0] with Q
// block-diagonal makes P_p block-diagonal and the bottom rows of C zero, so the gain has only
// three non-zero columns, G = [C_topᵀ P_p,11⁻¹, 0], and only the position blocks of the
// smoothed-minus-predicted differences enter: a third of the work, for the model objects
// spend most of a trial in.
template <int N>
bool StepBack(const Eigen::Matrix<double, N, 6>& cross_top, const Gaussian6& start, const Gaussian6& predicted,
              Gaussian6* smoothed, Matrix6d* gain_out) {
  const Eigen::Matrix<double, N, N> predicted_cov = predicted.cov.template topLeftCorner<N, N>();
  Eigen::Matrix<double, N, 6> gain_t;
  if (!SolveSpd<N, 6>(predicted_cov, cross_top, &gain_t) || !gain_t.allFinite()) return false;
  const Eigen::Matrix<double, 6, N> gain = gain_t.transpose();
  smoothed->mean = start.mean + gain * (smoothed->mean.template head<N>() - predicted.mean.template head<N>());
  const Eigen::Matrix<double, N, N> delta = smoothed->cov.template topLeftCorner<N, N>() - predicted_cov;
  const Matrix6d cov = start.cov + gain * delta * gain_t;
  smoothed->cov = 0.5 * (cov + cov.transpose());
  if (gain_out) {
    gain_out->setZero();
    gain_out->template leftCols<N>() = gain;
  }
  return true;
}

}  // namespace

// With x_0, P_0 the state at k the prediction started from (the filtered state for a single
// model, the mixed state of the chosen model for the IMM), x_p, P_p the prediction for k+1
// and C = Cov(x_{k+1}, x_k) = F P_0, the smoother gain is G = Cᵀ P_p⁻¹ = P_0 Fᵀ P_p⁻¹; then
//   x_s(k) = x_0 + G (x_s(k+1) − x_p),  P_s(k) = P_0 + G (P_s(k+1) − P_p) Gᵀ.
bool RtsStepBack(const MotionModels& models, const FilterStep& step, const FilterStep& next, Gaussian6* smoothed,
                 Matrix6d* gain) {
  MVTRACK_CHECK(next.model >= 0 && next.model < models.num_models);
  const MotionModel& model = models.models[next.model];
  const Gaussian6 start = next.start.Unpack();
  Gaussian6 predicted;
  model.Predict(start, &predicted);
  const Matrix6d cross = model.Transition(start.cov);
  const bool ok = model.HoldsVelocityAtZero()
                      ? StepBack<3>(cross.topRows<3>(), start, predicted, smoothed, gain)
                      : StepBack<6>(cross, start, predicted, smoothed, gain);
  if (!ok) *smoothed = step.filtered.Unpack();
  return ok;
}

Eigen::Matrix3d PositiveSemidefinite(const Eigen::Matrix3d& cov) {
  const Eigen::Matrix3d sym = 0.5 * (cov + cov.transpose());
  // Sylvester's criterion on the leading minors: cheap, and true for nearly every point.
  const double m1 = sym(0, 0), m2 = sym(0, 0) * sym(1, 1) - sym(0, 1) * sym(0, 1);
  if (m1 > 0.0 && m2 > 0.0 && sym.determinant() > 0.0) return sym;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sym);
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() >= 0.0) return sym;
  const Eigen::Matrix3d clamped =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() * eig.eigenvectors().transpose();
  return 0.5 * (clamped + clamped.transpose());
}

}  // namespace mvtrack
