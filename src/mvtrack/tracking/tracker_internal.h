#pragma once
// The tracker of one history: its components and its tracks (tracker.cc). Not part of the
// module's interface: use tracker.h. The beam search (beam_search.h) copies whole trackers.

#include <cstdint>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/acceleration_noise_estimator.h"
#include "mvtrack/tracking/associator.h"
#include "mvtrack/tracking/beam_search.h"
#include "mvtrack/tracking/deleter.h"
#include "mvtrack/tracking/duplicate_merger.h"
#include "mvtrack/tracking/initiator.h"
#include "mvtrack/tracking/measurement_model.h"
#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/persistent_error.h"
#include "mvtrack/tracking/sequence_statistics.h"
#include "mvtrack/tracking/track.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/tracking/tracker_options.h"
#include "mvtrack/tracking/tracking_volume.h"

namespace mvtrack::tracker_internal {

class Tracker : public TrackUpdater {
 public:
  // `volume_cameras`: those the default tracking volume is derived from (the stationary ones);
  // `moving_cameras`: the bits (CameraBit) of the cameras that move.
  Tracker(const std::vector<Camera>& cameras, const SceneConfig& scene, const TrackerOptions& options,
          const std::vector<Camera>& volume_cameras, uint64_t moving_cameras = 0);

  // One frame: `observations` are the frame's (DetectionSource::Frame); their sigma_px is
  // scaled in place by the estimated noise. With hypotheses the frame's association number
  // `branch_run` takes its second-best assignment instead of the best.
  void ProcessFrame(int frame, std::vector<PixelObservation>* observations, int branch_run = -1);
  // With hypotheses: the frame's cost and, per association, how much more its second best
  // costs (+infinity: none).
  double frame_cost() const { return choices_.cost; }
  const std::vector<double>& run_gaps() const { return choices_.run_gaps; }
  // The tracks alive now (not ended), in order of birth: their ids and moment-matched states.
  void LiveStates(std::vector<int>* ids, std::vector<Gaussian6>* states) const;
  const MeasurementModel& measurement() const { return measurement_; }
  void FinishAll();
  TrackerResult TakeResult();
  // What the sequence showed so far on the established tracks (sequence_statistics.h).
  SequenceEstimates Estimates() const;
  // After FinishAll: the horizontal acceleration density its finished tracks show, one EM
  // step from the density they were filtered with (acceleration_noise_estimator.h). Only for the
  // constant_velocity model (checked).
  AccelerationNoiseEstimate EstimateAccelerationNoise() const;

  // TrackUpdater: one detection's update of a track, with its bookkeeping and end rule.
  void Update(const Camera& camera, const PixelInnovation& linearised, const PixelObservation& o, bool whole_box,
              Track* track) override;

 private:
  void RecordStep(int frame, Track* t);
  void StartTracks(int frame, const std::vector<NewTrackSeed>& seeds);
  void FinishEnded();
  void Finish(Track&& track);
  static void MeasuringCameras(const ChunkedVector<FilterStep>& steps, std::vector<uint64_t>* measured_by);

  const std::vector<Camera>& cameras_;
  TrackerOptions options_;
  std::vector<ClassConfig> classes_;
  MotionModels motion_;
  MeasurementModel measurement_;
  TrackingVolume volume_;
  Associator associator_;
  Initiator initiator_;
  DuplicateMerger duplicates_;
  Deleter deleter_;
  HistoryScorer scorer_;
  SequenceStatistics statistics_;
  PersistentErrorEstimator persistent_;
  std::vector<Track> alive_;  // in order of birth
  std::vector<Track> finished_;
  int next_id_ = 0;
  int tracks_started_ = 0;
  int64_t detections_used_ = 0;
  int64_t box_heights_used_ = 0;
  FrameChoices choices_;
  // The frame's observations that updated or started a track; its new tracks' seeds.
  std::vector<char> used_;
  std::vector<NewTrackSeed> seeds_;
};

}  // namespace mvtrack::tracker_internal
