#pragma once
// The tracker's internals, shared by tracker.cc (the frame loop: prediction, association,
// updates, initiation) and tracker_lifecycle.cc (ending, merging, finishing and writing
// tracks). Not part of the module's interface: use tracker.h.

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/association.h"
#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/imm_filter.h"
#include "mvtrack/tracking/initiation.h"
#include "mvtrack/tracking/pixel_noise_estimator.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/tracking/rts_smoother.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/tracking/tracker_options.h"
#include "mvtrack/tracking/tracking_volume.h"
#include "mvtrack/util/chunked_vector.h"

namespace mvtrack::tracker_internal {

struct Track {
  int id = 0;
  int class_index = 0;
  int birth_frame = 0;
  int last_measurement_frame = 0;    // last frame any camera updated it
  int last_multi_camera_frame = 0;   // last frame two or more cameras did
  int num_measurements = 0;          // frames with at least one update
  int num_multi_camera_frames = 0;   // frames with updates from two or more cameras
  // >= 0 once the track has ended: the last frame of its good part (what is written).
  int keep_until_frame = -1;
  // The track of its class it has stayed within the duplicate distance of, and since when.
  int close_to_id = -1;
  int close_since_frame = 0;
  // The models' means before this frame's first update, and that update's camera: a frame
  // with one camera moves the track only across that camera's ray (HoldDepth).
  std::array<Vector6d, kMaxModels> mean_before_update;
  int first_update_camera = -1;
  uint64_t cameras_this_frame = 0;  // bit c: camera c updated the track in this frame
  ImmState state;
  // One per frame since birth. With hypotheses, small chunks: the hypotheses' copies of a
  // track share all but the chunk they write to (chunked_vector.h).
  ChunkedVector<FilterStep> steps;

  bool ended() const { return keep_until_frame >= 0; }
};

// Whole frames in a duration (at least one).
inline int FramesIn(double seconds, double fps) { return std::max(1, static_cast<int>(std::lround(seconds * fps))); }

class Tracker {
 public:
  Tracker(const std::vector<Camera>& cameras, const SceneConfig& scene, const TrackerOptions& options)
      : cameras_(cameras), options_(options), classes_(scene.TrackedClasses()),
        models_(MakeMotionModels(options, 1.0 / scene.fps)),
        volume_(options.paper_mode ? TrackingVolume() : TrackingVolume::FromOptions(options.volume, scene, cameras)),
        max_missed_frames_(FramesIn(options.max_missed_s, scene.fps)),
        max_single_camera_frames_(FramesIn(options.max_single_camera_s, scene.fps)),
        min_measured_frames_(FramesIn(options.min_measured_s, scene.fps)),
        relax_every_frames_(FramesIn(options.relax_every_s, scene.fps)),
        young_track_frames_(FramesIn(options.young_track_s, scene.fps)),
        merge_after_frames_(FramesIn(options.merge_after_s, scene.fps)),
        estimate_noise_(options.estimate_noise && !options.paper_mode),
        hypotheses_(options.hypotheses > 1 && !options.paper_mode), point_is_bottom_(options.measured_point == "bottom"),
        box_from_floor_(options.BoxFromFloor()), noise_(options.noise_estimate_samples) {
    for (const ClassConfig& c : classes_) prior_height_m_.push_back(point_is_bottom_ ? 0.0 : 0.5 * c.size_m.z());
  }

  // `observations` are the frame's (DetectionSource::Frame); their sigma_px is scaled in place
  // by the estimated noise (estimate_noise). With hypotheses (tracking.hypotheses > 1), the
  // per-camera association number `branch_run` of the frame (in the order cameras and classes
  // are visited) takes its second-best assignment instead of the best.
  void ProcessFrame(int frame, std::vector<PixelObservation>* observations, int branch_run = -1);
  // With hypotheses: the frame's association cost (AssociationChoice::cost, summed over its
  // per-camera associations) and, per association, how much more its second best costs
  // (+infinity: none).
  double frame_cost() const { return frame_cost_; }
  const std::vector<double>& run_gaps() const { return run_gaps_; }
  void FinishAll();
  TrackerResult TakeResult();
  // The tracks alive now (not ended), in order of birth: their ids and moment-matched states.
  void LiveStates(std::vector<int>* ids, std::vector<Gaussian6>* states) const;

 private:
  // Scales the observations' sigma_px (and gate sigma) by the estimated noise of their level.
  void ScaleNoise(std::vector<PixelObservation>* observations) const;
  void Predict(int frame);
  void Associate(const std::vector<PixelObservation>& obs, std::vector<char>* used);
  void AssociateMultiView(const std::vector<PixelObservation>& obs, std::vector<char>* used);
  // `whole_box`: o is a whole box (not one read as cut at the bottom), whose height may then
  // update the track (tracking.box_from_floor).
  void Update(const Camera& cam, const PixelInnovation& linearised, const PixelObservation& o, bool whole_box,
              Track* t);
  // The height of the upright object a track is, as its boxes are predicted [m]: its class's
  // size_m height, or with tracking.box_from_floor twice its centre's height.
  double BoxHeightM(int class_index, const Eigen::Vector3d& position) const {
    return box_from_floor_ ? std::max(0.0, 2.0 * position.z()) : classes_[class_index].size_m.z();
  }
  // The predicted box height of a track in `cam` [px] (0: none): its class's height projected
  // (PredictedBoxHeightPx), or with box_from_floor PredictFloorBoxHeight's.
  double PredictedHeightPx(const Camera& cam, int class_index, const Eigen::Vector3d& position) const;
  void HoldDepth(Track* t) const;
  void AddDetectionCosts();
  void AddExclusionCosts();
  void EndInvalidTracks(int frame);
  void Initiate(int frame, const std::vector<PixelObservation>& obs, const std::vector<char>& used);
  void MergeDuplicates(int frame);
  void EndLostTracks(int frame);
  void Finish(Track&& track);

  const std::vector<Camera>& cameras_;
  TrackerOptions options_;
  std::vector<ClassConfig> classes_;
  MotionModels models_;
  TrackingVolume volume_;
  int max_missed_frames_, max_single_camera_frames_, min_measured_frames_, relax_every_frames_, young_track_frames_,
      merge_after_frames_;
  bool estimate_noise_;
  bool hypotheses_;  // the frame's costs and alternatives are wanted
  // The options' measured_point and BoxFromFloor(), read once: the per-track, per-camera
  // predictions ask for them.
  bool point_is_bottom_;
  bool box_from_floor_;
  PixelNoiseEstimator noise_;
  std::vector<double> prior_height_m_;  // per class: the tracked point's usual height
  std::vector<Track> alive_;  // in order of birth
  std::vector<Track> finished_;
  int next_id_ = 0;
  TrackerReport report_;

  // Per-frame buffers, kept so the frame loop does not allocate once they have grown.
  std::vector<char> used_;
  std::vector<int> members_;
  std::vector<LinearisedTrack> linearised_;
  std::vector<int> match_;
  std::vector<bool> cut_;  // per member: its match read as a box cut at the bottom
  std::vector<double> depth_m_;  // per member: its depth in the camera
  AssociationScratch association_scratch_;
  std::vector<Ray> rays_;
  std::vector<int> ray_obs_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Eigen::Vector2d> floor_positions_;  // AddExclusionCosts: live tracks' x, y
  std::vector<int> floor_classes_;
  std::vector<std::vector<int>> unused_by_class_;
  std::vector<Gaussian3> track_positions_;
  std::vector<InitiationRay> initiation_rays_;
  std::vector<PixelObservation> run_obs_;  // multi-view: a camera's detections the clusters left
  std::vector<int> run_index_;
  std::vector<char> remove_;
  // Multi-hypothesis bookkeeping of the current frame (ProcessFrame).
  AssociationChoice choice_;
  int branch_run_ = -1;
  double frame_cost_ = 0.0;
  std::vector<double> run_gaps_;
};

// tracking.hypotheses > 1 (tracker_hypotheses.cc): a beam of the `hypotheses` likeliest
// histories of assignments, each a whole tracker, over the source's frames. `counts` and
// `progress` as for the single tracker. Returns the likeliest, fed every frame.
struct HypothesesResult {
  std::unique_ptr<Tracker> tracker;
  int64_t branches = 0;     // children that took a second best
  int64_t merged = 0;       // children dropped as the same as a likelier kept history
  double cost = 0.0;        // the chosen history's (twice its negative log-likelihood ratio)
  double greedy_cost = 0.0; // that of every camera's best assignment (hypotheses = 1)
};
HypothesesResult TrackWithHypotheses(const std::vector<Camera>& cameras, const DetectionSource& source,
                                     const SceneConfig& scene, const TrackerOptions& options, DetectionCounts* counts,
                                     ProgressReporter* progress);

}  // namespace mvtrack::tracker_internal
