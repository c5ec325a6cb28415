#pragma once
// The associator component: which of a frame's detections update which tracks, over all
// cameras. Modes (`tracking.association.mode`):
//   per_camera   camera by camera and class by class, the camera's detections and the
//                predicted tracks are matched by a gated global assignment (hypothesiser.h,
//                assignment.h), each match updating its track at once, so the next camera
//                sees the updated track;
//   multi_view   first, per class, the frame's detections are clustered across cameras into
//                3D points and matched to the tracks in 3D (multi_view_association.h: a crowd
//                resolved where people stand apart); what that leaves goes per camera;
//   nearest_ray  the paper's rule: each detection to the track nearest its ray.
// With hypotheses (beam_search.h) each per-camera assignment also reports its cost and its
// second best, and one of them may be told to take the second best.

#include <cstdint>
#include <span>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/assignment.h"
#include "mvtrack/tracking/initiator.h"
#include "mvtrack/tracking/measurement_model.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/tracking/track.h"
#include "mvtrack/tracking/tracking_volume.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

enum class AssociationMode { kPerCamera, kMultiView, kNearestRay };
inline constexpr EnumName<AssociationMode> kAssociationModeNames[] = {{AssociationMode::kPerCamera, "per_camera"},
                                                                      {AssociationMode::kMultiView, "multi_view"},
                                                                      {AssociationMode::kNearestRay, "nearest_ray"}};
constexpr std::span<const EnumName<AssociationMode>> EnumNames(AssociationMode) { return kAssociationModeNames; }

// `tracking: association:`.
struct AssociationOptions {
  AssociationMode mode = AssociationMode::kPerCamera;
  // Chi-square gates at 99.9 %: 2 dof on a pixel innovation, 3 dof on a 3D distance.
  double gate_chi2 = 13.8;
  double multi_view_gate_chi2 = 16.3;
  // nearest_ray: a detection's ray must pass this close to a track (the paper's 10 cm).
  double nearest_ray_distance_m = 0.1;

  template <typename V>
  void VisitFields(V& v) {
    v("mode", mode, "per_camera (each camera's detections matched in its image), multi_view (first clustered across cameras and matched in 3D, then per camera: crowds) or nearest_ray (the paper's greedy rule)");
    v("gate_chi2", gate_chi2, "chi-square gate on the pixel innovation (2 dof; 13.8 = 99.9 %)");
    v("multi_view_gate_chi2", multi_view_gate_chi2, "multi_view: chi-square gate on the 3D track-cluster distance (3 dof; 16.3 = 99.9 %)");
    v("nearest_ray_distance_m", nearest_ray_distance_m, "nearest_ray: largest distance of a track from a detection's ray [m]");
  }
  // Throws OptionError for values out of range.
  void Check() const;
};

// What the associator calls for each detection it gives a track: the tracker's update of the
// track by it (`whole_box`: not read as a box cut at the bottom).
class TrackUpdater {
 public:
  virtual ~TrackUpdater() = default;
  virtual void Update(const Camera& camera, const PixelInnovation& linearised, const PixelObservation& o,
                      bool whole_box, Track* track) = 0;
};

// With hypotheses: the frame's association choices. In: whether they are wanted, which run
// (per-camera association, in the order cameras and classes are visited) takes its second
// best, the clutter density. Out: the cost of what was chosen (AssociationChoice::cost plus
// each pair's clutter term, summed over runs) and per run how much more its second best costs
// (+infinity: none).
struct FrameChoices {
  bool wanted = false;
  int branch_run = -1;
  double clutter_per_image = 1.0;
  double cost = 0.0;
  std::vector<double> run_gaps;

  void Begin(int branch) {
    branch_run = branch;
    cost = 0.0;
    run_gaps.clear();
  }
};

// What the associator reads of the rest of the tracker in a frame.
struct AssociationContext {
  const std::vector<Camera>& cameras;
  const MeasurementModel& measurement;
  const InitiationOptions& initiation;  // multi_view: the initiation's rule for rays that meet
  const TrackingVolume& volume;
};

class Associator {
 public:
  explicit Associator(const AssociationOptions& options) : options_(options) {}

  const AssociationOptions& options() const { return options_; }
  // Throws OptionError when the mode cannot serve a rig of this many cameras (multi_view keeps
  // a bit per camera: at most 64).
  void CheckRig(int num_cameras) const;

  // Associates the frame's observations `obs` (sorted by camera, class) with `tracks`, calling
  // `updater` for each match and marking `used` (sized to obs) for each detection that updated
  // a track.
  void Associate(const AssociationContext& context, const std::vector<PixelObservation>& obs,
                 std::vector<Track>* tracks, TrackUpdater* updater, std::vector<char>* used, FrameChoices* choices);

  int64_t cut_boxes_used() const { return cut_boxes_used_; }

 private:
  void AssociateMultiView(const AssociationContext& context, const std::vector<PixelObservation>& obs,
                          std::vector<Track>* tracks, TrackUpdater* updater, std::vector<char>* used);
  void AssociateNearestRay(const Camera& camera, const std::vector<PixelObservation>& obs, size_t begin, size_t end,
                           std::vector<Track>* tracks, TrackUpdater* updater, std::vector<char>* used);

  AssociationOptions options_;
  int64_t cut_boxes_used_ = 0;
  // Per-frame buffers, kept so the frame loop does not allocate once they have grown.
  std::vector<int> members_;
  std::vector<LinearisedTrack> linearised_;
  std::vector<int> match_;
  std::vector<bool> cut_;
  std::vector<double> depth_m_;
  AssociationScratch scratch_;
  AssociationChoice choice_;
  std::vector<Ray> rays_;
  std::vector<int> ray_obs_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Gaussian3> track_positions_;
  std::vector<std::vector<int>> by_class_;
  std::vector<PixelObservation> run_obs_;  // multi_view: a camera's detections the clusters left
  std::vector<int> run_index_;
};

}  // namespace mvtrack
