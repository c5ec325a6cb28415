#pragma once
// The motion part of a track: an Interacting Multiple Model filter (Blom & Bar-Shalom) of a
// resting model (position random walk with tiny noise, velocity held at zero) and a
// constant-velocity model (white acceleration), both on the state [x y z vx vy vz] in metres
// and m/s, or one model alone (motion_model.h makes the set from the options).
//
// Each frame: ImmPredict() (mixing + prediction), any number of ImmPixelUpdate() calls with
// single-pixel measurements (ekf_update.h), then MostProbableModel() and that model's
// last_start for the smoother (rts_smoother.h).

#include <array>

#include <Eigen/Core>


namespace mvtrack {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct Gaussian6 {
  Vector6d mean = Vector6d::Zero();
  Matrix6d cov = Matrix6d::Identity();
};

// A Gaussian6 stored in 27 numbers instead of 42 (the covariance's lower triangle, column by
// column): a track keeps two per frame for the smoother, and at 1M detections per trial the
// memory traffic of the full matrices cost more than the filter arithmetic.
struct PackedGaussian6 {
  std::array<double, 6> mean{};
  std::array<double, 21> cov_lower{};

  static PackedGaussian6 Pack(const Gaussian6& g);
  // Exact inverse of Pack for a symmetric covariance.
  Gaussian6 Unpack() const;
};

// The position part of a state: what projection, association and initiation look at.
struct Gaussian3 {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();
};

inline constexpr int kMaxModels = 2;
inline constexpr int kRestModel = 0;
inline constexpr int kMoveModel = 1;

struct MotionModel {
  Matrix6d transition = Matrix6d::Identity();  // F
  Matrix6d process_noise = Matrix6d::Zero();   // Q, per frame
  // F = blocks ⊗ I₃: both models act on x, y, z alike, so F is four scaled 3x3 identities
  // (rest: [1 0; 0 0], constant velocity: [1 dt; 0 1]). Predict() uses this structure.
  Eigen::Matrix2d blocks = Eigen::Matrix2d::Identity();

  // F x, F P Fᵀ + Q, written out on the 3x3 blocks (~10x fewer operations than the 6x6
  // products). Tested against the products.
  void Predict(const Gaussian6& from, Gaussian6* to) const;
  // F m, on the blocks.
  Matrix6d Transition(const Matrix6d& m) const;
  // True when F sets velocity to zero (bottom blocks 0) and Q does not couple position and
  // velocity: the prediction's covariance is then block-diagonal (the smoother uses this).
  bool HoldsVelocityAtZero() const;
};

// The model set for one frame interval dt_s.
struct MotionModels {
  int num_models = 2;
  std::array<MotionModel, kMaxModels> models;
  // switch_probability(i, j): P(model j at k+1 | model i at k).
  Eigen::Matrix2d switch_probability = Eigen::Matrix2d::Identity();
};

struct ImmState {
  std::array<Gaussian6, kMaxModels> models;
  Eigen::Vector2d probability = Eigen::Vector2d(1.0, 0.0);  // model probabilities, sum 1
  int num_models = 2;
  // Left by the last ImmPredict, for the smoother: each model's mixed starting state at k
  // (its prediction for k+1 is MotionModel::Predict of it).
  std::array<Gaussian6, kMaxModels> last_start;

  // Moment-matched mixture of the models.
  Gaussian6 Combined() const;
  // Its position part only (mean and 3x3 covariance), at a quarter of the cost.
  Gaussian3 CombinedPosition() const;
};

// Mixing + prediction by one frame.
void ImmPredict(const MotionModels& models, ImmState* state);

// The model now most probable (call after the frame's updates). The RTS smoother runs
// through it from the previous frame ("most-likely-model" IMM smoothing: the resting model
// then smooths position only, the moving one position and velocity).
int MostProbableModel(const ImmState& state);

}  // namespace mvtrack
