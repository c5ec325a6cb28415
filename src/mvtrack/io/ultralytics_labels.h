#pragma once
// Import of ultralytics `predict --save-txt --save-conf` label folders (conventions.md §8, issue 6):
// one text file per frame that has detections, named `<stem>_<n>.txt` (video sources) or
// `<n>.txt`, each line `cls cx cy w h conf` with cx, cy, w, h normalised to the image size.
// The frame index is the trailing number of the file name minus `first_frame_number`
// (ultralytics numbers video frames from 1). Frames without a file have no detections.
//
// Class names come from a names file: one name per line (line i = class i), or a YAML file
// with `names:` as a list or as a map {index: name} (ultralytics' data.yaml).

#include <filesystem>
#include <string>
#include <vector>

#include "mvtrack/io/detections.h"

namespace mvtrack {

// Reads a names file (format chosen by the extension: .yaml/.yml → YAML `names:`, anything
// else → one name per line; blank lines at the end are ignored). Throws ParseError for an
// empty list, a blank or duplicate name, a YAML map whose keys are not 0..N-1.
std::vector<std::string> ReadClassNames(const std::filesystem::path& path);
// One name per line, the counterpart of the line format above.
void WriteClassNames(const std::filesystem::path& path, const std::vector<std::string>& names);

struct UltralyticsImportOptions {
  std::vector<std::string> class_names;  // index = `cls` column; required
  int image_width_px = 0;                // required, > 0
  int image_height_px = 0;               // required, > 0
  // Only files whose name minus the trailing number is this (e.g. "video.front.data_");
  // empty: the folder must hold files of a single stem.
  std::string stem;
  int first_frame_number = 1;  // trailing number of the first frame's file
  int min_num_frames = 0;      // frames to allocate at least (e.g. the video length)
};

// Throws FileError when the folder does not exist or holds no label file of the stem;
// ParseError (file, line, column) for a line without exactly 6 fields, a non-numeric or
// non-finite value, a class index outside the names, a negative size, a confidence outside
// [0, 1], a normalised centre outside [-0.5, 1.5] (a sign of pixel units or the wrong format),
// or a frame number below first_frame_number; DataError when several stems are present and
// none was chosen; OptionError for missing names or image size.
CameraDetections ReadUltralyticsLabels(const std::filesystem::path& folder, const UltralyticsImportOptions& options);

}  // namespace mvtrack
