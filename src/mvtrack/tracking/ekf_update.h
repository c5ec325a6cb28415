#pragma once
// The EKF measurement step from one detection's pixel in one camera (paper §4.5): the
// measurement model is the camera's projection with its distortion (conventions.md §3), linearised
// with the analytic Jacobian of Camera::ProjectWorld. One camera is enough to update a
// track; the depth along that camera's ray stays uncertain.

#include <optional>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/imm_filter.h"

namespace mvtrack {

// The paper's noise: sigma · (2 − conf)^exponent, in pixels.
double MeasurementSigmaPx(double sigma_px, double confidence, double exponent);

// Student-t measurement noise by one reweighting step (a heavy-tailed update): for a
// detection at squared Mahalanobis distance d2 (2 dof) under sigma_px, the noise
// sigma · sqrt((dof + d2) / (dof + 2)) when d2 > 2, else sigma (no detection is trusted more
// than its nominal noise). dof = 0 keeps sigma (the Gaussian update).
double RobustSigmaPx(double sigma_px, double d2, double dof);

struct PixelInnovation {
  Eigen::Vector2d predicted_px = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, 3> jacobian = Eigen::Matrix<double, 2, 3>::Zero();  // d(pixel)/d(position)
  Eigen::Matrix2d hph = Eigen::Matrix2d::Zero();  // H P Hᵀ, without the measurement noise
  Eigen::Vector3d linearised_at = Eigen::Vector3d::Zero();  // the position, in the world
};

// Linearises the projection at the state's position. False when the camera cannot see it
// (behind the camera or beyond the distortion fold).
bool LinearisePixel(const Camera& camera, const Gaussian6& state, PixelInnovation* innovation);
bool LinearisePixel(const Camera& camera, const Gaussian3& position, PixelInnovation* innovation);

// Squared Mahalanobis distance of `pixel` and log det S for S = H P Hᵀ + sigma² I.
void PixelMahalanobis(const PixelInnovation& innovation, const Eigen::Vector2d& pixel, double sigma_px,
                      double* d2, double* log_det_s);

// EKF update of `state` with the pixel (symmetric form P − K S Kᵀ, exactly symmetric and
// tested to stay positive definite under thousands of tight updates). Returns the
// measurement log-likelihood, or -infinity (state untouched) when the camera cannot see the
// state.
double EkfPixelUpdate(const Camera& camera, const Eigen::Vector2d& pixel, double sigma_px, Gaussian6* state);

// The same update with a linearisation made at a nearby position (the IMM mixture's, shared
// by association and both models: one projection per track and camera instead of three).
// The state's predicted pixel is taken to first order, h(x) ≈ predicted_px + J (x −
// linearised_at): exact at the linearisation point, and for the few millimetres the IMM's
// models differ by, second-order errors are far below a pixel noise.
double EkfPixelUpdate(const PixelInnovation& linearised, const Eigen::Vector2d& pixel, double sigma_px,
                      Gaussian6* state);

// IMM update: every model is updated, model probabilities re-weighted by their likelihoods.
// Returns false (state untouched) when no model is visible in the camera.
bool ImmPixelUpdate(const Camera& camera, const Eigen::Vector2d& pixel, double sigma_px, ImmState* state);
// Same with one linearisation for all models (see EkfPixelUpdate above).
void ImmPixelUpdate(const PixelInnovation& linearised, const Eigen::Vector2d& pixel, double sigma_px,
                    ImmState* state);

// The log height of a box that spans from the floor to twice the tracked point's height (a
// person standing: tracking.measurement.box_from_floor), predicted in `camera` for `point_in_world`, with
// its gradient d ln(height)/d(point): the distance between the projections of the points
// straight above (at twice its height) and below it (on the floor). Nullopt where the camera
// cannot see either or the box is under a pixel high.
struct FloorBoxHeight {
  double log_height_px = 0.0;
  Eigen::RowVector3d gradient = Eigen::RowVector3d::Zero();
};
std::optional<FloorBoxHeight> PredictFloorBoxHeight(const Camera& camera, const Eigen::Vector3d& point_in_world);

// Updates every model with the measured box height of such a box: ln(box_height_px) against
// PredictFloorBoxHeight at the model's mean, with log-ratio sigma `log_sigma` (scalar EKF
// update); the model probabilities re-weighted by the likelihoods. A box whose squared
// normalised innovation (under the mixture's prediction) exceeds `max_d2` is not used: a
// box cut by an occluder or merged with a neighbour's measures neither. Returns whether the
// box was used.
bool ImmFloorBoxHeightUpdate(const Camera& camera, double box_height_px, double log_sigma, double max_d2,
                             ImmState* state);

// A height prior (people walking on a floor): every model's z is updated with the scalar
// pseudo-measurement z_m ± sigma_m (H = [0 0 1 0 0 0]), the model probabilities untouched.
// A detection then fixes a track's depth along its camera's ray by where the ray meets that
// height, so one camera places a person and association is not left to the image alone.
void ImmHeightUpdate(double z_m, double sigma_m, ImmState* state);

}  // namespace mvtrack
