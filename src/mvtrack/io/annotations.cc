#include "mvtrack/io/annotations.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "mvtrack/io/format_util.h"
#include "mvtrack/io/yaml_util.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {
namespace {

PointAnnotation ReadPoint(const YAML::Node& key, const YAML::Node& value, const std::string& group,
                          const std::string& source, const std::string& context) {
  PointAnnotation p;
  p.group = group;
  p.point = key.Scalar();
  p.line = YamlLine(key);
  if (value.IsNull()) return p;
  if (!value.IsSequence() || value.size() != 2)
    throw ParseError(source, YamlLine(value), context + ": expected [u, v] (a pair of pixel numbers) or null");
  const Eigen::VectorXd uv = ReadFiniteVector(value, 2, source, context);
  p.pixel = Eigen::Vector2d(uv[0], uv[1]);
  return p;
}

// A frame number key of a moving camera ("1200"), else -1.
int FrameKey(const YAML::Node& key) {
  const std::string& s = key.Scalar();
  if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::stoi(s);
}

// The groups of one camera (frame -1) or of one frame of a moving camera, appended to cam.
void ReadGroups(const YAML::Node& value, int frame, const std::string& context, const std::string& source,
                CameraAnnotations* cam) {
  for (const auto& group_kv : value) {
    const std::string group = group_kv.first.Scalar();
    const std::string group_ctx = context + "." + group;
    RequireMap(group_kv.second, source, group_ctx + ": expected a map from point (ul, ur, lr, ll) to [u, v];");
    for (const auto& point_kv : group_kv.second) {
      const std::string ctx = group_ctx + "." + point_kv.first.Scalar();
      PointAnnotation p = ReadPoint(point_kv.first, point_kv.second, group, source, ctx);
      p.frame = frame;
      const bool duplicate = std::any_of(cam->points.begin(), cam->points.end(), [&](const PointAnnotation& q) {
        return q.group == p.group && q.point == p.point && q.frame == p.frame;
      });
      if (duplicate) throw ParseError(source, p.line, ctx + ": duplicate point");
      cam->points.push_back(std::move(p));
    }
  }
}

CameraAnnotations ReadCamera(const YAML::Node& key, const YAML::Node& value, const std::string& source) {
  CameraAnnotations cam;
  cam.camera = key.Scalar();
  RequireMap(value, source, cam.camera + ": expected a map from landmark group (table, counter, origin) to points;");
  int frames = 0, groups = 0;
  for (const auto& kv : value) (FrameKey(kv.first) >= 0 ? frames : groups) += 1;
  if (frames > 0 && groups > 0)
    throw ParseError(source, YamlLine(key),
                     cam.camera + ": mixes video frame numbers (a moving camera's clicks) and landmark groups; "
                                  "expected one or the other");
  if (frames == 0) {
    ReadGroups(value, -1, cam.camera, source, &cam);
    return cam;
  }
  for (const auto& frame_kv : value) {
    const int frame = FrameKey(frame_kv.first);
    const std::string ctx = cam.camera + "." + frame_kv.first.Scalar();
    RequireMap(frame_kv.second, source, ctx + ": expected a map from landmark group to points (frame " +
                                            frame_kv.first.Scalar() + " of a moving camera);");
    ReadGroups(frame_kv.second, frame, ctx, source, &cam);
  }
  return cam;
}

}  // namespace

int CameraAnnotations::NumAnnotated() const {
  return static_cast<int>(std::count_if(points.begin(), points.end(),
                                        [](const PointAnnotation& p) { return p.pixel.has_value(); }));
}

const CameraAnnotations* ImageAnnotations::Find(const std::string& camera) const {
  for (const auto& c : cameras)
    if (c.camera == camera) return &c;
  return nullptr;
}

CameraAnnotations* ImageAnnotations::Find(const std::string& camera) {
  for (auto& c : cameras)
    if (c.camera == camera) return &c;
  return nullptr;
}

ImageAnnotations ReadImageAnnotations(std::istream& in, const std::string& source_name) {
  std::ostringstream ss;
  ss << in.rdbuf();
  const YAML::Node root = LoadYamlDocument(ss.str(), source_name);
  if (!root || root.IsNull())
    throw ParseError(source_name, 0, "empty file: expected a map from camera name to annotated points");
  RequireMap(root, source_name, "image annotations: top level (camera → group → point → [u, v])");
  ImageAnnotations annotations;
  annotations.source = source_name;
  for (const auto& kv : root) {
    CameraAnnotations cam = ReadCamera(kv.first, kv.second, source_name);
    if (annotations.Find(cam.camera))
      throw ParseError(source_name, YamlLine(kv.first), fmt::format("camera '{}': listed twice", cam.camera));
    annotations.cameras.push_back(std::move(cam));
  }
  return annotations;
}

ImageAnnotations ReadImageAnnotations(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadImageAnnotations(in, path.string());
}

void WriteImageAnnotations(std::ostream& out, const ImageAnnotations& annotations) {
  fmt::memory_buffer buf;
  auto it = std::back_inserter(buf);
  for (const CameraAnnotations& cam : annotations.cameras) {
    fmt::format_to(it, "{}:", YamlScalar(cam.camera));
    if (cam.points.empty()) fmt::format_to(it, " {{}}");
    buf.push_back('\n');
    // Frames (a moving camera's) and groups in order of first appearance, so a group is one
    // YAML key even when its points were not contiguous in `points`.
    std::vector<int> frames;
    MVTRACK_CHECK(std::all_of(cam.points.begin(), cam.points.end(), [](const PointAnnotation& p) { return p.frame >= 0; }) ||
                  std::none_of(cam.points.begin(), cam.points.end(), [](const PointAnnotation& p) { return p.frame >= 0; }));
    for (const auto& p : cam.points)
      if (std::find(frames.begin(), frames.end(), p.frame) == frames.end()) frames.push_back(p.frame);
    for (const int frame : frames) {
      const char* indent = frame >= 0 ? "  " : "";
      if (frame >= 0) fmt::format_to(it, "  {}:\n", frame);
      std::vector<std::string> groups;
      for (const auto& p : cam.points)
        if (p.frame == frame && std::find(groups.begin(), groups.end(), p.group) == groups.end())
          groups.push_back(p.group);
      for (const std::string& group : groups) {
        fmt::format_to(it, "{}  {}:\n", indent, YamlScalar(group));
        for (const auto& p : cam.points) {
          if (p.group != group || p.frame != frame) continue;
          fmt::format_to(it, "{}    {}: ", indent, YamlScalar(p.point));
          if (p.pixel) {
            buf.push_back('[');
            AppendDouble(buf, p.pixel->x());
            fmt::format_to(it, ", ");
            AppendDouble(buf, p.pixel->y());
            fmt::format_to(it, "]\n");
          } else {
            fmt::format_to(it, "null\n");
          }
        }
      }
    }
  }
  if (annotations.cameras.empty()) fmt::format_to(it, "{{}}\n");
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

void WriteImageAnnotations(const std::filesystem::path& path, const ImageAnnotations& annotations) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteImageAnnotations(out, annotations); });
}

}  // namespace mvtrack
