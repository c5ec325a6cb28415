#include "mvtrack/tracking/initiation.h"

#include <algorithm>
#include <tuple>

#include "mvtrack/tracking/triangulation.h"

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
                                      double min_distance_to_existing_m, const TrackerOptions& options) {
  std::vector<NewObject> found;
  const int n = static_cast<int>(rays.size());
  if (n < 2) return found;
  const double eps = options.init_ray_distance_m;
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
    const double rms = RefineByReprojection(cameras, obs, options.init_refine_iterations, &point);
    if (!(rms <= options.init_max_reprojection_px)) continue;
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
    obj.rms_reprojection_px = rms;
    exclusion.push_back(point);
    found.push_back(std::move(obj));
  }
  return found;
}

}  // namespace mvtrack
