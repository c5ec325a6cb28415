// Trajectory CSV (one row per tracklet per frame) and ReadTrajectories by extension.
#include <algorithm>
#include <fstream>
#include <map>

#include "mvtrack/io/csv_reader.h"
#include "mvtrack/io/format_util.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

const std::vector<std::string>& CsvColumns() {
  static const std::vector<std::string> kColumns = {"tracklet_id", "class", "frame",  "t_s",    "x_m",
                                                    "y_m",         "z_m",   "cov_xx", "cov_xy", "cov_xz",
                                                    "cov_yy",      "cov_yz", "cov_zz", "num_cameras"};
  return kColumns;
}
enum Column { kId, kClass, kFrame, kTime, kX, kY, kZ, kXX, kXY, kXZ, kYY, kYZ, kZZ, kNumCameras };

void AppendField(fmt::memory_buffer& buf, double v) {
  buf.push_back(',');
  AppendDouble(buf, v);
}

}  // namespace

void WriteTrajectoriesCsv(std::ostream& out, const std::vector<Tracklet>& tracklets, double fps) {
  MVTRACK_CHECK_MSG(fps > 0, "fps {} must be positive", fps);
  CheckFiniteTracklets(tracklets);
  fmt::memory_buffer buf;
  auto it = std::back_inserter(buf);
  for (size_t i = 0; i < CsvColumns().size(); ++i) fmt::format_to(it, "{}{}", i ? "," : "", CsvColumns()[i]);
  buf.push_back('\n');
  for (const Tracklet& t : tracklets) {
    const std::string name = CsvField(t.class_name);
    for (const TrajectoryPoint& p : t.points) {
      fmt::format_to(it, "{},{},{}", t.id, name, p.frame);
      AppendField(buf, p.frame / fps);
      for (int k = 0; k < 3; ++k) AppendField(buf, p.position_in_world[k]);
      const Eigen::Matrix3d& c = p.covariance_m2;
      for (const double v : {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)}) AppendField(buf, v);
      fmt::format_to(it, ",{}\n", p.num_cameras);
    }
    if (buf.size() >= (1 << 20)) {
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

void WriteTrajectoriesCsv(const std::filesystem::path& path, const std::vector<Tracklet>& tracklets, double fps) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteTrajectoriesCsv(out, tracklets, fps); });
}

std::vector<Tracklet> ReadTrajectoriesCsv(std::istream& in, const std::string& source_name) {
  CsvReader csv(in, source_name);
  csv.ExpectHeader(CsvColumns());
  std::vector<Tracklet> tracklets;
  std::map<long long, size_t> index_of_id;  // tracklets in order of first appearance
  while (csv.Next()) {
    csv.CheckFieldCount();
    const long long id = csv.Integer(kId);
    if (id < 0 || id > std::numeric_limits<int>::max()) csv.Fail(kId, "expected a non-negative integer");
    auto [pos, inserted] = index_of_id.try_emplace(id, tracklets.size());
    if (inserted) {
      tracklets.emplace_back();
      tracklets.back().id = static_cast<int>(id);
      tracklets.back().class_name = csv.Text(kClass);
    }
    Tracklet& t = tracklets[pos->second];
    if (csv.Text(kClass) != t.class_name)
      csv.Fail(kClass, fmt::format("tracklet {} changes class from '{}' to '{}'", id, t.class_name, csv.Text(kClass)));
    TrajectoryPoint p;
    const long long frame = csv.Integer(kFrame);
    if (frame < 0 || frame > std::numeric_limits<int>::max()) csv.Fail(kFrame, "expected a non-negative frame index");
    p.frame = static_cast<int>(frame);
    if (!t.points.empty() && p.frame <= t.points.back().frame)
      csv.Fail(kFrame, fmt::format("tracklet {}: expected frames to increase (previous {}, got {})", id,
                                   t.points.back().frame, p.frame));
    csv.Double(kTime);  // derived from frame and fps; checked, not stored
    p.position_in_world = Eigen::Vector3d(csv.Double(kX), csv.Double(kY), csv.Double(kZ));
    Eigen::Matrix3d& c = p.covariance_m2;
    c(0, 0) = csv.Double(kXX);
    c(0, 1) = c(1, 0) = csv.Double(kXY);
    c(0, 2) = c(2, 0) = csv.Double(kXZ);
    c(1, 1) = csv.Double(kYY);
    c(1, 2) = c(2, 1) = csv.Double(kYZ);
    c(2, 2) = csv.Double(kZZ);
    for (const Column k : {kXX, kYY, kZZ})
      if (csv.Double(k) < 0) csv.Fail(k, "expected a non-negative variance");
    const long long n = csv.Integer(kNumCameras);
    if (n < 0 || n > std::numeric_limits<int>::max()) csv.Fail(kNumCameras, "expected a non-negative integer");
    p.num_cameras = static_cast<int>(n);
    t.points.push_back(p);
  }
  return tracklets;
}

std::vector<Tracklet> ReadTrajectoriesCsv(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadTrajectoriesCsv(in, path.string());
}

std::vector<Tracklet> ReadTrajectories(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".yaml" || ext == ".yml") return ReadTsdTrajectories(path);
  if (ext == ".csv") return ReadTrajectoriesCsv(path);
  throw FileError(fmt::format("{}: unknown trajectory format '{}' (expected .yaml, .yml or .csv)", path.string(), ext));
}

}  // namespace mvtrack
