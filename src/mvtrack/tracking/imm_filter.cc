#include "mvtrack/tracking/imm_filter.h"

#include <cmath>

namespace mvtrack {
namespace {

}  // namespace

Matrix6d MotionModel::Transition(const Matrix6d& m) const {
  Matrix6d out;
  out.topRows<3>() = blocks(0, 0) * m.topRows<3>() + blocks(0, 1) * m.bottomRows<3>();
  out.bottomRows<3>() = blocks(1, 0) * m.topRows<3>() + blocks(1, 1) * m.bottomRows<3>();
  return out;
}

bool MotionModel::HoldsVelocityAtZero() const {
  return blocks(1, 0) == 0.0 && blocks(1, 1) == 0.0 && process_noise.topRightCorner<3, 3>().isZero(0.0) &&
         process_noise.bottomLeftCorner<3, 3>().isZero(0.0);
}

void MotionModel::Predict(const Gaussian6& from, Gaussian6* to) const {
  const double a = blocks(0, 0), b = blocks(0, 1), c = blocks(1, 0), d = blocks(1, 1);
  const auto p11 = from.cov.topLeftCorner<3, 3>();
  const auto p12 = from.cov.topRightCorner<3, 3>();
  const auto p21 = from.cov.bottomLeftCorner<3, 3>();
  const auto p22 = from.cov.bottomRightCorner<3, 3>();
  // X = F P, then X Fᵀ, block by block.
  const Eigen::Matrix3d x11 = a * p11 + b * p21, x12 = a * p12 + b * p22;
  const Eigen::Matrix3d x21 = c * p11 + d * p21, x22 = c * p12 + d * p22;
  to->cov.topLeftCorner<3, 3>() = a * x11 + b * x12;
  to->cov.topRightCorner<3, 3>() = c * x11 + d * x12;
  to->cov.bottomLeftCorner<3, 3>() = a * x21 + b * x22;
  to->cov.bottomRightCorner<3, 3>() = c * x21 + d * x22;
  to->cov += process_noise;
  to->mean.head<3>() = a * from.mean.head<3>() + b * from.mean.tail<3>();
  to->mean.tail<3>() = c * from.mean.head<3>() + d * from.mean.tail<3>();
}

Gaussian6 ImmState::Combined() const {
  if (num_models == 1) return models[0];
  Gaussian6 g;
  g.mean = probability(0) * models[0].mean + probability(1) * models[1].mean;
  g.cov.setZero();
  for (int j = 0; j < num_models; ++j) {
    const Vector6d d = models[j].mean - g.mean;
    g.cov += probability(j) * (models[j].cov + d * d.transpose());
  }
  return g;
}

Gaussian3 ImmState::CombinedPosition() const {
  Gaussian3 g;
  if (num_models == 1) {
    g.mean = models[0].mean.head<3>();
    g.cov = models[0].cov.topLeftCorner<3, 3>();
    return g;
  }
  g.mean = probability(0) * models[0].mean.head<3>() + probability(1) * models[1].mean.head<3>();
  g.cov.setZero();
  for (int j = 0; j < num_models; ++j) {
    const Eigen::Vector3d d = models[j].mean.head<3>() - g.mean;
    g.cov += probability(j) * (models[j].cov.topLeftCorner<3, 3>() + d * d.transpose());
  }
  return g;
}

void ImmPredict(const MotionModels& models, ImmState* state) {
  const int n = state->num_models;
  std::array<Gaussian6, kMaxModels>& mixed = state->last_start;
  Eigen::Vector2d c = Eigen::Vector2d(1.0, 0.0);
  if (n == 1) {
    mixed[0] = state->models[0];
  } else {
    // Mixing: c_j = sum_i pi_ij mu_i; mu_{i|j} = pi_ij mu_i / c_j.
    c.setZero();
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) c(j) += models.switch_probability(i, j) * state->probability(i);
    for (int j = 0; j < n; ++j) {
      Vector6d mean = Vector6d::Zero();
      std::array<double, kMaxModels> w{};
      for (int i = 0; i < n; ++i) {
        w[i] = models.switch_probability(i, j) * state->probability(i) / c(j);
        mean += w[i] * state->models[i].mean;
      }
      Matrix6d cov = Matrix6d::Zero();
      for (int i = 0; i < n; ++i) {
        const Vector6d d = state->models[i].mean - mean;
        cov += w[i] * (state->models[i].cov + d * d.transpose());
      }
      mixed[j].mean = mean;
      mixed[j].cov = cov;
    }
  }
  for (int j = 0; j < n; ++j) {
    models.models[j].Predict(mixed[j], &state->models[j]);
  }
  state->probability = c;
}

int MostProbableModel(const ImmState& state) {
  return (state.num_models > 1 && state.probability(1) > state.probability(0)) ? 1 : 0;
}

PackedGaussian6 PackedGaussian6::Pack(const Gaussian6& g) {
  PackedGaussian6 p;
  for (int i = 0; i < 6; ++i) p.mean[i] = g.mean(i);
  int n = 0;
  for (int c = 0; c < 6; ++c)
    for (int r = c; r < 6; ++r) p.cov_lower[n++] = g.cov(r, c);
  return p;
}

Gaussian6 PackedGaussian6::Unpack() const {
  Gaussian6 g;
  for (int i = 0; i < 6; ++i) g.mean(i) = mean[i];
  int n = 0;
  for (int c = 0; c < 6; ++c)
    for (int r = c; r < 6; ++r) g.cov(r, c) = g.cov(c, r) = cov_lower[n++];
  return g;
}

}  // namespace mvtrack
