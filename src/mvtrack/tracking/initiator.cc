#include "mvtrack/tracking/initiator.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "mvtrack/tracking/triangulation.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// Rays meet in front of both cameras and within a room-sized range: pairs whose closest
// point is behind a camera or kilometres away are coincidences of nearly parallel lines.
constexpr double kMaxRangeM = 50.0;

struct RayPair {
  double distance_m;
  int a, b;
  Eigen::Vector3d midpoint;
  bool operator<(const RayPair& o) const { return std::tie(distance_m, a, b) < std::tie(o.distance_m, o.a, o.b); }
};

bool InFront(const Eigen::Vector3d& point, const Ray& ray) {
  const double t = (point - ray.origin_in_world).dot(ray.direction_in_world);
  return t > 0.0 && t < kMaxRangeM;
}

}  // namespace

void InitiationOptions::Check() const {
  MVTRACK_CHECK_OPTION(ray_distance_m > 0.0, "tracking.initiation.ray_distance_m must be > 0, got {}", ray_distance_m);
  MVTRACK_CHECK_OPTION(parallel_angle_rad >= 0.0 && parallel_angle_rad < 1.5707963267948966,
                       "tracking.initiation.parallel_angle_rad must be in [0, pi/2), got {}", parallel_angle_rad);
  MVTRACK_CHECK_OPTION(unique_class_min_cameras >= 2 && multi_class_min_cameras >= 2,
                       "tracking.initiation: starting a track needs at least 2 cameras (unique_class_min_cameras {}, "
                       "multi_class_min_cameras {})",
                       unique_class_min_cameras, multi_class_min_cameras);
  MVTRACK_CHECK_OPTION(max_reprojection_px > 0.0, "tracking.initiation.max_reprojection_px must be > 0, got {}",
                       max_reprojection_px);
  MVTRACK_CHECK_OPTION(max_reprojection_sigmas >= 0.0 && std::isfinite(max_reprojection_sigmas),
                       "tracking.initiation.max_reprojection_sigmas must be >= 0, got {}", max_reprojection_sigmas);
  MVTRACK_CHECK_OPTION(refine_iterations >= 0, "tracking.initiation.refine_iterations must be >= 0, got {}",
                       refine_iterations);
  MVTRACK_CHECK_OPTION(position_sigma_m > 0.0, "tracking.initiation.position_sigma_m must be > 0, got {}",
                       position_sigma_m);
  MVTRACK_CHECK_OPTION(min_distance_m >= 0.0 && relaxed_distance_m >= 0.0,
                       "tracking.initiation: min_distance_m and relaxed_distance_m must be >= 0");
  MVTRACK_CHECK_OPTION(relax_every_s > 0.0, "tracking.initiation.relax_every_s must be > 0, got {}", relax_every_s);
}

int CountEffectiveCameras(const std::vector<Ray>& rays, double parallel_angle_rad) {
  std::vector<const Ray*> counted;
  for (const Ray& r : rays) {
    bool distinct = true;
    for (const Ray* c : counted) distinct = distinct && RayAngle(r, *c) >= parallel_angle_rad;
    if (distinct) counted.push_back(&r);
  }
  return static_cast<int>(counted.size());
}

std::vector<NewObject> FindNewObjects(const std::vector<Camera>& cameras, const std::vector<InitiationRay>& rays,
                                      int min_cameras, const std::vector<Eigen::Vector3d>& existing_positions,
                                      double min_distance_to_existing_m, const InitiationOptions& options) {
  std::vector<NewObject> found;
  const int n = static_cast<int>(rays.size());
  if (n < 2) return found;
  const double eps = options.ray_distance_m;
  std::vector<RayPair> pairs;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (rays[a].observation.camera == rays[b].observation.camera) continue;
      const RayApproach ap = ClosestApproach(rays[a].ray, rays[b].ray);
      if (ap.distance_m > eps || !InFront(ap.midpoint_in_world, rays[a].ray) || !InFront(ap.midpoint_in_world, rays[b].ray))
        continue;
      pairs.push_back({ap.distance_m, a, b, ap.midpoint_in_world});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<Eigen::Vector3d> exclusion = existing_positions;
  std::vector<char> used(n, 0);
  const int num_cameras = static_cast<int>(cameras.size());
  for (const RayPair& pair : pairs) {
    if (used[pair.a] || used[pair.b]) continue;
    // Gather, per further camera, its unused ray nearest to the seed point.
    std::vector<int> members = {pair.a, pair.b};
    std::vector<double> best_dist(num_cameras, eps);
    std::vector<int> best_ray(num_cameras, -1);
    for (int r = 0; r < n; ++r) {
      const int c = rays[r].observation.camera;
      if (used[r] || c == rays[pair.a].observation.camera || c == rays[pair.b].observation.camera) continue;
      if (!InFront(pair.midpoint, rays[r].ray)) continue;
      const double d = PointRayDistance(pair.midpoint, rays[r].ray);
      if (d < best_dist[c]) {
        best_dist[c] = d;
        best_ray[c] = r;
      }
    }
    for (int c = 0; c < num_cameras; ++c)
      if (best_ray[c] >= 0) members.push_back(best_ray[c]);
    std::vector<Ray> member_rays;
    for (int m : members) member_rays.push_back(rays[m].ray);
    const int effective = CountEffectiveCameras(member_rays, options.parallel_angle_rad);
    if (effective < min_cameras) continue;

    Eigen::Vector3d point = pair.midpoint;
    if (!IntersectRays(member_rays, &point)) continue;
    std::vector<PixelObservation> obs;
    for (int m : members) obs.push_back(rays[m].observation);
    const double rms_px = RefineByReprojection(cameras, obs, options.refine_iterations, &point);
    const bool agree = options.max_reprojection_sigmas > 0.0
                           ? ReprojectionRmsSigmas(cameras, obs, point) <= options.max_reprojection_sigmas
                           : rms_px <= options.max_reprojection_px;
    if (!agree) continue;
    bool near_existing = false;
    for (const Eigen::Vector3d& e : exclusion)
      near_existing = near_existing || (e - point).norm() < min_distance_to_existing_m;
    // The rays are consumed either way: they belong to the object that is already tracked.
    for (int m : members) used[m] = 1;
    if (near_existing) continue;
    NewObject obj;
    obj.position_in_world = point;
    obj.rays = members;
    obj.num_effective_cameras = effective;
    obj.rms_reprojection_px = rms_px;
    exclusion.push_back(point);
    found.push_back(std::move(obj));
  }
  return found;
}

Initiator::Initiator(const InitiationOptions& options, const std::vector<ClassConfig>& classes, double fps)
    : options_(options), relax_every_frames_(FramesIn(options.relax_every_s, fps)) {
  for (const ClassConfig& c : classes) unique_.push_back(c.unique);
}

void Initiator::Initiate(int frame, const std::vector<Camera>& cameras, const std::vector<PixelObservation>& obs,
                         const std::vector<char>& used, const TrackingVolume& volume, const std::vector<Track>& tracks,
                         std::vector<NewTrackSeed>* seeds) {
  seeds->clear();
  const bool relaxed = frame % relax_every_frames_ == 0;
  const double min_distance = relaxed ? options_.relaxed_distance_m : options_.min_distance_m;
  // Bucket the unused detections by class (the observations are sorted by camera, class).
  std::vector<std::vector<int>>& by_class = unused_by_class_;
  by_class.resize(unique_.size());
  for (std::vector<int>& c : by_class) c.clear();
  for (size_t o = 0; o < obs.size(); ++o)
    if (!used[o]) by_class[obs[o].class_index].push_back(static_cast<int>(o));
  for (size_t cls = 0; cls < unique_.size(); ++cls) {
    if (by_class[cls].size() < 2) continue;
    rays_.clear();
    for (int o : by_class[cls]) {
      const auto ray = cameras[obs[o].camera].RayFromPixel(obs[o].pixel);
      if (!ray) {
        ++counts_.invalid_rays;
        continue;
      }
      // A ray that never enters the volume cannot see an object.
      if (!volume.RayMeets(*ray)) {
        ++counts_.outside_volume;
        continue;
      }
      rays_.push_back({obs[o], *ray});
    }
    existing_.clear();
    for (const Track& t : tracks)
      if (t.class_index == static_cast<int>(cls) && !t.ended()) existing_.push_back(t.state.CombinedPosition().mean);
    const int min_cameras = unique_[cls] ? options_.unique_class_min_cameras : options_.multi_class_min_cameras;
    for (const NewObject& n : FindNewObjects(cameras, rays_, min_cameras, existing_, min_distance, options_)) {
      if (!volume.Contains(n.position_in_world)) continue;
      seeds->push_back({static_cast<int>(cls), n.position_in_world, static_cast<int>(n.rays.size())});
    }
  }
}

}  // namespace mvtrack
