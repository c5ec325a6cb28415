#include "mvtrack/evaluation/reference_series.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvtrack/util/error.h"

namespace mvtrack {

ReferenceSeries::ReferenceSeries(const ReferenceBody& body, double max_gap_s)
    : body_(&body), t_(body.t_s), max_gap_s_(max_gap_s) {
  MVTRACK_CHECK(!t_.empty() && t_.size() == body.position_in_world.size());
  if (t_.size() >= 2) {
    dt_ = (t_.back() - t_.front()) / static_cast<double>(t_.size() - 1);
    uniform_ = dt_ > 0.0;
    for (size_t k = 0; k < t_.size() && uniform_; k += std::max<size_t>(1, t_.size() / 64))
      uniform_ = std::abs(t_[k] - (t_.front() + static_cast<double>(k) * dt_)) < 0.25 * dt_;
  }
}

bool ReferenceSeries::At(double t_s, Eigen::Vector3d* position) const {
  const size_t n = t_.size();
  if (!(t_s >= t_.front() && t_s <= t_.back())) return false;
  const auto& p = body_->position_in_world;
  if (n == 1) {
    *position = p[0];
    return p[0].allFinite();
  }
  size_t k;
  if (uniform_) {
    k = static_cast<size_t>(std::clamp((t_s - t_.front()) / dt_, 0.0, static_cast<double>(n - 2)));
    while (k + 2 < n && t_[k + 1] <= t_s) ++k;
    while (k > 0 && t_[k] > t_s) --k;
  } else {
    k = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t_s) - t_.begin());
    k = std::min(k == 0 ? 0 : k - 1, n - 2);
  }
  const double ta = t_[k], tb = t_[k + 1];
  const Eigen::Vector3d& pa = p[k];
  const Eigen::Vector3d& pb = p[k + 1];
  if (t_s == ta && pa.allFinite()) {
    *position = pa;
    return true;
  }
  if (t_s == tb && pb.allFinite()) {
    *position = pb;
    return true;
  }
  if (!pa.allFinite() || !pb.allFinite() || tb - ta > max_gap_s_) return false;
  const double w = (t_s - ta) / (tb - ta);
  *position = (1.0 - w) * pa + w * pb;
  return true;
}

std::vector<Eigen::Vector3d> TrackerOnFrames(const std::vector<const Tracklet*>& tracklets, int num_frames) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> out(static_cast<size_t>(std::max(0, num_frames)), Eigen::Vector3d::Constant(kNaN));
  std::vector<double> trace(out.size(), std::numeric_limits<double>::infinity());
  for (const Tracklet* t : tracklets) {
    for (const auto& point : t->points) {
      if (point.frame < 0 || point.frame >= num_frames) continue;
      const size_t f = static_cast<size_t>(point.frame);
      const double tr = point.covariance_m2.trace();
      if (tr < trace[f]) {
        trace[f] = tr;
        out[f] = point.position_in_world;
      }
    }
  }
  return out;
}

}  // namespace mvtrack
