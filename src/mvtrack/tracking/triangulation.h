#pragma once
// Ray geometry for initiation: closest approach of two rays, least-squares intersection of
// several rays, and its refinement on the pixel reprojection error (distortion included).

#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/pixel_observation.h"

namespace mvtrack {

struct RayApproach {
  double distance_m = 0.0;             // shortest distance between the two lines
  Eigen::Vector3d midpoint_in_world;   // midpoint of the shortest segment
  double t_a = 0.0, t_b = 0.0;         // ray parameters of the closest points (metres)
};

// Closest approach of two lines given by unit-direction rays. For parallel rays the
// distance is that of b's origin to line a and t_a, t_b are 0.
RayApproach ClosestApproach(const Ray& a, const Ray& b);

// Angle between two ray directions in [0, pi/2] (a line has no orientation).
double RayAngle(const Ray& a, const Ray& b);

// Distance of a point to the line of a ray.
double PointRayDistance(const Eigen::Vector3d& point_in_world, const Ray& ray);

// Point that minimises the summed squared distance to the lines (needs 2 non-parallel rays).
// Returns false when the rays are (numerically) all parallel.
bool IntersectRays(const std::vector<Ray>& rays, Eigen::Vector3d* point_in_world);

// The RMS over `observations` of each one's reprojection error at `point_in_world` in units of
// its own gated noise (PixelObservation::GateSigmaPx); +infinity when a camera cannot project
// the point.
double ReprojectionRmsSigmas(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& observations,
                             const Eigen::Vector3d& point_in_world);

// Gauss-Newton on the weighted pixel reprojection error, starting at *point_in_world;
// observation.camera indexes `cameras`.
// Returns the RMS reprojection error (px) at the result, or +infinity when a camera cannot
// project the point (behind it / beyond the distortion fold).
double RefineByReprojection(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& observations,
                            int iterations,
                            Eigen::Vector3d* point_in_world);

}  // namespace mvtrack
