#include "mvtrack/tracking/persistent_error.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Dense>

#include "mvtrack/tracking/track.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// Eigenvalues below this share of the largest are a direction no camera sees (along one
// camera's ray): the pseudo-inverse leaves it to the filter's covariance.
constexpr double kRankTolerance = 1e-9;
// A walker's innovations that do not scatter at all (a test's exact boxes) still have a
// mean known to no better than this [px²].
constexpr double kMinVariancePx2 = 1e-6;

Eigen::Matrix3d PseudoInverse(const Eigen::Matrix3d& h) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(h);
  const Eigen::Vector3d values = eig.eigenvalues();
  const double tol = kRankTolerance * std::max(0.0, values.maxCoeff());
  Eigen::Vector3d inverse = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i)
    if (values(i) > tol && tol > 0.0) inverse(i) = 1.0 / values(i);
  return eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

void UncertaintyOptions::Check() const {
  MVTRACK_CHECK_OPTION(stretch_s > 0.0, "tracking.uncertainty.stretch_s must be > 0, got {}", stretch_s);
}

PersistentErrorEstimator::PersistentErrorEstimator(const UncertaintyOptions& options, int num_cameras,
                                                   uint64_t moving_cameras, double fps)
    : options_(options), num_cameras_(num_cameras), moving_cameras_(moving_cameras),
      min_rest_frames_(FramesIn(options.stretch_s, fps)) {}

void PersistentErrorEstimator::Accumulate(int frame, int camera, const Eigen::Vector2d& x, double w,
                                          bool innovations, RestStretch* stretch) const {
  if (!options_.persistent_error || (moving_cameras_ & CameraBit(camera)) || !x.allFinite() || !(w > 0.0)) return;
  if (stretch->cameras.empty()) {
    stretch->cameras.resize(static_cast<size_t>(num_cameras_));
    stretch->first_frame = frame;
    stretch->innovations = innovations;
  }
  stretch->last_frame = frame;
  RestStretch::PerCamera& c = stretch->cameras[static_cast<size_t>(camera)];
  c.weighted_sum_px += w * x;
  c.weight += w;
  c.sum_sq_px2 += x.squaredNorm();
  ++c.count;
}

void PersistentErrorEstimator::Add(int frame, int camera, const Eigen::Vector2d& pixel, double sigma_px,
                                   RestStretch* stretch) const {
  if (sigma_px > 0.0) Accumulate(frame, camera, pixel, 1.0 / (sigma_px * sigma_px), false, stretch);
}

void PersistentErrorEstimator::AddInnovation(int frame, int camera, const Eigen::Vector2d& innovation_px,
                                             RestStretch* stretch) const {
  Accumulate(frame, camera, innovation_px, 1.0, true, stretch);
}

void PersistentErrorEstimator::EndStretch(std::span<const Camera> cameras, RestStretch* stretch) {
  if (stretch->cameras.empty()) return;
  const RestStretch s = std::move(*stretch);
  *stretch = RestStretch{};
  if (s.last_frame - s.first_frame + 1 < min_rest_frames_) return;
  const Eigen::Vector3d position_in_world =
      s.innovations && s.positions > 0 ? Eigen::Vector3d(s.position_sum / s.positions) : s.position_in_world;
  // A camera that measured the track in a quarter of the stretch's frames has a mean.
  const int min_count = std::max(3, min_rest_frames_ / 4);
  std::vector<int> used;
  std::vector<Eigen::Matrix<double, 2, 3>> jacobian;
  std::vector<Eigen::Vector2d> residual;
  std::vector<double> weight, noise;  // a camera's mean: its precision and its noise's variance, per coordinate
  for (int c = 0; c < num_cameras_ && c < static_cast<int>(cameras.size()); ++c) {
    const RestStretch::PerCamera& m = s.cameras[static_cast<size_t>(c)];
    if (m.count < min_count) continue;
    Eigen::Matrix<double, 2, 3> j;
    const std::optional<Eigen::Vector2d> px = cameras[static_cast<size_t>(c)].ProjectWorld(position_in_world, &j);
    if (!px) continue;
    used.push_back(c);
    jacobian.push_back(j);
    const Eigen::Vector2d mean = m.weighted_sum_px / m.weight;
    if (s.innovations) {
      const double var = std::max(kMinVariancePx2, (m.sum_sq_px2 - m.count * mean.squaredNorm()) / (2.0 * (m.count - 1)));
      residual.push_back(mean);
      noise.push_back(var / m.count);
    } else {
      residual.push_back(mean - *px);
      noise.push_back(1.0 / m.weight);
    }
    weight.push_back(1.0 / noise.back());
  }
  if (used.size() < 2) return;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < used.size(); ++i) h += weight[i] * jacobian[i].transpose() * jacobian[i];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(h);
  if (!(eig.eigenvalues()(0) > kRankTolerance * eig.eigenvalues()(2))) return;  // rays (nearly) parallel
  const Eigen::Matrix3d h_inverse = h.inverse();
  Sample sample;
  for (size_t i = 0; i < used.size(); ++i) {
    sample.target += residual[i].squaredNorm();
    // An innovation is not fitted to its own pixel: its mean's noise is its own, both coordinates.
    if (s.innovations) sample.target -= 2.0 * noise[i];
    for (size_t k = 0; k < used.size(); ++k) {
      Eigen::Matrix2d m = -weight[k] * jacobian[i] * h_inverse * jacobian[k].transpose();
      if (k == i) m += Eigen::Matrix2d::Identity();
      const double a = m.squaredNorm();
      sample.a += a;
      if (!s.innovations) sample.target -= a * noise[k];  // the noise left in camera k's mean
    }
  }
  samples_.push_back(sample);
}

PersistentErrorEstimate PersistentErrorEstimator::Estimate() const {
  PersistentErrorEstimate out;
  out.num_stretches = static_cast<int>(samples_.size());
  // One b² for the rig's cameras: E[T_s] = b² A_s per stretch. Per camera the split is not what
  // the data determine: two cameras' residuals are one residual (the epipolar one) shared, and
  // with six a per-camera fit on the independent trials put some cameras at 0 and others at 8 px.
  // Every stretch counts, however far its residuals: a covariance is a mean square, and the
  // stretches a Gaussian error of that size would not give (a track that sat between two
  // objects, a thin object's box far off its centre) are errors the written points have.
  // (Leaving them out lowered b by a third on the independent trials and their points fell
  // outside their ellipsoids more often than 5 % of the time: docs/results.md.)
  double num = 0.0, den = 0.0;
  for (const Sample& sample : samples_) {
    num += sample.a * sample.target;
    den += sample.a * sample.a;
  }
  if (!(den > 0.0)) return out;
  const double b2 = std::max(0.0, num / den);
  // Its standard error, each stretch one cluster (its cameras share its point).
  double var = 0.0;
  for (const Sample& sample : samples_) {
    const double g = sample.a * (sample.target - sample.a * b2);
    var += g * g;
  }
  const double se_b2 = std::sqrt(var) / den;
  out.bias_px_low = std::sqrt(std::max(0.0, b2 - 1.96 * se_b2));
  out.bias_px_high = std::sqrt(b2 + 1.96 * se_b2);
  out.bias_px = std::sqrt(b2);
  out.estimated = true;
  return out;
}

Eigen::Matrix3d PersistentErrorEstimator::FloorCovariance(std::span<const Camera> cameras, double bias_px,
                                                          const Eigen::Vector3d& position_in_world,
                                                          uint64_t measured_by) const {
  if (!(bias_px > 0.0)) return Eigen::Matrix3d::Zero();
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  int n = 0;
  for (int c = 0; c < static_cast<int>(cameras.size()); ++c) {
    if (!(measured_by & CameraBit(c)) || (moving_cameras_ & CameraBit(c))) continue;
    Eigen::Matrix<double, 2, 3> j;
    if (!cameras[static_cast<size_t>(c)].ProjectWorld(position_in_world, &j)) continue;
    h += j.transpose() * j;
    ++n;
  }
  if (n == 0) return Eigen::Matrix3d::Zero();
  // Two or more cameras see every direction (unless their rays are parallel): the inverse;
  // one sees none along its ray.
  Eigen::Matrix3d h_plus;
  bool invertible = false;
  if (n >= 2) h.computeInverseWithCheck(h_plus, invertible);
  if (!invertible || !(h_plus.diagonal().minCoeff() > 0.0)) h_plus = PseudoInverse(h);
  const Eigen::Matrix3d floor = bias_px * bias_px * h_plus;
  return 0.5 * (floor + floor.transpose());
}

}  // namespace mvtrack
