#pragma once
// Solved camera poses of a trial: the TSD `*.cameraposes.yaml` (conventions.md §7): camera →
// {x, y, z, a_pan, a_tilt, a_roll}, plus `table-offsets-to-correct-position` →
// {<group>_x, <group>_y, …} for the movable landmark groups.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "mvtrack/camera/pose_conversions.h"

namespace mvtrack {

struct GroupOffset {
  std::string group;  // e.g. "table"
  double dx_m = 0.0;
  double dy_m = 0.0;
};

struct CameraPoseEntry {
  std::string camera;
  TsdPose pose;
  int line = 0;  // 1-based line of the camera's key in the source file, 0 when not from a file
};

struct CameraPoses {
  std::vector<CameraPoseEntry> cameras;  // file order
  std::vector<GroupOffset> offsets;
  std::string source;  // the file it was read from (for error messages), empty when built in memory
  const TsdPose* Find(const std::string& camera) const;
  const GroupOffset* FindOffset(const std::string& group) const;
};

inline constexpr const char* kTsdOffsetsKey = "table-offsets-to-correct-position";

CameraPoses ReadCameraPoses(std::istream& in, const std::string& source_name);
CameraPoses ReadCameraPoses(const std::filesystem::path& path);
// Writes with full double precision (17 significant digits) so poses round-trip exactly.
void WriteCameraPoses(std::ostream& out, const CameraPoses& poses);
void WriteCameraPoses(const std::filesystem::path& path, const CameraPoses& poses);

}  // namespace mvtrack
