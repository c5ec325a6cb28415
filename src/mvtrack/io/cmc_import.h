#pragma once
// The CMC multi-view people dataset (Ong et al., TPAMI 2022) as an mvtrack trial.
//
// What it ships:
// - per camera a folder `Cam_<k>` of per-frame detection files `NNNNNN.csv` (1-based frame
//   number N), rows `frame,coco_class,ymin,xmin,ymax,xmax,score` with coordinates normalised
//   to [0, 1] (pixel x = xmin · width, y = ymin · height), the frame column equal to N;
// - the cameras as 3x4 projection matrices (world metres → pixels), named `cam<k>`;
// - ground truth `GT_J_*_WORLD_CENTROID.txt`: MOT 3D rows `frame id -1 -1 -1 -1 -1 x y z
//   hx hy hz` (metres, 1-based frames; the centroid of a person and an ellipsoid's extents).
// Folder `Cam_<k>` holds the detections of camera `cam<k>`.

#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>

#include "mvtrack/io/detections.h"
#include "mvtrack/io/imported_trial.h"

namespace mvtrack {

struct CmcImportOptions {
  std::filesystem::path detections_dir;       // holds Cam_1 .. Cam_4 (e.g. .../CMC1)
  std::filesystem::path projection_matrices;  // camera_matrices_P_3x4.txt
  std::filesystem::path truth;                // GT_J_*_WORLD_CENTROID.txt; empty: no truth
  std::string name = "cmc";                   // the rig's scene name
  // COCO class ids kept, with the class name they get (1 = person; 62 = chair also occurs).
  std::map<int, std::string> classes = {{1, "person"}};
  double min_score = 0.3;     // detections below are dropped (the CMC authors keep >= 0.3)
  int image_width_px = 1920;  // CMC's cameras
  int image_height_px = 1024;
  double fps = 4.0;           // CMC's frame rate
};

// One per-frame CSV: the detections of the kept classes, pixels. ParseError (file, line,
// column) for a wrong field count, a non-number, a frame column other than `frame_number`, a
// coordinate outside [0, 1], min > max, a score outside [0, 1].
std::vector<Detection> ReadCmcDetectionFile(std::istream& in, const std::string& source_name, long frame_number,
                                            const CmcImportOptions& options,
                                            const std::vector<std::string>& class_names);

// A camera folder of NNNNNN.csv files (other files are ignored; FileError when there is none).
CameraDetections ReadCmcCameraFolder(const std::filesystem::path& folder, const CmcImportOptions& options);

// Everything above as a trial with the `people` preset; the rig's landmarks are the CMC room
// floor (7.67 x 3.41 m) and the floor area the authors restrict measurements to.
ImportedTrial ImportCmcTrial(const CmcImportOptions& options);

}  // namespace mvtrack
