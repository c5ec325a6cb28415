#include "mvtrack/tracking/ekf_update.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace mvtrack {
namespace {
constexpr double kLog2Pi = 1.8378770664093453;
}

double MeasurementSigmaPx(double sigma_px, double confidence, double exponent) {
  return sigma_px * std::pow(2.0 - confidence, exponent);
}

double RobustSigmaPx(double sigma_px, double d2, double dof) {
  if (!(dof > 0.0) || !(d2 > 2.0)) return sigma_px;
  return sigma_px * std::sqrt((dof + d2) / (dof + 2.0));
}

namespace {
bool LinearisePosition(const Camera& camera, const Eigen::Vector3d& position, const Eigen::Matrix3d& cov,
                       PixelInnovation* innovation) {
  const auto pixel = camera.ProjectWorld(position, &innovation->jacobian);
  if (!pixel) return false;
  innovation->predicted_px = *pixel;
  innovation->linearised_at = position;
  const Eigen::Matrix<double, 2, 3>& j = innovation->jacobian;
  innovation->hph = j * cov * j.transpose();
  return true;
}
}  // namespace

bool LinearisePixel(const Camera& camera, const Gaussian6& state, PixelInnovation* innovation) {
  return LinearisePosition(camera, state.mean.head<3>(), state.cov.topLeftCorner<3, 3>(), innovation);
}

bool LinearisePixel(const Camera& camera, const Gaussian3& position, PixelInnovation* innovation) {
  return LinearisePosition(camera, position.mean, position.cov, innovation);
}

void PixelMahalanobis(const PixelInnovation& innovation, const Eigen::Vector2d& pixel, double sigma_px,
                      double* d2, double* log_det_s) {
  Eigen::Matrix2d s = innovation.hph;
  s(0, 0) += sigma_px * sigma_px;
  s(1, 1) += sigma_px * sigma_px;
  const double det = s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0);
  const Eigen::Vector2d nu = pixel - innovation.predicted_px;
  // Closed-form 2x2 inverse: this runs for every track-detection pair.
  *d2 = (s(1, 1) * nu(0) * nu(0) - (s(0, 1) + s(1, 0)) * nu(0) * nu(1) + s(0, 0) * nu(1) * nu(1)) / det;
  *log_det_s = std::log(det);
}

namespace {

// The update given the Jacobian j of the projection and the state's predicted pixel.
double UpdateWithJacobian(const Eigen::Matrix<double, 2, 3>& j, const Eigen::Vector2d& predicted_px,
                          const Eigen::Vector2d& pixel, double sigma_px, Gaussian6* state) {
  // H = [J 0] touches position only, so P Hᵀ = P[:, 0:3] Jᵀ and H P Hᵀ = J (P Hᵀ)[0:3, :].
  const Eigen::Matrix<double, 6, 2> pht = state->cov.leftCols<3>() * j.transpose();
  Eigen::Matrix2d s = j * pht.topRows<3>();
  const double r = sigma_px * sigma_px;
  s(0, 1) = s(1, 0) = 0.5 * (s(0, 1) + s(1, 0));
  s(0, 0) += r;
  s(1, 1) += r;
  const double det = s(0, 0) * s(1, 1) - s(0, 1) * s(0, 1);
  Eigen::Matrix2d s_inv;
  s_inv << s(1, 1) / det, -s(0, 1) / det, -s(0, 1) / det, s(0, 0) / det;
  const Eigen::Matrix<double, 6, 2> k = pht * s_inv;
  const Eigen::Vector2d nu = pixel - predicted_px;
  state->mean += k * nu;
  // P − K S Kᵀ = P − K (P Hᵀ)ᵀ, made exactly symmetric. With the optimal gain this equals the
  // Joseph form; it is 6x cheaper and stays positive definite under thousands of tight
  // updates (ekf_update_test: RepeatedTightUpdatesStayPositiveDefinite).
  const Matrix6d kpht = k * pht.transpose();
  state->cov -= 0.5 * (kpht + kpht.transpose());
  return -0.5 * (nu.dot(s_inv * nu) + std::log(det) + 2.0 * kLog2Pi);
}

// Re-weights the model probabilities by the models' measurement log-likelihoods (-infinity:
// that model was not updated).
void ReweightModels(const std::array<double, kMaxModels>& log_lik, ImmState* state) {
  if (state->num_models == 1) return;
  const double max_ll = std::max(log_lik[0], log_lik[1]);
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int j = 0; j < state->num_models; ++j)
    if (std::isfinite(log_lik[j])) p(j) = state->probability(j) * std::exp(log_lik[j] - max_ll);
  // Keep both models alive: a probability of exactly 0 could never recover by mixing alone.
  constexpr double kMinProbability = 1e-9;
  p /= p.sum();
  for (int j = 0; j < state->num_models; ++j) p(j) = std::max(p(j), kMinProbability);
  p /= p.sum();
  state->probability = p;
}

}  // namespace

double EkfPixelUpdate(const Camera& camera, const Eigen::Vector2d& pixel, double sigma_px, Gaussian6* state) {
  Eigen::Matrix<double, 2, 3> j;
  const auto predicted_px = camera.ProjectWorld(state->mean.head<3>(), &j);
  if (!predicted_px) return -std::numeric_limits<double>::infinity();
  return UpdateWithJacobian(j, *predicted_px, pixel, sigma_px, state);
}

double EkfPixelUpdate(const PixelInnovation& linearised, const Eigen::Vector2d& pixel, double sigma_px,
                      Gaussian6* state) {
  const Eigen::Vector2d predicted_px =
      linearised.predicted_px + linearised.jacobian * (state->mean.head<3>() - linearised.linearised_at);
  return UpdateWithJacobian(linearised.jacobian, predicted_px, pixel, sigma_px, state);
}

bool ImmPixelUpdate(const Camera& camera, const Eigen::Vector2d& pixel, double sigma_px, ImmState* state) {
  std::array<double, kMaxModels> log_lik{};
  std::array<Gaussian6, kMaxModels> updated = state->models;
  double max_ll = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < state->num_models; ++j) {
    log_lik[j] = EkfPixelUpdate(camera, pixel, sigma_px, &updated[j]);
    max_ll = std::max(max_ll, log_lik[j]);
  }
  if (!std::isfinite(max_ll)) return false;
  for (int j = 0; j < state->num_models; ++j)
    if (std::isfinite(log_lik[j])) state->models[j] = updated[j];
  ReweightModels(log_lik, state);
  return true;
}

void ImmPixelUpdate(const PixelInnovation& linearised, const Eigen::Vector2d& pixel, double sigma_px,
                    ImmState* state) {
  std::array<double, kMaxModels> log_lik{};
  for (int j = 0; j < state->num_models; ++j)
    log_lik[j] = EkfPixelUpdate(linearised, pixel, sigma_px, &state->models[j]);
  ReweightModels(log_lik, state);
}

std::optional<FloorBoxHeight> PredictFloorBoxHeight(const Camera& camera, const Eigen::Vector3d& point_in_world) {
  // The box's top and bottom straight above and below the point, as the measured box centre is
  // its projection: a bottom on the nearer foot (lower in the image of a camera above) makes
  // a walker's box 5-10 % taller, but unless the centre's model moves with it the two disagree
  // on the depth (docs/results.md).
  const Eigen::Vector3d top(point_in_world.x(), point_in_world.y(), 2.0 * point_in_world.z());
  const Eigen::Vector3d bottom(point_in_world.x(), point_in_world.y(), 0.0);
  Eigen::Matrix<double, 2, 3> j_top, j_bottom;
  const auto top_px = camera.ProjectWorld(top, &j_top);
  const auto bottom_px = camera.ProjectWorld(bottom, &j_bottom);
  if (!top_px || !bottom_px) return std::nullopt;
  const Eigen::Vector2d span = *top_px - *bottom_px;
  const double height_px = span.norm();
  if (!(height_px > 1.0)) return std::nullopt;
  // The top moves by (dx, dy, 2 dz) when the point moves by (dx, dy, dz); the bottom by (dx, dy, 0).
  j_top.col(2) *= 2.0;
  j_bottom.col(2).setZero();
  FloorBoxHeight result;
  result.log_height_px = std::log(height_px);
  result.gradient = span.transpose() * (j_top - j_bottom) / (height_px * height_px);
  return result;
}

bool ImmFloorBoxHeightUpdate(const Camera& camera, double box_height_px, double log_sigma, double max_d2,
                             ImmState* state) {
  if (!(box_height_px > 0.0) || !(log_sigma > 0.0)) return false;
  const double measured = std::log(box_height_px);
  const double r = log_sigma * log_sigma;
  std::array<std::optional<FloorBoxHeight>, kMaxModels> predicted;
  for (int j = 0; j < state->num_models; ++j) predicted[j] = PredictFloorBoxHeight(camera, state->models[j].mean.head<3>());
  // The gate on the mixture's prediction (one model: its own).
  const Gaussian3 mixture = state->CombinedPosition();
  const auto at_mixture = state->num_models == 1 ? predicted[0] : PredictFloorBoxHeight(camera, mixture.mean);
  if (!at_mixture) return false;
  const double nu_mixture = measured - at_mixture->log_height_px;
  const double s_mixture = at_mixture->gradient * mixture.cov * at_mixture->gradient.transpose() + r;
  if (!(nu_mixture * nu_mixture <= max_d2 * s_mixture)) return false;
  std::array<double, kMaxModels> log_lik{};
  log_lik.fill(-std::numeric_limits<double>::infinity());
  bool updated = false;
  for (int j = 0; j < state->num_models; ++j) {
    Gaussian6& g = state->models[j];
    if (!predicted[j]) continue;
    const Vector6d pht = g.cov.leftCols<3>() * predicted[j]->gradient.transpose();
    const double s = predicted[j]->gradient * pht.head<3>() + r;
    const double nu = measured - predicted[j]->log_height_px;
    const Vector6d k = pht / s;
    g.mean += k * nu;
    g.cov -= k * pht.transpose();
    g.cov = 0.5 * (g.cov + g.cov.transpose()).eval();
    log_lik[j] = -0.5 * (nu * nu / s + std::log(s) + kLog2Pi);
    updated = true;
  }
  if (!updated) return false;
  ReweightModels(log_lik, state);
  return true;
}

void ImmHeightUpdate(double z_m, double sigma_m, ImmState* state) {
  for (int j = 0; j < state->num_models; ++j) {
    Gaussian6& g = state->models[j];
    const double s = g.cov(2, 2) + sigma_m * sigma_m;
    const Vector6d k = g.cov.col(2) / s;
    g.mean += k * (z_m - g.mean(2));
    // Joseph-free symmetric form P - K S Kᵀ, as the pixel update.
    g.cov -= k * k.transpose() * s;
    g.cov = 0.5 * (g.cov + g.cov.transpose()).eval();
  }
}

}  // namespace mvtrack
