#pragma once
// The WILDTRACK dataset (Chavdarova et al., CVPR 2018) as an mvtrack trial, with the
// annotated boxes as detections (tracking alone, as the dataset's tracking benchmark).
//
// What it ships:
// - `calibrations/`: per camera an `intrinsic_zero/intr_<cam>.xml` (for the undistorted
//   frames the boxes refer to; `intrinsic_original/` for the raw video) and an
//   `extrinsic/extr_<cam>.xml` (rvec, tvec in centimetres), read as OpenCV pairs;
// - `annotations_positions/NNNNNNNN.json`: one file per annotated frame (every 5th frame of
//   the 10 fps video), a list of people {personID, positionID, views: [{viewNum, xmin,
//   ymin, xmax, ymax}]}, -1 where a person is not in a view. viewNum k is the k-th camera by
//   name (CVLab1..4, IDIAP1..3). The ground position: X = -300 + 2.5 (positionID mod 480),
//   Y = -900 + 2.5 (positionID div 480), centimetres, on the ground plane (z = 0).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/imported_trial.h"

namespace mvtrack {

struct WildtrackImportOptions {
  std::filesystem::path annotations_dir;   // annotations_positions/
  std::filesystem::path calibrations_dir;  // calibrations/
  std::string intrinsics_folder = "intrinsic_zero";  // under calibrations_dir
  std::string name = "wildtrack";          // the rig's scene name
  int frame_step = 5;        // video frames between annotation files (file number / step = frame)
  double fps = 2.0;          // annotation rate: 10 fps video, every 5th frame
  int max_frames = 0;        // > 0: only the first this many annotation files
  int image_width_px = 1920;  // WILDTRACK's cameras
  int image_height_px = 1080;
};

// One person of an annotation file.
struct WildtrackPerson {
  int person_id = 0;
  long position_id = 0;
  Eigen::Vector3d ground_position_m = Eigen::Vector3d::Zero();
  // Per view: the box (xmin, ymin, xmax, ymax) in pixels, or none when not visible.
  std::vector<std::optional<Eigen::Vector4d>> boxes;
};

// ParseError (file, line, key) for anything but the layout above: a missing key, a
// non-integer id, a negative positionID, a viewNum outside [0, num_views), a view twice, a box
// with min > max (only -1 ... -1 means "not visible").
std::vector<WildtrackPerson> ReadWildtrackAnnotation(const std::string& text, const std::string& source_name,
                                                     int num_views);

// Calibration, detections (class person, confidence 1) and ground truth (object id =
// personID) as a trial with the `people` preset; the rig's landmark is the annotated ground
// area (-3..9 m x -9..27 m, the positionID grid).
ImportedTrial ImportWildtrackTrial(const WildtrackImportOptions& options);

}  // namespace mvtrack
