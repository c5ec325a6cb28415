#pragma once
// Clicked image positions of landmarks, per camera: the TSD `*.imageannotations.yaml`
// (conventions.md §7): camera → group (table, counter, origin) → point (ul, ur, lr, ll) → [u, v] or null.
// A moving camera (cameras[].moving) is clicked in single video frames: camera → frame number
// → group → point → [u, v] (every key under such a camera is a whole number; mvtrack's own
// extension, the TSD has no moving camera).

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mvtrack {

struct PointAnnotation {
  std::string group;   // landmark group, e.g. "table"
  std::string point;   // point within the group, e.g. "ul"
  std::optional<Eigen::Vector2d> pixel;  // nullopt: not visible / not annotated
  int line = 0;        // 1-based line in the source file, 0 when not from a file
  int frame = -1;      // video frame of a moving camera's click; -1: a stationary camera's (any frame)
};

struct CameraAnnotations {
  std::string camera;
  std::vector<PointAnnotation> points;  // file order
  int NumAnnotated() const;
};

struct ImageAnnotations {
  std::vector<CameraAnnotations> cameras;  // file order
  std::string source;  // the file it was read from (for error messages), empty when built in memory
  const CameraAnnotations* Find(const std::string& camera) const;
  CameraAnnotations* Find(const std::string& camera);
};

// Throws ParseError for wrong nesting, non-numeric or non-finite pixels, a pixel that is not
// a pair, a camera mixing frame numbers and groups, a duplicate point, or an empty file. Range checks against the image are the caller's (calibration).
ImageAnnotations ReadImageAnnotations(std::istream& in, const std::string& source_name);
ImageAnnotations ReadImageAnnotations(const std::filesystem::path& path);
void WriteImageAnnotations(std::ostream& out, const ImageAnnotations& annotations);
void WriteImageAnnotations(const std::filesystem::path& path, const ImageAnnotations& annotations);

}  // namespace mvtrack
