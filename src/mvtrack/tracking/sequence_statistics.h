#pragma once
// What the sequence itself says about its cameras, detector and objects, measured while
// tracking on the established tracks (measured by two cameras for ending.min_measured_s, so
// no longer their birth's guess): per camera, how often it detects an object it has in its
// image (detection probability, occlusions included) and how many of its detections updated no
// track (clutter: false positives, objects no track stands for, new tracks' first boxes); the
// scatter of box heights about the heights the tracks predict (with
// measurement.box_height_log_sigma); and how fast the tracks move. Each comes with how sure
// it is: an interval or the count it rests on. `mvtrack track` prints them beside the
// configured values they correspond to; with hypotheses.from_sequence the detection
// probability and clutter also score the histories (ScoreWithEstimates), the rest is not fed back.
//
// Small and fixed in size (counters and histograms): the beam search copies whole trackers.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/beam_search.h"
#include "mvtrack/tracking/deleter.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/tracking/track.h"

namespace mvtrack {

// A quantity's histogram over [min, max) in kBins bins (values beyond the ends go to them).
class Histogram {
 public:
  static constexpr int kBins = 256;
  Histogram(double min, double max) : min_(min), max_(max) {}
  void Add(double value);
  int64_t count() const { return count_; }
  // The q-quantile (0 <= q <= 1), to the bin's middle; 0 without values.
  double Quantile(double q) const;

 private:
  double min_, max_;
  int64_t count_ = 0;
  std::array<int64_t, kBins> bins_{};
};

struct CameraEstimates {
  std::string camera;
  int64_t track_frames_in_view = 0;  // established track x frame in its image, camera working
  int64_t track_frames_measured = 0;
  double detection_probability = 0.0;         // measured / in view (0 when none in view)
  double detection_probability_low = 0.0;     // Wilson 95 % interval
  double detection_probability_high = 0.0;
  int64_t working_frames = 0;                 // frames with any detection of this camera
                                              // (the clutter's denominator)
  int64_t unexplained_detections = 0;         // detections that updated no track
  double unexplained_per_frame = 0.0;         // ... per working frame
  double unexplained_per_frame_sigma = 0.0;   // its standard error (Poisson counts)
};

struct SequenceEstimates {
  std::vector<CameraEstimates> cameras;
  // log(box height / predicted height) of established tracks' whole boxes: the median, a
  // robust sigma (the interquartile range / 1.349, a Gaussian's sigma) and the boxes they rest on.
  int64_t box_heights = 0;
  double box_height_log_median = 0.0;
  double box_height_log_sigma = 0.0;
  // Established tracks' speeds in frames their motion model says they move (rest_move: the
  // moving model the likelier; constant_velocity: every frame; random_walk has no velocity).
  int64_t moving_track_frames = 0;
  double speed_median_m_per_s = 0.0;
  double speed_p95_m_per_s = 0.0;
};

class SequenceStatistics {
 public:
  // `velocity_modelled`: the motion model has a velocity (not random_walk).
  SequenceStatistics(int num_cameras, bool velocity_modelled, double fps);

  // After frame `frame`'s updates: `working_cameras` (CameraBit of each camera with a detection
  // in the frame), the frame's observations and which of them updated a track, the tracks (those
  // `deleter` calls established count). A camera counts as working for the detection
  // probability where it detected anything within the last second: a frame without boxes amid
  // others is the detector's miss, a longer silence the camera's (a blackout, dropped frames).
  void AddFrame(int frame, std::span<const Camera> cameras, uint64_t working_cameras,
                const std::vector<PixelObservation>& observations, const std::vector<char>& used,
                const std::vector<Track>& tracks, const Deleter& deleter);
  // An established track's update by a whole box of `box_height_px` where it predicted
  // `predicted_height_px` (both > 0).
  void AddBoxHeight(double box_height_px, double predicted_height_px);

  // `camera_names` parallel to the cameras.
  SequenceEstimates Estimates(const std::vector<std::string>& camera_names) const;

 private:
  struct PerCamera {
    int64_t in_view = 0, measured = 0, working_frames = 0, unexplained = 0;
    int last_working_frame = -1;
  };
  std::vector<PerCamera> cameras_;
  bool velocity_modelled_;
  int working_window_frames_;
  Histogram box_height_log_{-1.0, 1.0};
  Histogram speed_m_per_s_{0.0, 5.0};
};

// The estimates as lines for people, each beside the configured value it corresponds to
// (hypotheses.detection_probability, hypotheses.clutter_per_image,
// measurement.box_height_log_sigma; 0: box heights not compared). Nothing for what no
// established track measured.
std::vector<std::string> FormatEstimates(const SequenceEstimates& e, double configured_detection_probability,
                                         double configured_clutter_per_image, double configured_box_height_log_sigma);

// Sets options->detection_probability to the share of established track-frames in view that
// their cameras measured (all cameras pooled) and options->clutter_per_image to the boxes no
// track took per working camera frame, divided among `num_classes` classes, where the
// estimates rest on at least 100 track-frames in view; clamps both into the options' valid
// ranges. Returns whether it set them.
bool ScoreWithEstimates(const SequenceEstimates& e, int num_classes, HypothesesOptions* options);

// Wilson's 95 % interval of a proportion of `successes` in `trials` (> 0).
void WilsonInterval(int64_t successes, int64_t trials, double* low, double* high);

}  // namespace mvtrack
