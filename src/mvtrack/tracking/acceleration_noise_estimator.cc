#include "mvtrack/tracking/acceleration_noise_estimator.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// Student's t 97.5 % quantile with `df` degrees of freedom: an interval from a handful of tracks
// is wider than two standard errors (3 tracks: 4.3). Tabled to 10, then 1.96 + 2.5 / df (within
// 0.02 of the exact values).
double StudentT975(int df) {
  constexpr double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228};
  if (df <= 10) return kTable[std::max(df, 1) - 1];
  return 1.96 + 2.5 / df;
}

}  // namespace

AccelerationNoiseEstimator::AccelerationNoiseEstimator(const MotionModels& models, double dt_s) : models_(models) {
  MVTRACK_CHECK(models.num_models == 1 && !models.models[0].HoldsVelocityAtZero() && dt_s > 0.0);
  Eigen::Matrix2d unit;
  unit << dt_s * dt_s * dt_s / 3.0, dt_s * dt_s / 2.0, dt_s * dt_s / 2.0, dt_s;
  unit_noise_inverse_ = unit.inverse();
}

void AccelerationNoiseEstimator::AddInterval(const Gaussian6& smoothed, const Gaussian6& next, const Matrix6d& gain) {
  const Matrix6d& f = models_.models[0].transition;
  const Matrix6d cross = next.cov * gain.transpose();  // Cov(x_{k+1}, x_k | all)
  const Vector6d deviation = next.mean - f * smoothed.mean;
  const Matrix6d expected = deviation * deviation.transpose() + next.cov - cross * f.transpose() -
                            f * cross.transpose() + f * smoothed.cov * f.transpose();
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix2d block;
    block << expected(axis, axis), expected(axis, axis + 3), expected(axis + 3, axis), expected(axis + 3, axis + 3);
    track_sum_ += 0.5 * (unit_noise_inverse_ * block).trace();
    ++track_count_;
  }
}

void AccelerationNoiseEstimator::EndTrack() {
  if (track_count_ > 0) {
    sums_.push_back(track_sum_);
    counts_.push_back(track_count_);
  }
  track_sum_ = 0.0;
  track_count_ = 0;
}

AccelerationNoiseEstimate AccelerationNoiseEstimator::Estimate() const {
  AccelerationNoiseEstimate e;
  double sum = 0.0;
  int64_t count = 0;
  for (size_t t = 0; t < sums_.size(); ++t) {
    sum += sums_[t];
    count += counts_[t];
  }
  if (count == 0 || !(sum > 0.0)) return e;
  e.tracks = static_cast<int>(sums_.size());
  e.intervals = count / 2;
  const double q2 = sum / static_cast<double>(count);
  e.sigma_m_per_s2 = std::sqrt(q2);
  // The ratio estimator's variance over tracks: Σ (S_t − q² n_t)² / (T (T − 1) n̄²).
  double q2_sigma = q2;  // one track: no spread to measure, a 100 % uncertainty
  if (e.tracks > 1) {
    const double tracks = static_cast<double>(e.tracks);
    const double mean_count = static_cast<double>(count) / tracks;
    double ss = 0.0;
    for (size_t t = 0; t < sums_.size(); ++t) {
      const double r = sums_[t] - q2 * static_cast<double>(counts_[t]);
      ss += r * r;
    }
    q2_sigma = std::sqrt(ss / (tracks * (tracks - 1.0))) / mean_count;
  }
  const double half = StudentT975(std::max(e.tracks - 1, 1)) * q2_sigma;
  e.sigma_low_m_per_s2 = std::sqrt(std::max(0.0, q2 - half));
  e.sigma_high_m_per_s2 = std::sqrt(q2 + half);
  return e;
}

AccelerationSearch::AccelerationSearch(double start_m_per_s2, double tolerance, int max_passes)
    : tolerance_(tolerance), max_passes_(max_passes), next_(start_m_per_s2) {
  MVTRACK_CHECK(start_m_per_s2 > 0.0 && tolerance > 0.0 && max_passes >= 1);
}

bool AccelerationSearch::Add(double em_sigma) {
  MVTRACK_CHECK(em_sigma > 0.0);
  const double x = std::log(next_), y = std::log(em_sigma) - x;
  x_.push_back(x);
  y_.push_back(y);
  double step = y;  // the plain EM step
  if (passes() >= 2) {
    const size_t n = x_.size() - 1;
    const double slope = (y_[n] - y_[n - 1]) / (x_[n] - x_[n - 1]);
    // A contraction's map M has slope 0..1, so y = log M − x falls with slope −1..0.
    if (std::isfinite(slope) && slope < -1e-3 && slope >= -1.0) step = -y / slope;
  }
  // The step is the distance to the fixed point as far as the passes tell.
  if (std::abs(step) < std::log1p(tolerance_) || passes() >= max_passes_) return false;
  constexpr double kMaxStep = 1.3862943611198906;  // log 4
  next_ = std::exp(x + std::clamp(step, -kMaxStep, kMaxStep));
  return true;
}

double AccelerationSearch::best() const {
  MVTRACK_CHECK(!x_.empty());
  size_t best = 0;
  for (size_t i = 1; i < x_.size(); ++i)
    if (std::abs(y_[i]) < std::abs(y_[best])) best = i;
  return std::exp(x_[best] + y_[best]);
}

double AccelerationSearch::em_rate() const {
  if (x_.size() < 2) return 0.0;
  const size_t n = x_.size() - 1;
  const double slope = (y_[n] - y_[n - 1]) / (x_[n] - x_[n - 1]);
  if (!std::isfinite(slope)) return 0.0;
  return std::clamp(1.0 + slope, 0.0, 0.99);
}

AccelerationNoiseEstimate WidenForMissingInformation(const AccelerationNoiseEstimate& step, double em_rate) {
  AccelerationNoiseEstimate e = step;
  if (e.sigma_m_per_s2 <= 0.0) return e;
  const double q2 = e.sigma_m_per_s2 * e.sigma_m_per_s2;
  const double widen = 1.0 / (1.0 - std::clamp(em_rate, 0.0, 0.99));
  const double half = widen * (e.sigma_high_m_per_s2 * e.sigma_high_m_per_s2 - q2);  // the interval's half of q²
  e.sigma_low_m_per_s2 = std::sqrt(std::max(0.0, q2 - half));
  e.sigma_high_m_per_s2 = std::sqrt(q2 + half);
  return e;
}

}  // namespace mvtrack
