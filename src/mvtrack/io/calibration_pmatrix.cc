// Plain 3x4 projection-matrix text: per camera an optional name line, then the 12 numbers of
// P = K [R | t] (world→camera) row by row in any whitespace layout; '#' starts a comment.

#include <charconv>
#include <cmath>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mvtrack/camera/pose_conversions.h"
#include "mvtrack/io/calibration_import.h"
#include "mvtrack/io/calibration_util.h"
#include "mvtrack/io/text_fields.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

constexpr int kNumEntries = 12;
// |skew| / fx above which the matrix is not a camera the model can represent; below it the
// skew is rounding noise of the writer and is dropped.
constexpr double kMaxRelativeSkew = 1e-3;

// True when the token reads as a number (also "nan"/"inf", which are then rejected as
// non-finite instead of being taken for a camera name).
bool LooksNumeric(std::string_view token) {
  if (!token.empty() && (token.front() == '+' || token.front() == '-')) token.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  return ec == std::errc() && ptr == token.data() + token.size();
}

struct PendingCamera {
  std::string name;
  int name_line = 0;
  int first_line = 0;
  std::vector<double> values;
};

ImportedCamera Decompose(const PendingCamera& pending, const std::string& source, double metres_per_unit) {
  Eigen::Matrix<double, 3, 4> p;
  for (int i = 0; i < kNumEntries; ++i) p(i / 4, i % 4) = pending.values[static_cast<size_t>(i)];
  DecomposedProjection d;
  try {
    d = DecomposeProjectionMatrix(p);
  } catch (const DataError& e) {
    throw ParseError(source, pending.first_line, fmt::format("camera '{}': {}", pending.name, e.what()));
  }
  if (std::abs(d.skew) > kMaxRelativeSkew * d.intrinsics.fx)
    throw ParseError(source, pending.first_line,
                     fmt::format("camera '{}': skew {} (fx {}) is not supported by the camera model", pending.name,
                                 d.skew, d.intrinsics.fx));
  ImportedCamera camera;
  camera.name = pending.name;
  camera.intrinsics = d.intrinsics;
  camera.image_size_known = false;
  camera.world_from_cam = d.world_from_cam;
  camera.world_from_cam.translation *= metres_per_unit;
  return camera;
}

}  // namespace

std::vector<ImportedCamera> ReadProjectionMatrices(std::istream& in, const std::string& source_name,
                                                   const CalibrationReadOptions& options) {
  std::vector<ImportedCamera> cameras;
  PendingCamera pending;
  const auto name_for = [&](size_t index) { return CameraNameOrDefault(options, index, fmt::format("cam_{}", index)); };
  const int last_line = ForEachDataLine(in, source_name, FieldSeparator::kWhitespace, [&](const DataLine& line) {
    const int line_number = line.number;
    const std::string_view content = line.content;
    const std::vector<std::string_view>& fields = line.fields;
    if (!LooksNumeric(fields[0])) {
      if (!pending.values.empty())
        throw ParseError(source_name, line_number,
                         fmt::format("camera '{}': expected 12 numbers (a 3x4 matrix) before the next name, got {}",
                                     pending.name.empty() ? name_for(cameras.size()) : pending.name,
                                     pending.values.size()));
      if (!pending.name.empty())
        throw ParseError(source_name, line_number,
                         fmt::format("camera '{}' (line {}) has no matrix before the next name line", pending.name,
                                     pending.name_line));
      pending.name = std::string(content);
      pending.name_line = line_number;
      return;
    }
    for (size_t i = 0; i < fields.size(); ++i) {
      if (pending.values.empty()) {
        pending.first_line = line_number;
        if (pending.name.empty()) pending.name = name_for(cameras.size());
      }
      pending.values.push_back(ParseFiniteDoubleField(
          fields[i], {&source_name, line_number, static_cast<int>(i) + 1, "projection matrix entry"}));
      if (static_cast<int>(pending.values.size()) == kNumEntries) {
        if (i + 1 != fields.size())
          throw ParseError(source_name, line_number,
                           fmt::format("camera '{}': more than 12 numbers (a 3x4 matrix) on its last line",
                                       pending.name));
        cameras.push_back(Decompose(pending, source_name, options.metres_per_unit));
        pending = PendingCamera();
      }
    }
  });
  if (!pending.values.empty())
    throw ParseError(source_name, last_line,
                     fmt::format("camera '{}': expected 12 numbers (a 3x4 matrix), the file ends after {}",
                                 pending.name, pending.values.size()));
  if (!pending.name.empty())
    throw ParseError(source_name, last_line, fmt::format("camera '{}': no matrix after the name", pending.name));
  if (cameras.empty()) throw ParseError(source_name, 0, "expected at least one 3x4 projection matrix");
  CheckCameraNames(cameras, source_name);
  return cameras;
}

void WriteProjectionMatrices(std::ostream& out, const std::vector<ImportedCamera>& cameras, double metres_per_unit) {
  for (const ImportedCamera& c : cameras) {
    const std::vector<std::string_view> name_fields = SplitFields(c.name, false);
    if (c.name.find('#') != std::string::npos || name_fields.empty() || LooksNumeric(name_fields[0]))
      throw DataError(fmt::format("camera '{}': the name cannot be written as a name line of a projection-matrix "
                                  "file (it must not start with a number or hold '#')",
                                  c.name));
    if (c.intrinsics.k1 != 0 || c.intrinsics.k2 != 0 || c.intrinsics.p1 != 0 || c.intrinsics.p2 != 0 ||
        c.intrinsics.k3 != 0)
      MVTRACK_LOG_WARN("camera '{}': a projection matrix cannot hold the lens distortion; it is left out", c.name);
    Rigid3d world_from_cam = c.world_from_cam;
    world_from_cam.translation /= metres_per_unit;
    const Eigen::Matrix<double, 3, 4> p = ProjectionMatrix(c.intrinsics, world_from_cam);
    out << c.name << '\n';
    for (int r = 0; r < 3; ++r) out << fmt::format("{} {} {} {}\n", p(r, 0), p(r, 1), p(r, 2), p(r, 3));
  }
}

}  // namespace mvtrack
