#include "mvtrack/tracking/imm_filter.h"

#include <cmath>

namespace mvtrack {
namespace {

// Velocity variance the resting model keeps, so its covariance stays positive definite
// and mixing into the moving model starts from "almost still".
constexpr double kRestVelocitySigmaMPerS = 0.02;

// Probability of at least one switch in dt_s for a Poisson switching rate.
double SwitchProbability(double rate_per_s, double dt_s) { return -std::expm1(-rate_per_s * dt_s); }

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

MotionModels MakeMotionModels(const TrackerOptions& options, double dt_s) {
  MotionModels m;
  const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
  MotionModel& rest = m.models[kRestModel];
  rest.transition.setZero();
  rest.transition.topLeftCorner<3, 3>() = i3;
  rest.blocks << 1.0, 0.0, 0.0, 0.0;
  rest.process_noise.setZero();
  if (options.paper_mode) {
    m.num_models = 1;
    rest.process_noise.topLeftCorner<3, 3>() = options.paper_position_variance_m2 * i3;
    rest.process_noise.bottomRightCorner<3, 3>() = 1e-12 * i3;
    m.switch_probability << 1.0, 0.0, 0.0, 1.0;
    return m;
  }
  const double q_rest = options.rest_position_noise_m_per_sqrt_s;
  rest.process_noise.topLeftCorner<3, 3>() = q_rest * q_rest * dt_s * i3;
  rest.process_noise.bottomRightCorner<3, 3>() = kRestVelocitySigmaMPerS * kRestVelocitySigmaMPerS * i3;

  MotionModel& move = m.models[kMoveModel];
  move.transition.setIdentity();
  move.transition.topRightCorner<3, 3>() = dt_s * i3;
  move.blocks << 1.0, dt_s, 0.0, 1.0;
  const double q_horizontal = options.move_acceleration_noise_m_per_s2;
  const double q_vertical = options.move_vertical_acceleration_noise_m_per_s2 > 0.0
                                ? options.move_vertical_acceleration_noise_m_per_s2
                                : q_horizontal;
  const Eigen::Matrix3d qa =
      Eigen::Vector3d(q_horizontal * q_horizontal, q_horizontal * q_horizontal, q_vertical * q_vertical).asDiagonal();
  move.process_noise.topLeftCorner<3, 3>() = dt_s * dt_s * dt_s / 3.0 * qa;
  move.process_noise.topRightCorner<3, 3>() = dt_s * dt_s / 2.0 * qa;
  move.process_noise.bottomLeftCorner<3, 3>() = dt_s * dt_s / 2.0 * qa;
  move.process_noise.bottomRightCorner<3, 3>() = dt_s * qa;

  if (!options.rest_model) {
    // One model: the constant-velocity one, in slot 0 (a single model always sits there).
    m.models[0] = move;
    m.num_models = 1;
    m.switch_probability.setIdentity();
    return m;
  }
  const double p_rm = SwitchProbability(options.rest_to_move_rate_per_s, dt_s);
  const double p_mr = SwitchProbability(options.move_to_rest_rate_per_s, dt_s);
  m.switch_probability << 1.0 - p_rm, p_rm, p_mr, 1.0 - p_mr;
  return m;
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

ImmState MakeInitialState(const MotionModels& models, const TrackerOptions& options,
                          const Eigen::Vector3d& position_in_world, const Eigen::Matrix3d& position_cov) {
  ImmState s;
  s.num_models = models.num_models;
  Gaussian6 g;
  g.mean.head<3>() = position_in_world;
  g.cov.setZero();
  g.cov.topLeftCorner<3, 3>() = position_cov;
  const double sv = options.initial_velocity_sigma_m_per_s;
  g.cov.bottomRightCorner<3, 3>() = sv * sv * Eigen::Matrix3d::Identity();
  s.models[0] = g;
  s.models[1] = g;
  if (models.num_models == 1) {
    s.probability << 1.0, 0.0;
  } else {
    s.probability << 1.0 - options.initial_move_probability, options.initial_move_probability;
  }
  return s;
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
