#pragma once
// The motion model component: how a track's state [x y z vx vy vz] (m, m/s) evolves between
// frames, and what a new track's state is. Three models (`tracking.motion.model`):
//   rest_move          an IMM of a resting model (position random walk with tiny noise,
//                      velocity held at zero) and a constant-velocity model: objects that lie
//                      still between uses (tableware);
//   constant_velocity  the constant-velocity model alone: people never stand quite still, and a
//                      resting model that wins for a few frames holds a walker back;
//   random_walk        the paper's position-only random walk (the `paper` preset).
// The filter arithmetic is imm_filter.h; this file turns the options into its model set.

#include <span>

#include <Eigen/Core>

#include "mvtrack/tracking/imm_filter.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

enum class MotionKind { kRestMove, kConstantVelocity, kRandomWalk };
inline constexpr EnumName<MotionKind> kMotionKindNames[] = {{MotionKind::kRestMove, "rest_move"},
                                                            {MotionKind::kConstantVelocity, "constant_velocity"},
                                                            {MotionKind::kRandomWalk, "random_walk"}};
constexpr std::span<const EnumName<MotionKind>> EnumNames(MotionKind) { return kMotionKindNames; }

// `tracking: motion:`. SI units; rates per second, so one config serves 4 and 60 fps.
struct MotionOptions {
  MotionKind model = MotionKind::kRestMove;
  // A resting object still wanders by the detector's slow drift, a few mm over seconds.
  double rest_position_noise_m_per_sqrt_s = 0.002;
  // A hand moves tableware with accelerations of a few m/s².
  double move_acceleration_noise_m_per_s2 = 3.0;
  // 0: as move_acceleration_noise_m_per_s2. Else the vertical part of it: a walking person's
  // height changes far less than their course, and a height that stays is what tells two
  // people apart where their paths cross.
  double move_vertical_acceleration_noise_m_per_s2 = 0.0;
  // constant_velocity: how hard people (or whatever is tracked) accelerate differs by place and
  // purpose (pedestrians crossing a square, people turning in a small room). Where first passes
  // run (hypotheses.from_sequence) they measure the likeliest horizontal density on their own
  // tracks (acceleration_noise_estimator.h) and `mvtrack track` prints it; true: the tracking
  // uses it, starting the passes from move_acceleration_noise_m_per_s2 (kept where fewer than
  // three tracks measure it). Off by default: on the people datasets it helps pedestrians
  // crossing a square and costs people turning in a small room (docs/results.md).
  bool acceleration_from_sequence = false;
  // Model switching rates: an object is picked up about every 3 s of rest and put down about
  // 1.6 s after (the 30 fps per-frame probabilities 0.01 and 0.02 as rates).
  double rest_to_move_rate_per_s = 0.30150;
  double move_to_rest_rate_per_s = 0.60607;
  // random_walk: position variance added per second (the paper's 0.1 m² per frame at 30 fps).
  double random_walk_variance_m2_per_s = 3.0;
  // A new track's velocity is unknown: walking and carrying speeds are within a metre a second
  // or so; most new tableware tracks are at rest.
  double initial_velocity_sigma_m_per_s = 0.3;
  double initial_move_probability = 0.1;

  template <typename V>
  void VisitFields(V& v) {
    v("model", model, "rest_move (IMM of resting and moving: tableware), constant_velocity (people) or random_walk (the paper's)");
    v("rest_position_noise_m_per_sqrt_s", rest_position_noise_m_per_sqrt_s, "rest_move: random-walk density of a resting object [m/sqrt(s)]");
    v("move_acceleration_noise_m_per_s2", move_acceleration_noise_m_per_s2, "white acceleration of a moving object [m/s^2]");
    v("move_vertical_acceleration_noise_m_per_s2", move_vertical_acceleration_noise_m_per_s2, "0: as move_acceleration_noise_m_per_s2; else its vertical part [m/s^2] (people keep their height)");
    v("acceleration_from_sequence", acceleration_from_sequence, "constant_velocity: track with the horizontal acceleration density measured on the sequence's own tracks by first passes that decide at once (printed whenever such passes run), starting from move_acceleration_noise_m_per_s2 (kept where fewer than 3 tracks measure it)");
    v("rest_to_move_rate_per_s", rest_to_move_rate_per_s, "rest_move: rate of switching from resting to moving [1/s]");
    v("move_to_rest_rate_per_s", move_to_rest_rate_per_s, "rest_move: rate of switching from moving to resting [1/s]");
    v("random_walk_variance_m2_per_s", random_walk_variance_m2_per_s, "random_walk: position variance added per second [m^2/s]");
    v("initial_velocity_sigma_m_per_s", initial_velocity_sigma_m_per_s, "velocity uncertainty of a new track [m/s]");
    v("initial_move_probability", initial_move_probability, "rest_move: probability that a new track is moving [0..1]");
  }
  // Throws OptionError for values out of range.
  void Check() const;
};

// The model set for one frame interval dt_s.
MotionModels MakeMotionModels(const MotionOptions& options, double dt_s);

// A track's state at birth: position with the given covariance, velocity zero with
// initial_velocity_sigma_m_per_s, the moving model's probability initial_move_probability.
ImmState MakeInitialState(const MotionModels& models, const MotionOptions& options,
                          const Eigen::Vector3d& position_in_world, const Eigen::Matrix3d& position_cov);

}  // namespace mvtrack
