#pragma once
// One detection as every part of the tracker measures it: the camera that saw it, the tracked
// class, the measured pixel and its noise. Association, the EKF update, initiation and the
// triangulation refinement all take this one struct.

#include <Eigen/Core>

namespace mvtrack {

// A box edge this close to the image's is the image's, not the object's (detectors and
// annotation tools clip boxes there) [px].
inline constexpr double kImageBorderPx = 2.0;

struct PixelObservation {
  int camera = 0;       // index into the tracker's camera list
  int class_index = 0;  // index into SceneConfig::TrackedClasses()
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;  // standard deviation of each pixel coordinate
  // The noise the association gates on (0: sigma_px). With
  // tracking.measurement.confidence_widens_gate false, sigma_px before a low confidence widened
  // it: a real detector's low confidence makes a box count less, not a box far from a track
  // more likely to be its object (a widened gate lets a crowd's merged and partial boxes,
  // hundreds of pixels away, into a person's track).
  double gate_sigma_px = 0.0;
  double box_height_px = 0.0;  // the detection's box height (0: unknown)
  // The box's top centre (measured_point centre only): what a box cut at the bottom by a
  // nearer object or the image edge still measures (tracking.measurement.cut_box_probability). Known
  // only when the top lies inside the image: a box the image's top edge cuts has lost it.
  Eigen::Vector2d top_px = Eigen::Vector2d::Zero();
  bool top_known = false;
  // The level of its configured sigma_px (PixelNoiseEstimator::Level) before the tracker
  // scaled sigma_px by the estimated noise.
  int noise_level = 0;

  double GateSigmaPx() const { return gate_sigma_px > 0.0 ? gate_sigma_px : sigma_px; }
};

}  // namespace mvtrack
