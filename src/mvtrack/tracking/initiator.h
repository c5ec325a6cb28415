#pragma once
// The initiator component: new objects from the detections no track took (paper §4.4): rays of
// one class from different cameras that pass within ray_distance_m of each other; a unique
// class needs unique_class_min_cameras cameras, a class with several instances
// multi_class_min_cameras; nearly parallel rays count as one camera; the point is the
// least-squares intersection refined on the pixel reprojection error. No new object near an
// existing track of its class, except every relax_every_s (stacked objects), and none outside
// the tracking volume.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/track.h"
#include "mvtrack/tracking/tracking_volume.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

// `tracking: initiation:`.
struct InitiationOptions {
  // Two cameras' rays to one object pass within a few centimetres (pixel noise and pose
  // error at a few metres); 4 cm keeps rays of neighbouring tableware apart.
  double ray_distance_m = 0.04;
  // Rays within 22.5 degrees see the object from nearly one direction: one camera's depth.
  double parallel_angle_rad = 0.39269908169872414;
  int unique_class_min_cameras = 2;
  // A class with several instances needs a third view: two rays of different objects of
  // one class meet by chance in a cluttered table.
  int multi_class_min_cameras = 3;
  double max_reprojection_px = 15.0;
  // > 0: instead, the largest RMS of each detection's residual in units of its own noise
  // (measurement.sigma_px and box_sigma_fraction, as the association gates it): a limit that
  // follows the image's resolution and the box's size, where a pixel limit fits one camera.
  double max_reprojection_sigmas = 0.0;
  int refine_iterations = 5;
  // The triangulated position's uncertainty: a few centimetres from two rays at a few metres.
  double position_sigma_m = 0.03;
  // No new track within a hand's width of a track of its class, except every relax_every_s
  // when stacked objects (a plate on a plate) may start within relaxed_distance_m.
  double min_distance_m = 0.25;
  double relaxed_distance_m = 0.04;
  double relax_every_s = 3.3333333333333335;

  template <typename V>
  void VisitFields(V& v) {
    v("ray_distance_m", ray_distance_m, "new objects: rays of two cameras must pass this close [m]");
    v("parallel_angle_rad", parallel_angle_rad, "rays closer in angle than this count as one camera [rad]");
    v("unique_class_min_cameras", unique_class_min_cameras, "cameras needed to start a track of a unique class");
    v("multi_class_min_cameras", multi_class_min_cameras, "cameras needed to start a track of a class with several instances");
    v("max_reprojection_px", max_reprojection_px, "new objects: largest RMS reprojection error after refinement [px]");
    v("max_reprojection_sigmas", max_reprojection_sigmas, "> 0: instead, the largest RMS of the residuals in units of each detection's own noise (sigma_px and box_sigma_fraction): follows the image's resolution [sigmas]");
    v("refine_iterations", refine_iterations, "Gauss-Newton iterations refining a new object's position");
    v("position_sigma_m", position_sigma_m, "position uncertainty of a new track [m]");
    v("min_distance_m", min_distance_m, "no new track this close to a track of its class [m]");
    v("relaxed_distance_m", relaxed_distance_m, "... except every relax_every_s, when this distance applies [m]");
    v("relax_every_s", relax_every_s, "period of the relaxed birth distance (stacked objects) [s]");
  }
  // Throws OptionError for values out of range.
  void Check() const;
};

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
                                      double min_distance_to_existing_m, const InitiationOptions& options);

// A new track's seed: its class, triangulated position and the number of rays that found it.
struct NewTrackSeed {
  int class_index = 0;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  int num_rays = 0;
};

class Initiator {
 public:
  Initiator(const InitiationOptions& options, const std::vector<ClassConfig>& classes, double fps);

  const InitiationOptions& options() const { return options_; }

  // The new objects of frame `frame` among the observations not `used`, in class order, each
  // class's best first; `tracks` are the tracks alive (ended ones are not in the way).
  // Appends the seeds to *seeds (cleared first).
  void Initiate(int frame, const std::vector<Camera>& cameras, const std::vector<PixelObservation>& obs,
                const std::vector<char>& used, const TrackingVolume& volume, const std::vector<Track>& tracks,
                std::vector<NewTrackSeed>* seeds);

  struct Counts {
    int64_t invalid_rays = 0;       // detections whose pixel gives no ray
    int64_t outside_volume = 0;     // unused detections whose ray misses the tracking volume
  };
  const Counts& counts() const { return counts_; }

 private:
  InitiationOptions options_;
  std::vector<bool> unique_;
  int relax_every_frames_;
  Counts counts_;
  // Per-frame buffers, kept so the frame loop does not allocate once they have grown.
  std::vector<std::vector<int>> unused_by_class_;
  std::vector<InitiationRay> rays_;
  std::vector<Eigen::Vector3d> existing_;
};

}  // namespace mvtrack
