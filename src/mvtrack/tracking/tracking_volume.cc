#include "mvtrack/tracking/tracking_volume.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {
// Ray parameters are searched up to this range: a room, a plaza, not the horizon.
constexpr double kMaxRayRangeM = 1e4;
}  // namespace

void TrackingVolumeOptions::Check() const {
  MVTRACK_CHECK_OPTION(min_m.empty() || min_m.size() == 3, "tracking.volume.min_m must be empty or [x, y, z], got {} numbers", min_m.size());
  MVTRACK_CHECK_OPTION(max_m.empty() || max_m.size() == 3, "tracking.volume.max_m must be empty or [x, y, z], got {} numbers", max_m.size());
  MVTRACK_CHECK_OPTION(min_m.empty() == max_m.empty(), "tracking.volume: give both min_m and max_m, or neither");
  for (size_t i = 0; i < min_m.size() && i < max_m.size(); ++i)
    MVTRACK_CHECK_OPTION(min_m[i] < max_m[i], "tracking.volume: min_m[{}] = {} must be below max_m[{}] = {}", i, min_m[i], i, max_m[i]);
  MVTRACK_CHECK_OPTION(floor_polygon_m.empty() || (floor_polygon_m.size() % 2 == 0 && floor_polygon_m.size() >= 6),
                       "tracking.volume.floor_polygon_m must list >= 3 x, y corners, got {} numbers", floor_polygon_m.size());
  MVTRACK_CHECK_OPTION(margin_m >= 0.0, "tracking.volume.margin_m must be >= 0, got {}", margin_m);
  MVTRACK_CHECK_OPTION(end_margin_m >= 0.0, "tracking.volume.end_margin_m must be >= 0, got {}", end_margin_m);
  MVTRACK_CHECK_OPTION(ceiling_above_cameras_m >= 0.0, "tracking.volume.ceiling_above_cameras_m must be >= 0, got {}", ceiling_above_cameras_m);
}

TrackingVolume::TrackingVolume(std::vector<Eigen::Vector2d> floor_polygon, double min_z_m, double max_z_m)
    : polygon_(std::move(floor_polygon)), min_z_(min_z_m), max_z_(max_z_m) {
  MVTRACK_CHECK(polygon_.size() >= 3 && min_z_ < max_z_);
}

TrackingVolume TrackingVolume::FromOptions(const TrackingVolumeOptions& options, const SceneConfig& scene,
                                           const std::vector<Camera>& cameras) {
  if (!options.enabled) return TrackingVolume();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  double floor_z = 0.0;  // the world's z = 0 is the floor unless a landmark lies lower
  for (const LandmarkGroup& g : scene.landmarks)
    for (const LandmarkPoint& p : g.points) {
      lo = lo.cwiseMin(p.position_in_world);
      hi = hi.cwiseMax(p.position_in_world);
      floor_z = std::min(floor_z, p.position_in_world.z());
    }
  double top_camera_z = -std::numeric_limits<double>::infinity();
  for (const Camera& c : cameras) {
    lo = lo.cwiseMin(c.centre_in_world());
    hi = hi.cwiseMax(c.centre_in_world());
    top_camera_z = std::max(top_camera_z, c.centre_in_world().z());
  }
  if (!std::isfinite(top_camera_z) && options.min_m.empty() && options.floor_polygon_m.empty()) return TrackingVolume();
  const double m = options.margin_m;
  double min_z = floor_z - m;
  double max_z = top_camera_z + options.ceiling_above_cameras_m;
  Eigen::Vector2d xy_lo = lo.head<2>() - Eigen::Vector2d::Constant(m);
  Eigen::Vector2d xy_hi = hi.head<2>() + Eigen::Vector2d::Constant(m);
  if (!options.min_m.empty()) {
    xy_lo = Eigen::Vector2d(options.min_m[0], options.min_m[1]);
    xy_hi = Eigen::Vector2d(options.max_m[0], options.max_m[1]);
    min_z = options.min_m[2];
    max_z = options.max_m[2];
  }
  std::vector<Eigen::Vector2d> polygon;
  if (!options.floor_polygon_m.empty()) {
    for (size_t i = 0; i + 1 < options.floor_polygon_m.size(); i += 2)
      polygon.emplace_back(options.floor_polygon_m[i], options.floor_polygon_m[i + 1]);
  } else {
    polygon = {xy_lo, {xy_hi.x(), xy_lo.y()}, xy_hi, {xy_lo.x(), xy_hi.y()}};
  }
  MVTRACK_CHECK_OPTION(min_z < max_z, "tracking.volume: the floor (z = {}) is not below the ceiling (z = {})", min_z, max_z);
  TrackingVolume volume(std::move(polygon), min_z, max_z);
  volume.end_margin_m_ = options.end_margin_m;
  return volume;
}

bool TrackingVolume::ContainsXy(const Eigen::Vector2d& xy) const {
  // Even-odd rule.
  bool inside = false;
  for (size_t i = 0, j = polygon_.size() - 1; i < polygon_.size(); j = i++) {
    const Eigen::Vector2d& a = polygon_[i];
    const Eigen::Vector2d& b = polygon_[j];
    if ((a.y() > xy.y()) != (b.y() > xy.y()) && xy.x() < (b.x() - a.x()) * (xy.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

bool TrackingVolume::Contains(const Eigen::Vector3d& p) const {
  if (!bounded()) return p.allFinite();
  return p.z() >= min_z_ && p.z() <= max_z_ && ContainsXy(p.head<2>());
}

double TrackingVolume::DistanceOutside(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return std::numeric_limits<double>::infinity();
  if (!bounded()) return 0.0;
  const double dz = std::max({0.0, min_z_ - p.z(), p.z() - max_z_});
  double dxy = 0.0;
  if (!ContainsXy(p.head<2>())) {
    dxy = std::numeric_limits<double>::infinity();
    for (size_t i = 0, j = polygon_.size() - 1; i < polygon_.size(); j = i++) {
      const Eigen::Vector2d e = polygon_[i] - polygon_[j];
      const double len2 = e.squaredNorm();  // 0 for a repeated corner: its distance is the corner's
      const double s = len2 > 0.0 ? std::clamp((p.head<2>() - polygon_[j]).dot(e) / len2, 0.0, 1.0) : 0.0;
      dxy = std::min(dxy, (p.head<2>() - (polygon_[j] + s * e)).norm());
    }
  }
  return std::hypot(dxy, dz);
}

std::optional<std::pair<double, double>> TrackingVolume::RayInterval(const Ray& ray) const {
  const Eigen::Vector3d& o = ray.origin_in_world;
  const Eigen::Vector3d& d = ray.direction_in_world;
  if (!bounded()) return std::make_pair(0.0, kMaxRayRangeM);
  // The slab between floor and ceiling.
  double t0 = 0.0, t1 = kMaxRayRangeM;
  if (std::abs(d.z()) < 1e-12) {
    if (o.z() < min_z_ || o.z() > max_z_) return std::nullopt;
  } else {
    double a = (min_z_ - o.z()) / d.z(), b = (max_z_ - o.z()) / d.z();
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (!(t0 <= t1)) return std::nullopt;
  // Where the ray's floor projection crosses the polygon's edges, within the slab.
  std::vector<double> ts = {t0, t1};
  for (size_t i = 0, j = polygon_.size() - 1; i < polygon_.size(); j = i++) {
    const Eigen::Vector2d e = polygon_[i] - polygon_[j];
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (std::abs(denom) < 1e-15) continue;
    const Eigen::Vector2d w = polygon_[j] - o.head<2>();
    const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
    const double s = (w.x() * d.y() - w.y() * d.x()) / denom;
    if (s >= 0.0 && s <= 1.0 && t > t0 && t < t1) ts.push_back(t);
  }
  std::sort(ts.begin(), ts.end());
  double enter = std::numeric_limits<double>::infinity(), exit = -enter;
  for (size_t k = 0; k + 1 < ts.size(); ++k) {
    const double mid = 0.5 * (ts[k] + ts[k + 1]);
    if (ts[k + 1] > ts[k] && ContainsXy((o + mid * d).head<2>())) {
      enter = std::min(enter, ts[k]);
      exit = std::max(exit, ts[k + 1]);
    }
  }
  if (ts.front() == ts.back() && ContainsXy((o + ts.front() * d).head<2>())) enter = exit = ts.front();
  if (!(enter <= exit)) return std::nullopt;
  return std::make_pair(enter, exit);
}

}  // namespace mvtrack
