#include "mvtrack/io/camera_poses.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>

#include "mvtrack/io/format_util.h"
#include "mvtrack/io/yaml_util.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {
namespace {

// TSD field names in file order, with the TsdPose member each one fills.
struct PoseField {
  const char* key;
  double TsdPose::*member;
};
constexpr std::array<PoseField, 6> kPoseFields = {{{"x", &TsdPose::x},
                                                   {"y", &TsdPose::y},
                                                   {"z", &TsdPose::z},
                                                   {"a_pan", &TsdPose::pan},
                                                   {"a_tilt", &TsdPose::tilt},
                                                   {"a_roll", &TsdPose::roll}}};

TsdPose ReadPose(const YAML::Node& node, const std::string& camera, const std::string& source) {
  CheckMapKeys(node, {"x", "y", "z", "a_pan", "a_tilt", "a_roll"}, source, camera);
  TsdPose pose;
  for (const PoseField& f : kPoseFields) {
    const std::string ctx = camera + "." + f.key;
    if (!node[f.key])
      throw ParseError(source, YamlLine(node), ctx + ": missing (a pose needs x, y, z, a_pan, a_tilt, a_roll)");
    pose.*f.member = ReadFiniteDouble(node[f.key], source, ctx);
  }
  return pose;
}

GroupOffset* FindOrAddOffset(std::vector<GroupOffset>& offsets, const std::string& group) {
  for (auto& o : offsets)
    if (o.group == group) return &o;
  offsets.push_back(GroupOffset{group, 0.0, 0.0});
  return &offsets.back();
}

std::vector<GroupOffset> ReadOffsets(const YAML::Node& node, const std::string& source) {
  const std::string ctx = kTsdOffsetsKey;
  RequireMap(node, source, ctx + " (<group>_x, <group>_y → metres)");
  std::vector<GroupOffset> offsets;
  std::vector<std::pair<std::string, int>> seen;  // (group, axis bits), to require both axes
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    const size_t n = key.size();
    if (n < 3 || key[n - 2] != '_' || (key[n - 1] != 'x' && key[n - 1] != 'y'))
      throw ParseError(source, YamlLine(kv.first),
                       fmt::format("{}: unknown key '{}' (expected <group>_x or <group>_y)", ctx, key));
    const std::string group = key.substr(0, n - 2);
    const double value = ReadFiniteDouble(kv.second, source, ctx + "." + key);
    GroupOffset* o = FindOrAddOffset(offsets, group);
    const int bit = key[n - 1] == 'x' ? 1 : 2;
    auto it = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == group; });
    if (it == seen.end()) it = seen.insert(seen.end(), {group, 0});
    if (it->second & bit) throw ParseError(source, YamlLine(kv.first), fmt::format("{}.{}: listed twice", ctx, key));
    it->second |= bit;
    (bit == 1 ? o->dx_m : o->dy_m) = value;
  }
  for (const auto& [group, bits] : seen)
    if (bits != 3)
      throw ParseError(source, YamlLine(node),
                       fmt::format("{}: group '{}' needs both {}_x and {}_y", ctx, group, group, group));
  return offsets;
}

void AppendKeyValue(fmt::memory_buffer& buf, const std::string& key, double value) {
  fmt::format_to(std::back_inserter(buf), "  {}: ", YamlScalar(key));
  AppendDouble17(buf, value);
  buf.push_back('\n');
}

}  // namespace

const TsdPose* CameraPoses::Find(const std::string& camera) const {
  for (const auto& c : cameras)
    if (c.camera == camera) return &c.pose;
  return nullptr;
}

const GroupOffset* CameraPoses::FindOffset(const std::string& group) const {
  for (const auto& o : offsets)
    if (o.group == group) return &o;
  return nullptr;
}

CameraPoses ReadCameraPoses(std::istream& in, const std::string& source_name) {
  std::ostringstream ss;
  ss << in.rdbuf();
  const YAML::Node root = LoadYamlDocument(ss.str(), source_name);
  if (!root || root.IsNull())
    throw ParseError(source_name, 0, "empty file: expected a map from camera name to {x, y, z, a_pan, a_tilt, a_roll}");
  RequireMap(root, source_name, "camera poses: top level (camera → {x, y, z, a_pan, a_tilt, a_roll})");
  CameraPoses poses;
  poses.source = source_name;
  bool have_offsets = false;
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key == kTsdOffsetsKey) {
      if (have_offsets) throw ParseError(source_name, YamlLine(kv.first), key + ": listed twice");
      have_offsets = true;
      poses.offsets = ReadOffsets(kv.second, source_name);
      continue;
    }
    if (poses.Find(key)) throw ParseError(source_name, YamlLine(kv.first), fmt::format("camera '{}': listed twice", key));
    poses.cameras.push_back(CameraPoseEntry{key, ReadPose(kv.second, key, source_name), YamlLine(kv.first)});
  }
  return poses;
}

CameraPoses ReadCameraPoses(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadCameraPoses(in, path.string());
}

void WriteCameraPoses(std::ostream& out, const CameraPoses& poses) {
  fmt::memory_buffer buf;
  auto it = std::back_inserter(buf);
  for (const CameraPoseEntry& entry : poses.cameras) {
    MVTRACK_CHECK_MSG(entry.camera != kTsdOffsetsKey, "camera named like the offsets key");
    fmt::format_to(it, "{}:\n", YamlScalar(entry.camera));
    for (const PoseField& f : kPoseFields) AppendKeyValue(buf, f.key, entry.pose.*f.member);
  }
  if (!poses.offsets.empty()) {
    fmt::format_to(it, "{}:\n", kTsdOffsetsKey);
    for (const GroupOffset& o : poses.offsets) {
      AppendKeyValue(buf, o.group + "_x", o.dx_m);
      AppendKeyValue(buf, o.group + "_y", o.dy_m);
    }
  }
  if (poses.cameras.empty() && poses.offsets.empty()) fmt::format_to(it, "{{}}\n");
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

void WriteCameraPoses(const std::filesystem::path& path, const CameraPoses& poses) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteCameraPoses(out, poses); });
}

}  // namespace mvtrack
