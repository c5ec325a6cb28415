#pragma once
// MOTChallenge text files (conventions.md §8).
//
// 2D detections, one file per camera, one line per detection:
//   frame,id,bb_left,bb_top,bb_width,bb_height,conf,x,y,z
// frames 1-based (MOT frame f is CameraDetections frame f-1), boxes by their top-left corner
// in pixels (CameraDetections holds the centre), -1 for unused fields.
//
// Classes: MOTChallenge has none. Our choice, fixed here:
// - reading: either one class name for the whole file (`class_name`: the `id` column is
//   ignored, as in MOT det.txt files where it is -1), or a names list (`class_names`): the
//   `id` column is then the 0-based index into that list (as YOLO class indices are);
// - writing: the `id` column is always the 0-based class index into
//   CameraDetections::class_names, so a file written here reads back with the same names
//   list. The CLI writes that list beside the output as `<stem>.names`.
//
// 3D trajectories (MOT 3D convention, world coordinates in metres):
//   frame,id,-1,-1,-1,-1,conf,x,y,z
// frame 1-based, id = Tracklet::id + 1 (MOT ids are positive), conf = 1 for a point that a
// camera measured and 0.5 for one the filter only predicted (num_cameras == 0).
//
// Reading (both kinds): fields separated by commas or, per line, by whitespace (MOT's own
// det.txt/gt.txt files come either way); a confidence of -1 is MOT's "not given" and reads
// as 1. 3D files may carry more columns after z (CMC's GT_J_*/EST_J_* files add an
// ellipsoid's half-extents): those are ignored.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/detections.h"
#include "mvtrack/io/trajectories.h"

namespace mvtrack {

struct MotReadOptions {
  // Exactly one of these must be set.
  std::string class_name;                // every detection gets this class
  std::vector<std::string> class_names;  // `id` column = index into this list
  // Frames to allocate at least (e.g. the video length); the file's largest frame otherwise.
  int min_num_frames = 0;
};

// Throws ParseError (file, line, column) for: fewer than 7 or more than 10 fields, a
// non-numeric or non-finite field, frame < 1, a non-integer frame or id, negative
// width/height, confidence outside [0, 1], an id outside the names list. Throws OptionError
// when neither or both of class_name / class_names are set. Lines may come in any frame
// order; within a frame, file order is kept. Empty lines and '#' comments are skipped.
CameraDetections ReadMotDetections(std::istream& in, const std::string& source_name,
                                   const MotReadOptions& options);
CameraDetections ReadMotDetections(const std::filesystem::path& path, const MotReadOptions& options);

// One line of a MOT 3D file: frame 1-based in the file, 0-based here; id as in the file.
struct Mot3dRow {
  int frame = 0;
  int id = 0;
  double confidence = 1.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // file units times metres_per_unit
};

struct Mot3dReadOptions {
  double metres_per_unit = 1.0;  // world unit of the file's x, y, z
};

// Throws ParseError (file, line, column) for fewer than 10 fields, a non-numeric or
// non-finite field, frame < 1, an id < 0 or a non-integer frame or id, a confidence outside
// [0, 1] other than -1.
std::vector<Mot3dRow> ReadMot3dRows(std::istream& in, const std::string& source_name,
                                    const Mot3dReadOptions& options);
std::vector<Mot3dRow> ReadMot3dRows(const std::filesystem::path& path, const Mot3dReadOptions& options);

// Rows as tracklets of one class: Tracklet::id = file id - 1 when every id is >= 1 (as
// WriteMot3dTrajectories writes them), else the file id; points sorted by frame, zero
// covariance (the file has none), num_cameras 1 for a confidence of 1 and 0 below (the
// writer's convention). DataError for an id twice in one frame.
std::vector<Tracklet> Mot3dRowsToTracklets(const std::vector<Mot3dRow>& rows, const std::string& class_name,
                                           const std::string& source_name);

// One line per detection in frame order; x,y,z = -1. Full double precision (round trip exact).
void WriteMotDetections(std::ostream& out, const CameraDetections& detections);
void WriteMotDetections(const std::filesystem::path& path, const CameraDetections& detections);

// MOT 3D lines for every point of every tracklet, sorted by frame then id.
void WriteMot3dTrajectories(std::ostream& out, const std::vector<Tracklet>& tracklets);
void WriteMot3dTrajectories(const std::filesystem::path& path, const std::vector<Tracklet>& tracklets);

}  // namespace mvtrack
