// The TSD `*.3dtrajetories.yaml` reader (libyaml events) and writer (fmt).
#include "mvtrack/io/trajectories.h"

#include <cmath>
#include <fstream>

#include "mvtrack/io/format_util.h"
#include "mvtrack/io/yaml_event_reader.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

constexpr const char* kPointLayout = "[frame, [x, y, z], [[3x3 covariance]]]";
constexpr size_t kWriteChunkBytes = 1 << 20;

// Reads `[a, b, c]` whose SEQUENCE_START is next.
Eigen::Vector3d ReadTriple(YamlEventReader& reader, const char* what) {
  reader.Expect(YAML_SEQUENCE_START_EVENT, what);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = reader.NextNumber(what);
  if (reader.Next() != YAML_SEQUENCE_END_EVENT)
    reader.Fail(fmt::format("{}: expected 3 numbers, got more: {}", what, reader.Describe()));
  return v;
}

// Reads one point whose SEQUENCE_START was just read.
TrajectoryPoint ReadPoint(YamlEventReader& reader) {
  TrajectoryPoint p;
  const long long frame = reader.NextInteger("frame");
  if (frame < 0 || frame > std::numeric_limits<int>::max())
    reader.Fail(fmt::format("frame: expected a non-negative frame index, got {}", frame));
  p.frame = static_cast<int>(frame);
  p.position_in_world = ReadTriple(reader, "position [x, y, z]");
  reader.Expect(YAML_SEQUENCE_START_EVENT, "covariance [[3x3]]");
  for (int r = 0; r < 3; ++r) p.covariance_m2.row(r) = ReadTriple(reader, "covariance row").transpose();
  if (reader.Next() != YAML_SEQUENCE_END_EVENT)
    reader.Fail(fmt::format("covariance: expected 3 rows, got more: {}", reader.Describe()));
  for (int i = 0; i < 3; ++i)
    if (p.covariance_m2(i, i) < 0)
      reader.Fail(fmt::format("covariance: expected non-negative variances, got {} on the diagonal",
                              p.covariance_m2(i, i)));
  if (reader.Next() != YAML_SEQUENCE_END_EVENT)
    reader.Fail(fmt::format("point: expected {}, got more: {}", kPointLayout, reader.Describe()));
  return p;
}

// Reads one tracklet whose SEQUENCE_START was just read.
Tracklet ReadTracklet(YamlEventReader& reader, int id) {
  Tracklet t;
  t.id = id;
  if (reader.Next() != YAML_SCALAR_EVENT || reader.scalar_is_null())
    reader.Fail(fmt::format("tracklet {}: expected [class, [points]] with a class name first, got {}", id,
                            reader.Describe()));
  t.class_name = std::string(reader.scalar());
  reader.SetContext(fmt::format("tracklet {} ({})", id, t.class_name));
  reader.Expect(YAML_SEQUENCE_START_EVENT, "points");
  while (reader.Next() != YAML_SEQUENCE_END_EVENT) {
    if (reader.type() != YAML_SEQUENCE_START_EVENT)
      reader.Fail(fmt::format("point: expected {}, got {}", kPointLayout, reader.Describe()));
    TrajectoryPoint p = ReadPoint(reader);
    if (!t.points.empty() && p.frame <= t.points.back().frame)
      reader.Fail(fmt::format("frame {}: expected frames to increase (previous {})", p.frame, t.points.back().frame));
    t.points.push_back(p);
  }
  if (reader.Next() != YAML_SEQUENCE_END_EVENT)
    reader.Fail(fmt::format("expected [class, [points]], got more: {}", reader.Describe()));
  reader.SetContext("");
  return t;
}

void AppendTriple(fmt::memory_buffer& buf, double a, double b, double c) {
  buf.push_back('[');
  AppendDouble(buf, a);
  buf.append(std::string_view(", "));
  AppendDouble(buf, b);
  buf.append(std::string_view(", "));
  AppendDouble(buf, c);
  buf.push_back(']');
}

}  // namespace

std::vector<Tracklet> ReadTsdTrajectories(std::istream& in, const std::string& source_name) {
  YamlEventReader reader(in, source_name);
  if (!reader.BeginDocument())
    throw ParseError(source_name, 0, "empty file: expected a list of tracklets [class, [points]]");
  if (reader.Next() != YAML_SEQUENCE_START_EVENT)
    reader.Fail(fmt::format("top level: expected a list of tracklets [class, [{}, …]], got {}", kPointLayout,
                            reader.Describe()));
  std::vector<Tracklet> tracklets;
  while (reader.Next() != YAML_SEQUENCE_END_EVENT) {
    if (reader.type() != YAML_SEQUENCE_START_EVENT)
      reader.Fail(fmt::format("tracklet: expected [class, [points]], got {}", reader.Describe()));
    tracklets.push_back(ReadTracklet(reader, static_cast<int>(tracklets.size())));
  }
  reader.EndDocument();
  return tracklets;
}

std::vector<Tracklet> ReadTsdTrajectories(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadTsdTrajectories(in, path.string());
}

void CheckFiniteTracklets(const std::vector<Tracklet>& tracklets) {
  for (const Tracklet& t : tracklets) {
    for (const TrajectoryPoint& p : t.points) {
      const bool position_ok = p.position_in_world.allFinite();
      if (position_ok && p.covariance_m2.allFinite()) continue;
      std::string values;
      const auto append = [&values](double v) { values += fmt::format("{}{}", values.empty() ? "" : ", ", v); };
      if (!position_ok) {
        for (int k = 0; k < 3; ++k) append(p.position_in_world[k]);
      } else {
        for (int k = 0; k < 9; ++k) append(p.covariance_m2(k / 3, k % 3));
      }
      throw DataError(fmt::format("tracklet {} ({}), frame {}: non-finite {} ({}); refusing to write trajectories "
                                  "with it",
                                  t.id, t.class_name, p.frame, position_ok ? "covariance" : "position", values));
    }
  }
}

void WriteTsdTrajectories(std::ostream& out, const std::vector<Tracklet>& tracklets) {
  CheckFiniteTracklets(tracklets);
  fmt::memory_buffer buf;
  const auto flush = [&] {
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.clear();
  };
  if (tracklets.empty()) buf.append(std::string_view("[]\n"));
  for (const Tracklet& t : tracklets) {
    fmt::format_to(std::back_inserter(buf), "- - {}\n", YamlScalar(t.class_name));
    if (t.points.empty()) buf.append(std::string_view("  - []\n"));
    for (size_t i = 0; i < t.points.size(); ++i) {
      const TrajectoryPoint& p = t.points[i];
      fmt::format_to(std::back_inserter(buf), "{}[{}, ", i == 0 ? "  - - " : "    - ", p.frame);
      AppendTriple(buf, p.position_in_world.x(), p.position_in_world.y(), p.position_in_world.z());
      buf.append(std::string_view(", ["));
      for (int r = 0; r < 3; ++r) {
        if (r > 0) buf.append(std::string_view(", "));
        AppendTriple(buf, p.covariance_m2(r, 0), p.covariance_m2(r, 1), p.covariance_m2(r, 2));
      }
      buf.append(std::string_view("]]\n"));
      if (buf.size() >= kWriteChunkBytes) flush();
    }
  }
  flush();
}

void WriteTsdTrajectories(const std::filesystem::path& path, const std::vector<Tracklet>& tracklets) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteTsdTrajectories(out, tracklets); });
}

}  // namespace mvtrack
