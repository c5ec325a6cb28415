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
};

}  // namespace mvtrack
