#include "mvtrack/tracking/motion_model.h"

#include <cmath>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// Velocity variance the resting model keeps, so its covariance stays positive definite
// and mixing into the moving model starts from "almost still".
constexpr double kRestVelocitySigmaMPerS = 0.02;

// Probability of at least one switch in dt_s for a Poisson switching rate.
double SwitchProbability(double rate_per_s, double dt_s) { return -std::expm1(-rate_per_s * dt_s); }

}  // namespace

void MotionOptions::Check() const {
  MVTRACK_CHECK_OPTION(rest_position_noise_m_per_sqrt_s > 0.0,
                       "tracking.motion.rest_position_noise_m_per_sqrt_s must be > 0, got {}",
                       rest_position_noise_m_per_sqrt_s);
  MVTRACK_CHECK_OPTION(move_acceleration_noise_m_per_s2 > 0.0,
                       "tracking.motion.move_acceleration_noise_m_per_s2 must be > 0, got {}",
                       move_acceleration_noise_m_per_s2);
  MVTRACK_CHECK_OPTION(move_vertical_acceleration_noise_m_per_s2 >= 0.0,
                       "tracking.motion.move_vertical_acceleration_noise_m_per_s2 must be >= 0 (0: as the horizontal), got {}",
                       move_vertical_acceleration_noise_m_per_s2);
  MVTRACK_CHECK_OPTION(rest_to_move_rate_per_s > 0.0, "tracking.motion.rest_to_move_rate_per_s must be > 0, got {}",
                       rest_to_move_rate_per_s);
  MVTRACK_CHECK_OPTION(move_to_rest_rate_per_s > 0.0, "tracking.motion.move_to_rest_rate_per_s must be > 0, got {}",
                       move_to_rest_rate_per_s);
  MVTRACK_CHECK_OPTION(random_walk_variance_m2_per_s > 0.0,
                       "tracking.motion.random_walk_variance_m2_per_s must be > 0, got {}", random_walk_variance_m2_per_s);
  MVTRACK_CHECK_OPTION(initial_velocity_sigma_m_per_s > 0.0,
                       "tracking.motion.initial_velocity_sigma_m_per_s must be > 0, got {}", initial_velocity_sigma_m_per_s);
  MVTRACK_CHECK_OPTION(initial_move_probability > 0.0 && initial_move_probability < 1.0,
                       "tracking.motion.initial_move_probability must be in (0, 1), got {}", initial_move_probability);
}

MotionModels MakeMotionModels(const MotionOptions& options, double dt_s) {
  MotionModels m;
  const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
  MotionModel& rest = m.models[kRestModel];
  rest.transition.setZero();
  rest.transition.topLeftCorner<3, 3>() = i3;
  rest.blocks << 1.0, 0.0, 0.0, 0.0;
  rest.process_noise.setZero();
  if (options.model == MotionKind::kRandomWalk) {
    m.num_models = 1;
    rest.process_noise.topLeftCorner<3, 3>() = options.random_walk_variance_m2_per_s * dt_s * i3;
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

  if (options.model == MotionKind::kConstantVelocity) {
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

ImmState MakeInitialState(const MotionModels& models, const MotionOptions& options,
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

}  // namespace mvtrack
