#pragma once
// One detection as every part of the tracker measures it: the camera that saw it, the tracked
// class, the measured pixel and its noise. Association, the EKF update, initiation and the
// triangulation refinement all take this one struct.

#include <Eigen/Core>

namespace mvtrack {

struct PixelObservation {
  int camera = 0;       // index into the tracker's camera list
  int class_index = 0;  // index into SceneConfig::TrackedClasses()
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;  // standard deviation of each pixel coordinate
  // The noise the association gates on (0: sigma_px). With tracking.confidence_widens_gate
  // false, sigma_px before a low confidence widened it: a real detector's low confidence makes
  // a box count less, not a box far from a track more likely to be its object (a widened gate
  // let a crowd's merged and partial boxes 100-300 px away into a person's track on CMC2).
  double gate_sigma_px = 0.0;
  double box_height_px = 0.0;  // the detection's box height (0: unknown)
  // The level of its configured sigma_px (PixelNoiseEstimator::Level) before the tracker
  // scaled sigma_px by the estimated noise.
  int noise_level = 0;

  double GateSigmaPx() const { return gate_sigma_px > 0.0 ? gate_sigma_px : sigma_px; }
};

}  // namespace mvtrack
