// The calibration TOML of anipose / Pose2Sim / FreeMoCap (aniposelib's CameraGroup.dump):
//   [cam_0]
//   name = "A"
//   size = [1280, 720]
//   matrix = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]
//   distortions = [k1, k2, p1, p2, k3]
//   rotation = [rx, ry, rz]        # Rodrigues, world→camera
//   translation = [tx, ty, tz]     # world→camera, world units
// read with toml++ so line and column of every error are known.

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mvtrack/io/calibration_import.h"
#include "mvtrack/io/calibration_util.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct TomlContext {
  const std::string* source;
  std::string table;  // e.g. "cam_0"
};

[[noreturn]] void Fail(const TomlContext& ctx, const toml::node* node, const std::string& what) {
  const int line = node ? static_cast<int>(node->source().begin.line) : 0;
  const int column = node ? static_cast<int>(node->source().begin.column) : 0;
  throw ParseError(*ctx.source, line,
                   column > 0 ? fmt::format("column {}: [{}] {}", column, ctx.table, what)
                              : fmt::format("[{}] {}", ctx.table, what));
}

const toml::node& Require(const toml::table& table, const char* key, const TomlContext& ctx) {
  const toml::node* node = table.get(key);
  if (node == nullptr) Fail(ctx, &table, fmt::format("{}: missing key", key));
  return *node;
}

double Number(const toml::node& node, const TomlContext& ctx, const std::string& key) {
  std::optional<double> v;
  if (node.is_floating_point() || node.is_integer()) v = node.value<double>();
  if (!v) Fail(ctx, &node, fmt::format("{}: expected a number", key));
  if (!std::isfinite(*v)) Fail(ctx, &node, fmt::format("{}: expected a finite number, got {}", key, *v));
  return *v;
}

std::vector<double> NumberArray(const toml::node& node, const TomlContext& ctx, const std::string& key,
                                size_t min_size, size_t max_size) {
  const toml::array* array = node.as_array();
  if (array == nullptr || array->size() < min_size || array->size() > max_size)
    Fail(ctx, &node,
         min_size == max_size ? fmt::format("{}: expected a list of {} numbers", key, min_size)
                              : fmt::format("{}: expected a list of {} to {} numbers", key, min_size, max_size));
  std::vector<double> out;
  for (size_t i = 0; i < array->size(); ++i) out.push_back(Number((*array)[i], ctx, fmt::format("{}[{}]", key, i)));
  return out;
}

Eigen::Matrix3d Matrix3(const toml::node& node, const TomlContext& ctx) {
  const toml::array* rows = node.as_array();
  if (rows == nullptr || rows->size() != 3) Fail(ctx, &node, "matrix: expected a 3x3 matrix (3 lists of 3 numbers)");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    const std::vector<double> row = NumberArray((*rows)[static_cast<size_t>(r)], ctx, fmt::format("matrix[{}]", r), 3, 3);
    for (int c = 0; c < 3; ++c) m(r, c) = row[static_cast<size_t>(c)];
  }
  return m;
}

int ImageDimension(double v, const TomlContext& ctx, const toml::node& node) {
  if (v != std::floor(v) || v <= 0 || v > 1e6) Fail(ctx, &node, fmt::format("size: expected positive integers, got {}", v));
  return static_cast<int>(v);
}

ImportedCamera ReadCamera(const toml::table& table, const TomlContext& ctx, double metres_per_unit) {
  ImportedCamera camera;
  const toml::node& name = Require(table, "name", ctx);
  if (!name.is_string()) Fail(ctx, &name, "name: expected a string");
  camera.name = name.as_string()->get();
  if (const toml::node* fisheye = table.get("fisheye")) {
    if (!fisheye->is_boolean()) Fail(ctx, fisheye, "fisheye: expected true or false");
    if (fisheye->as_boolean()->get()) Fail(ctx, fisheye, "fisheye: the fisheye model is not supported");
  }
  const toml::node& size_node = Require(table, "size", ctx);
  const std::vector<double> size = NumberArray(size_node, ctx, "size", 2, 2);
  const toml::node& matrix = Require(table, "matrix", ctx);
  const Eigen::Matrix3d k = Matrix3(matrix, ctx);
  const std::vector<double> dist = NumberArray(Require(table, "distortions", ctx), ctx, "distortions", 1, 5);
  const std::vector<double> rvec = NumberArray(Require(table, "rotation", ctx), ctx, "rotation", 3, 3);
  const std::vector<double> tvec = NumberArray(Require(table, "translation", ctx), ctx, "translation", 3, 3);
  camera.intrinsics = IntrinsicsFromMatrix(k, dist, ImageDimension(size[0], ctx, size_node),
                                           ImageDimension(size[1], ctx, size_node), true, *ctx.source,
                                           static_cast<int>(matrix.source().begin.line), "[" + ctx.table + "]");
  camera.world_from_cam = WorldFromCamFromRvecTvec(Eigen::Vector3d(rvec[0], rvec[1], rvec[2]),
                                                   Eigen::Vector3d(tvec[0], tvec[1], tvec[2]), metres_per_unit);
  for (const auto& [key, value] : table) {
    const std::string_view k_str = key.str();
    if (k_str != "name" && k_str != "size" && k_str != "matrix" && k_str != "distortions" && k_str != "rotation" &&
        k_str != "translation" && k_str != "fisheye")
      MVTRACK_LOG_DEBUG("{}: [{}] ignoring key '{}'", *ctx.source, ctx.table, k_str);
  }
  return camera;
}

// "cam_12" → 12; -1 for other table names.
long CamIndex(std::string_view key) {
  constexpr std::string_view kPrefix = "cam_";
  if (key.substr(0, kPrefix.size()) != kPrefix || key.size() == kPrefix.size() || key.size() > kPrefix.size() + 9)
    return -1;
  long index = 0;
  for (char c : key.substr(kPrefix.size())) {
    if (c < '0' || c > '9') return -1;
    index = index * 10 + (c - '0');
  }
  return index;
}

std::string TomlString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<int>(c));
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// Shortest round-trip form, always a TOML float (a bare "1" would be an integer).
std::string TomlFloat(double v) {
  MVTRACK_CHECK(std::isfinite(v));
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string TomlFloats(std::initializer_list<double> values) {
  std::string out = "[";
  for (double v : values) out += (out.size() > 1 ? ", " : "") + TomlFloat(v);
  return out + "]";
}

}  // namespace

std::vector<ImportedCamera> ReadTomlCalibration(const std::string& text, const std::string& source_name,
                                                const CalibrationReadOptions& options) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw ParseError(source_name, static_cast<int>(e.source().begin.line),
                     fmt::format("column {}: invalid TOML: {}", e.source().begin.column, e.description()));
  }
  std::vector<std::pair<long, const toml::table*>> tables;
  std::vector<std::string> keys;
  for (const auto& [key, value] : root) {
    const long index = CamIndex(key.str());
    if (index < 0) continue;  // [metadata] and other tools' tables
    const TomlContext ctx{&source_name, std::string(key.str())};
    if (!value.is_table()) Fail(ctx, &value, "expected a table");
    tables.emplace_back(index, value.as_table());
  }
  if (tables.empty()) throw ParseError(source_name, 0, "expected [cam_0], [cam_1], … tables");
  std::sort(tables.begin(), tables.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ImportedCamera> cameras;
  for (const auto& [index, table] : tables)
    cameras.push_back(ReadCamera(*table, {&source_name, fmt::format("cam_{}", index)}, options.metres_per_unit));
  CheckCameraNames(cameras, source_name);
  return cameras;
}

std::string FormatTomlCalibration(const std::vector<ImportedCamera>& cameras, double metres_per_unit) {
  std::string out;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const ImportedCamera& c = cameras[i];
    const Intrinsics& in = c.intrinsics;
    Eigen::Vector3d rvec, tvec;
    RvecTvecFromWorldFromCam(c.world_from_cam, metres_per_unit, &rvec, &tvec);
    out += fmt::format("[cam_{}]\nname = {}\n", i, TomlString(c.name));
    out += fmt::format("size = [{}, {}]\n", in.width_px, in.height_px);
    out += fmt::format("matrix = [{}, {}, {}]\n", TomlFloats({in.fx, 0.0, in.cx}), TomlFloats({0.0, in.fy, in.cy}),
                       TomlFloats({0.0, 0.0, 1.0}));
    out += fmt::format("distortions = {}\n", TomlFloats({in.k1, in.k2, in.p1, in.p2, in.k3}));
    out += fmt::format("rotation = {}\n", TomlFloats({rvec.x(), rvec.y(), rvec.z()}));
    out += fmt::format("translation = {}\n\n", TomlFloats({tvec.x(), tvec.y(), tvec.z()}));
  }
  out += "[metadata]\nadjusted = false\nerror = 0.0\n";
  return out;
}

}  // namespace mvtrack
