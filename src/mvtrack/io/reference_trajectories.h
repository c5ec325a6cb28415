#pragma once
// Reference trajectories from another system, to compare mvtrack's output with
// (`mvtrack compare`): one position series per body on the reference's own clock, NaN where
// the reference has no data (a dropout), in the world frame in metres.
//
// Formats, chosen by the content:
// - OptiTrack Motive CSV export (first line starts with "Format Version"): the key/value
//   header line (Format Version, Take Name, Capture/Export Frame Rate, Capture Start Time,
//   Total Exported Frames, Rotation Type, Length Units, Coordinate Space), an optional blank
//   line, then the header rows `Type`, `Name`, `ID`, optional `Parent` and `ActiveID`, the
//   property row (`Rotation` / `Position` / `Mean Marker Error` …) and the axis row
//   `Frame,Time (Seconds),X,Y,Z,W,…`; then one row per frame with empty cells for dropouts.
//   Each rigid body's Position X, Y, Z become a body (markers too with `marker_bodies`);
//   rotations and quality columns are skipped. Read and checked on real exports of Format
//   Version 1.23 (Motive 2.x) and 1.27 (Motive 3.x, with the ActiveID row): tests/data/motive/.
//   Motive's frame is Y-up; `world_axes` maps it to the (Z-up) world.
// - mvtrack's own trajectories (`*.3dtrajetories.yaml`, or a CSV whose header starts with
//   `tracklet_id`): every tracklet is a body named "<class>#<id>", t_s = frame / fps.
// - A plain CSV with a header naming `time_s` or `frame`, `x`, `y`, `z` (or `x_m`, `y_m`,
//   `z_m`) and optionally `object` (or `name`): one row per object per sample, world frame,
//   metres; empty x, y, z cells are dropouts. Without `time_s`, t_s = frame / fps.
//
// Malformed files (missing header lines, non-numeric cells, unknown length units, a body
// without a single frame, time going backwards) throw ParseError "file:line: column N: what".

#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mvtrack {

// How reference coordinates become world coordinates (part of the `compare:` section).
struct ReferenceFrameOptions {
  // World x, y, z as signed reference axes: Motive is Y-up, so x, -z, y puts its floor plane
  // into the world's x-y plane with z up (a proper rotation).
  std::vector<std::string> world_axes = {"x", "-z", "y"};
  // Position of the reference's origin in the world frame, added after the axis mapping.
  std::vector<double> origin_in_world_m = {0.0, 0.0, 0.0};
  // Also read Motive `Marker` columns (single markers, e.g. unlabeled ones) as bodies.
  bool marker_bodies = false;

  template <typename V>
  void VisitFields(V& v) {
    v("world_axes", world_axes, "world x, y, z as signed reference axes (Motive is Y-up: x, -z, y)");
    v("origin_in_world_m", origin_in_world_m, "reference origin in the world frame, added after the axis mapping [m]");
    v("marker_bodies", marker_bodies, "also read Motive Marker columns as bodies (rigid bodies only when false)");
  }
  // Throws OptionError unless world_axes is a signed permutation of x, y, z with determinant +1
  // and the origin has three finite numbers.
  void Check() const;
  // world = R * reference + origin.
  Eigen::Matrix3d WorldFromReferenceRotation() const;
};

struct ReferenceBody {
  std::string name;  // Motive asset name, tracklet "<class>#<id>", plain CSV object
  std::string type;  // "Rigid Body", "Marker", "tracklet", "object"
  std::string id;    // Motive's ID cell, the tracklet id, or empty
  std::vector<double> t_s;                        // reference clock, strictly increasing
  std::vector<Eigen::Vector3d> position_in_world;  // metres; NaN where the reference has no data
  // Samples with data.
  int NumValid() const;
};

struct ReferenceTrajectories {
  std::string source;        // file name, for messages
  std::string format;        // "motive", "mvtrack", "csv"
  std::map<std::string, std::string> header;  // Motive's key/value header line
  double rate_hz = 0.0;      // export frame rate (0 when the file does not say)
  std::vector<ReferenceBody> bodies;
  const ReferenceBody* Find(const std::string& name) const;
};

// Motive's length unit name ("Meters", "Centimeters", "Millimeters", any case) in metres per
// unit; 0 for a name it does not know.
double MotiveLengthUnitMetres(const std::string& unit);

ReferenceTrajectories ReadMotiveCsv(std::istream& in, const std::string& source_name,
                                    const ReferenceFrameOptions& frame);
ReferenceTrajectories ReadPlainReferenceCsv(std::istream& in, const std::string& source_name, double fps);
// Reads any of the formats above (by content; `.yaml`/`.yml` are mvtrack trajectories).
// `fps` converts frames to seconds where a file has frames only.
ReferenceTrajectories ReadReferenceTrajectories(const std::filesystem::path& path, const ReferenceFrameOptions& frame,
                                                double fps);

// What WriteMotiveCsv writes: one rigid body per entry, positions in the world frame.
struct MotiveTake {
  std::string take_name = "take";
  double rate_hz = 120.0;
  std::string capture_start_time = "2026-01-01 12.00.00.000 PM";
  std::string length_units = "Millimeters";  // Meters, Centimeters or Millimeters
  std::vector<ReferenceBody> bodies;  // all with the same t_s (the take's frames)
};

// Writes a Motive Format Version 1.23 rigid-body export (quaternion rotation, identity: the
// simulator knows no orientation), mapping world positions back through `frame`; NaN
// positions become empty cells. ReadMotiveCsv of the output gives the bodies back (to the
// written precision, 6 decimals of the unit).
void WriteMotiveCsv(std::ostream& out, const MotiveTake& take, const ReferenceFrameOptions& frame);
void WriteMotiveCsv(const std::filesystem::path& path, const MotiveTake& take, const ReferenceFrameOptions& frame);

}  // namespace mvtrack
