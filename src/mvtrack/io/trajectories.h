#pragma once
// 3D trajectories with covariance: the TSD `*.3dtrajetories.yaml` (conventions.md §7, the published
// spelling): a list of tracklets `[class, [[frame, [x, y, z], [[3x3 covariance]]], …]]`,
// readable by PyYAML; and a CSV for pandas/R with one row per tracklet per frame:
//   tracklet_id,class,frame,t_s,x_m,y_m,z_m,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz,num_cameras

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mvtrack {

struct TrajectoryPoint {
  int frame = 0;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();  // metres
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Identity();
  // Cameras whose detections updated this frame (0: predicted only, or written through a gap
  // where the object stayed at one place: tracking.linking.fill_gaps_at_rest).
  int num_cameras = 0;
};

struct Tracklet {
  int id = 0;  // unique within a trial; the TSD YAML has no id: the reader numbers from 0
  std::string class_name;
  std::vector<TrajectoryPoint> points;  // increasing frame
};

// Throws DataError naming the first tracklet (id, class) and frame whose position or
// covariance holds a NaN or an infinity. Every trajectory writer (YAML, CSV, MOT 3D) calls it
// before writing anything, so a file is never half-written and the error says where.
void CheckFiniteTracklets(const std::vector<Tracklet>& tracklets);

std::vector<Tracklet> ReadTsdTrajectories(std::istream& in, const std::string& source_name);
std::vector<Tracklet> ReadTsdTrajectories(const std::filesystem::path& path);
void WriteTsdTrajectories(std::ostream& out, const std::vector<Tracklet>& tracklets);
void WriteTsdTrajectories(const std::filesystem::path& path, const std::vector<Tracklet>& tracklets);

// The YAML has no num_cameras either: it reads back as 0. Frames must increase within a
// tracklet; variances must be non-negative; numbers are written with the shortest exact digits
// (exponent forms as "1.0e-05", which PyYAML reads as a float).

// `fps` converts frames to t_s = frame / fps. The CSV stores the upper triangle of the
// covariance; the reader mirrors it. Rows of a tracklet_id keep one class; tracklets come
// back in order of first appearance.
void WriteTrajectoriesCsv(std::ostream& out, const std::vector<Tracklet>& tracklets, double fps);
void WriteTrajectoriesCsv(const std::filesystem::path& path, const std::vector<Tracklet>& tracklets,
                          double fps);
std::vector<Tracklet> ReadTrajectoriesCsv(std::istream& in, const std::string& source_name);
std::vector<Tracklet> ReadTrajectoriesCsv(const std::filesystem::path& path);

// Reads either format, chosen by the extension (.yaml/.yml or .csv).
std::vector<Tracklet> ReadTrajectories(const std::filesystem::path& path);

}  // namespace mvtrack
