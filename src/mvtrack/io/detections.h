#pragma once
// 2D detections of one camera over a trial, and the TSD `*.yolodetections.yaml` format
// (conventions.md §7): a map from the frame index as a string ('0', '1', …) to a list of
// `[class, [x_centre, y_centre, w, h], conf]` in pixels. The reader streams (libyaml
// events): a 5,400-frame file of ~15 MB reads at well over 30 MB/s on one core.

#include <algorithm>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace mvtrack {

struct Detection {
  int class_id = 0;  // index into CameraDetections::class_names
  double x_centre_px = 0.0;
  double y_centre_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
  double confidence = 0.0;  // in [0, 1]
};

// Intersection over union of two centre-size boxes: any type with x_centre_px, y_centre_px,
// width_px and height_px (Detection, the detector's YoloBox), computed in that type's scalar.
template <typename Box>
auto CentreBoxIou(const Box& a, const Box& b) {
  using T = decltype(a.width_px);
  const T ix = std::min(a.x_centre_px + a.width_px / 2, b.x_centre_px + b.width_px / 2) -
               std::max(a.x_centre_px - a.width_px / 2, b.x_centre_px - b.width_px / 2);
  const T iy = std::min(a.y_centre_px + a.height_px / 2, b.y_centre_px + b.height_px / 2) -
               std::max(a.y_centre_px - a.height_px / 2, b.y_centre_px - b.height_px / 2);
  if (ix <= T(0) || iy <= T(0)) return T(0);
  const T inter = ix * iy;
  const T uni = a.width_px * a.height_px + b.width_px * b.height_px - inter;
  return uni > T(0) ? inter / uni : T(0);
}

struct CameraDetections {
  // Class names in order of first appearance; Detection::class_id indexes this.
  std::vector<std::string> class_names;
  // frames[f]: the detections of frame f (empty when the file has no entry for f).
  std::vector<std::vector<Detection>> frames;

  // Index of `name`, appended to class_names when new.
  int InternClass(const std::string& name);
  // Index of `name`, or -1.
  int FindClass(const std::string& name) const;
  size_t NumDetections() const;
};

// Throws ParseError (file, line, what was expected) on malformed input: wrong nesting,
// a string where a number belongs, NaN or infinite values, a confidence outside [0, 1],
// a negative width/height or frame index, duplicate frame keys, a truncated file. Keys may
// come in any order (PyYAML sorts them as strings); a frame's value must be a list (`[]` for
// none), so a file cut after a key is an error. A quoted number is a string, not a number.
// Frames below the highest index that the file does not list read as empty, with a warning
// (conventions.md §7).
CameraDetections ReadTsdDetections(std::istream& in, const std::string& source_name);
CameraDetections ReadTsdDetections(const std::filesystem::path& path);

// Writes every frame (also empty ones, as `[]`) so frame counts survive a round trip, one
// flow list per detection: `- [plate, [612.5, 300.25, 80, 40], 0.91]`.
// Numbers keep enough digits to read back the same double for pixels (1e-6 px).
// Throws DataError naming the frame and the detection's place in it when a box or confidence
// is NaN or infinite; the detection writers (TSD YAML, MOT) call it before writing anything.
void CheckFiniteDetections(const CameraDetections& detections);

void WriteTsdDetections(std::ostream& out, const CameraDetections& detections);
void WriteTsdDetections(const std::filesystem::path& path, const CameraDetections& detections);

}  // namespace mvtrack
