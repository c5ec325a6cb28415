#pragma once
// Starting new objects from the detections no track took (paper §4.4): rays of one class
// from different cameras that pass within epsilon of each other; a unique class needs 2
// cameras, a class with several instances 3; nearly parallel rays count as one camera; the
// point is the least-squares intersection refined on the pixel reprojection error. No new
// object near an existing track of its class (the caller relaxes that distance periodically).

#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/tracking/tracker_options.h"

namespace mvtrack {

// An unused detection of the class being initiated, with its ray.
struct InitiationRay {
  PixelObservation observation;
  Ray ray;
};

struct NewObject {
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  std::vector<int> rays;  // indices into the input rays, one per camera
  int num_effective_cameras = 0;
  double rms_reprojection_px = 0.0;
};

// Number of cameras the rays count as: a ray nearly parallel (angle below parallel_angle_rad)
// to one already counted does not count again. Rays are taken in the given order.
int CountEffectiveCameras(const std::vector<Ray>& rays, double parallel_angle_rad);

// New objects of one class, best (closest ray pair) first. `existing_positions` are the
// tracks of the class; objects found here are added to the exclusion as they are found.
// Deterministic for a given input order.
std::vector<NewObject> FindNewObjects(const std::vector<Camera>& cameras, const std::vector<InitiationRay>& rays,
                                      int min_cameras, const std::vector<Eigen::Vector3d>& existing_positions,
                                      double min_distance_to_existing_m, const TrackerOptions& options);

}  // namespace mvtrack
