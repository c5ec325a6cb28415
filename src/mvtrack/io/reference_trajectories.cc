#include "mvtrack/io/reference_trajectories.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <Eigen/LU>
#include <fmt/format.h>

#include "mvtrack/io/csv_reader.h"
#include "mvtrack/io/format_util.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "x", "-z" … → (axis index, sign); axis -1 when malformed.
std::pair<int, double> ParseAxis(const std::string& s) {
  const bool negative = !s.empty() && s[0] == '-';
  const std::string a = s.substr(negative || (!s.empty() && s[0] == '+') ? 1 : 0);
  const int axis = a == "x" ? 0 : a == "y" ? 1 : a == "z" ? 2 : -1;
  return {axis, negative ? -1.0 : 1.0};
}

int FindColumn(const std::vector<std::string>& header, std::initializer_list<const char*> names) {
  for (size_t i = 0; i < header.size(); ++i)
    for (const char* n : names)
      if (header[i] == n) return static_cast<int>(i);
  return -1;
}

}  // namespace

void ReferenceFrameOptions::Check() const {
  MVTRACK_CHECK_OPTION(world_axes.size() == 3, "compare.reference.world_axes: expected 3 axes, got {}", world_axes.size());
  int seen = 0;
  for (const auto& a : world_axes) {
    const auto [axis, sign] = ParseAxis(a);
    MVTRACK_CHECK_OPTION(axis >= 0, "compare.reference.world_axes: '{}' is not one of x, y, z, -x, -y, -z", a);
    seen |= 1 << axis;
  }
  MVTRACK_CHECK_OPTION(seen == 7, "compare.reference.world_axes: each of x, y, z must appear once");
  MVTRACK_CHECK_OPTION(WorldFromReferenceRotation().determinant() > 0.0,
                       "compare.reference.world_axes: {}, {}, {} is a mirror image (determinant -1), not a rotation",
                       world_axes[0], world_axes[1], world_axes[2]);
  MVTRACK_CHECK_OPTION(origin_in_world_m.size() == 3, "compare.reference.origin_in_world_m: expected 3 numbers");
}

Eigen::Matrix3d ReferenceFrameOptions::WorldFromReferenceRotation() const {
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  for (int row = 0; row < 3 && row < static_cast<int>(world_axes.size()); ++row) {
    const auto [axis, sign] = ParseAxis(world_axes[static_cast<size_t>(row)]);
    if (axis >= 0) R(row, axis) = sign;
  }
  return R;
}

int ReferenceBody::NumValid() const {
  int n = 0;
  for (const auto& p : position_in_world) n += p.allFinite() ? 1 : 0;
  return n;
}

const ReferenceBody* ReferenceTrajectories::Find(const std::string& name) const {
  for (const auto& b : bodies)
    if (b.name == name) return &b;
  return nullptr;
}

ReferenceTrajectories ReadPlainReferenceCsv(std::istream& in, const std::string& source_name, double fps) {
  CsvReader csv(in, source_name);
  if (!csv.Next()) throw ParseError(source_name, 0, "empty file (expected a header with time_s or frame, x, y, z)");
  const std::vector<std::string> header = csv.fields();
  const int c_time = FindColumn(header, {"time_s", "t_s"});
  const int c_frame = FindColumn(header, {"frame"});
  const int c_name = FindColumn(header, {"object", "name", "body"});
  const int c_x = FindColumn(header, {"x", "x_m"}), c_y = FindColumn(header, {"y", "y_m"}),
            c_z = FindColumn(header, {"z", "z_m"});
  if ((c_time < 0 && c_frame < 0) || c_x < 0 || c_y < 0 || c_z < 0)
    throw ParseError(source_name, csv.line(),
                     "column 1: expected a header naming time_s (or frame), x, y, z (or x_m, y_m, z_m) and optionally object");
  MVTRACK_CHECK_OPTION(c_time >= 0 || fps > 0.0, "{}: frames need a positive frame rate", source_name);
  ReferenceTrajectories out;
  out.source = source_name;
  out.format = "csv";
  std::map<std::string, size_t> index;
  while (csv.Next()) {
    const auto& f = csv.fields();
    if (f.size() != header.size())
      throw ParseError(source_name, csv.line(),
                       fmt::format("column {}: expected {} fields, got {}", std::min(f.size(), header.size()) + 1,
                                   header.size(), f.size()));
    auto number = [&](int c, const char* what) {
      const std::optional<double> v = TryParseDouble(f[static_cast<size_t>(c)]);
      if (!v || !std::isfinite(*v))
        throw ParseError(source_name, csv.line(), fmt::format("column {}: {}: expected a number, got '{}'", c + 1, what,
                                                              f[static_cast<size_t>(c)]));
      return *v;
    };
    const double t = c_time >= 0 ? number(c_time, "time_s") : number(c_frame, "frame") / fps;
    const std::string name = c_name >= 0 ? f[static_cast<size_t>(c_name)] : "object";
    auto [it, inserted] = index.emplace(name, out.bodies.size());
    if (inserted) out.bodies.push_back(ReferenceBody{name, "object", "", {}, {}});
    ReferenceBody& b = out.bodies[it->second];
    if (!b.t_s.empty() && !(t > b.t_s.back()))
      throw ParseError(source_name, csv.line(),
                       fmt::format("column {}: time {} of '{}' does not increase", (c_time >= 0 ? c_time : c_frame) + 1, t, name));
    const bool empty = f[static_cast<size_t>(c_x)].empty() && f[static_cast<size_t>(c_y)].empty() &&
                       f[static_cast<size_t>(c_z)].empty();
    b.t_s.push_back(t);
    b.position_in_world.push_back(empty ? Eigen::Vector3d::Constant(kNaN)
                                        : Eigen::Vector3d(number(c_x, "x"), number(c_y, "y"), number(c_z, "z")));
  }
  if (out.bodies.empty()) throw ParseError(source_name, csv.line(), "column 1: no rows after the header");
  for (const auto& b : out.bodies)
    if (b.NumValid() == 0)
      throw ParseError(source_name, 1, fmt::format("column {}: object '{}' has no frames (every position empty)", c_x + 1, b.name));
  return out;
}

ReferenceTrajectories ReadReferenceTrajectories(const std::filesystem::path& path, const ReferenceFrameOptions& frame,
                                                double fps) {
  const std::string ext = path.extension().string();
  const std::string name = path.string();
  auto from_tracklets = [&](const std::vector<Tracklet>& tracklets) {
    MVTRACK_CHECK_OPTION(fps > 0.0, "{}: trajectories need a positive frame rate", name);
    ReferenceTrajectories out;
    out.source = name;
    out.format = "mvtrack";
    out.rate_hz = fps;
    for (const auto& t : tracklets) {
      ReferenceBody b{fmt::format("{}#{}", t.class_name, t.id), "tracklet", std::to_string(t.id), {}, {}};
      for (const auto& p : t.points) {
        b.t_s.push_back(p.frame / fps);
        b.position_in_world.push_back(p.position_in_world);
      }
      if (!b.t_s.empty()) out.bodies.push_back(std::move(b));
    }
    if (out.bodies.empty()) throw DataError(fmt::format("{}: no tracklet has a point", name));
    return out;
  };
  if (ext == ".yaml" || ext == ".yml") return from_tracklets(ReadTsdTrajectories(path));
  const std::string text = ReadFileToString(path);
  std::istringstream in(text);
  if (text.rfind("Format Version", 0) == 0) return ReadMotiveCsv(in, name, frame);
  if (text.rfind("tracklet_id", 0) == 0) return from_tracklets(ReadTrajectoriesCsv(in, name));
  return ReadPlainReferenceCsv(in, name, fps);
}

}  // namespace mvtrack
