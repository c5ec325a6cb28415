#pragma once
// The annotated landmark pixels of a trial matched to the scene's world points, validated.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct LandmarkObservation {
  int group_index = -1;  // index in SceneConfig::landmarks
  bool movable = false;
  std::string group;
  std::string point;
  int line = 0;
  Eigen::Vector3d nominal_point_in_world = Eigen::Vector3d::Zero();  // before the group offset
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

struct CameraObservations {
  int camera_index = -1;  // index in SceneConfig::cameras
  std::string camera;
  std::vector<LandmarkObservation> points;
};

// One entry per annotated camera, in scene camera order. Throws DataError naming the camera,
// group, point (and file line) for a camera, group or point the scene does not know and for a
// non-finite pixel. A pixel outside the camera's image is dropped with a warning appended to
// `warnings` (a click cannot lie outside the image: u, v swapped or wrong resolution).
std::vector<CameraObservations> CollectObservations(const SceneConfig& scene,
                                                    const ImageAnnotations& annotations,
                                                    std::vector<std::string>* warnings);

// Why these points cannot determine a camera pose ("3 points, need at least 4", "points are
// collinear"), or an empty string when they can.
std::string DegeneracyReason(const std::vector<LandmarkObservation>& points, const CalibrationOptions& options);

}  // namespace mvtrack
