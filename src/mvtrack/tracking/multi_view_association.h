#pragma once
// Multi-view association (issue 14; `tracking.association.mode: multi_view`, the people preset).
// A frame's detections of one class are first grouped across cameras into 3D points: rays of
// different cameras that meet (the initiation's rule, initiation.h, with any two cameras).
// Predicted tracks and these points are then matched by one global assignment on the 3D
// negative log-likelihood. A crowd seen by several cameras is so resolved in the world, where
// people stand apart, and not camera by camera in images, where they overlap and a track can
// take a neighbour's box. What the points leave (detections seen by one camera only, tracks no
// point explains) goes through the per-camera association (association.h) afterwards.

#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/imm_filter.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/tracking/initiator.h"
#include "mvtrack/tracking/tracking_volume.h"

namespace mvtrack {

// Detections of several cameras that are one object.
struct ViewCluster {
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  // The position's covariance from the members' pixel noise through the projection (the
  // Gauss-Newton covariance (Σ Jᵢᵀ Jᵢ / σᵢ²)⁻¹) [m²].
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Identity();
  std::vector<int> observations;  // indices into the frame's observations, one per camera
};

// Clusters of the observations `candidates` (indices into `obs`, one class): rays within
// options.ray_distance_m of each other from >= 2 effective cameras, refined on the
// reprojection error (at most options.max_reprojection_px RMS), inside `volume`. Rays
// that cannot be formed or miss the volume join no cluster. Deterministic.
std::vector<ViewCluster> ClusterViews(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& obs,
                                      const std::vector<int>& candidates, const TrackingVolume& volume,
                                      const InitiationOptions& options);

// The covariance of a point measured by `members` (pixel noise sigma_px each) through the
// cameras' projections. Identity · 1e6 m² when the cameras do not fix it.
Eigen::Matrix3d PointCovarianceM2(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& members,
                                  const Eigen::Vector3d& point_in_world);

// For each track, the index of its cluster or -1: a minimum-cost assignment on
// d² + ln det S, d² = (xₜ − x_c)ᵀ S⁻¹ (xₜ − x_c), S = Pₜ + C_c, pairs with d² above gate_chi2
// (3 dof) never assigned. At most one cluster per track and one track per cluster.
std::vector<int> AssociateClusters(const std::vector<Gaussian3>& tracks, const std::vector<ViewCluster>& clusters,
                                   double gate_chi2);

}  // namespace mvtrack
