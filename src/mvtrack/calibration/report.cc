#include "mvtrack/calibration/report.h"

#include <cmath>
#include <ostream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string FormatVector(const Eigen::Vector3d& v, double scale, int decimals) {
  return fmt::format("{:.{}f}, {:.{}f}, {:.{}f}", v.x() * scale, decimals, v.y() * scale, decimals, v.z() * scale,
                     decimals);
}

void EmitSeq(YAML::Emitter& out, std::initializer_list<double> values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double v : values) out << v;
  out << YAML::EndSeq;
}

}  // namespace

std::string FormatCalibrationReport(const CalibrationResult& result, const std::string& title) {
  std::string s = fmt::format("Calibration of {}: {} of {} cameras solved, {} points, RMS {:.2f} px, max {:.2f} px\n",
                              title, result.NumSolved(), result.cameras.size(), result.num_points, result.rms_px,
                              result.max_px);
  for (const CameraCalibration& c : result.cameras) {
    if (!c.solved) {
      s += fmt::format("\n  {}: LEFT OUT ({})\n", c.camera, c.left_out_reason);
      continue;
    }
    s += fmt::format("\n  {}: {} points, RMS {:.2f} px, max {:.2f} px (start: {})\n", c.camera, c.num_points, c.rms_px,
                     c.max_px, c.start);
    const TsdPose& p = c.tsd_pose;
    s += fmt::format("    centre x, y, z = {:.3f}, {:.3f}, {:.3f} m", p.x, p.y, p.z);
    if (c.centre_sigma_m) s += fmt::format("  (sigma {} m)", FormatVector(*c.centre_sigma_m, 1.0, 3));
    s += fmt::format("\n    pan, tilt, roll = {:.2f}, {:.2f}, {:.2f} deg", p.pan * kRadToDeg, p.tilt * kRadToDeg,
                     p.roll * kRadToDeg);
    if (c.rotation_sigma_deg)
      s += fmt::format("  (sigma about camera x, y, z {} deg)", FormatVector(*c.rotation_sigma_deg, 1.0, 2));
    s += "\n";
    for (const PointResidual& r : c.points)
      s += fmt::format("    {:<8} {:<3} observed ({:7.1f}, {:6.1f})  residual {:6.2f} px{}\n", r.group, r.point,
                       r.observed_px.x(), r.observed_px.y(), r.residual_px, r.outlier ? "  <-- outlier?" : "");
  }
  if (!result.offsets.empty()) s += "\n  Landmark group offsets:\n";
  for (const GroupOffsetResult& o : result.offsets) {
    s += fmt::format("    {}: dx, dy = {:+.3f}, {:+.3f} m", o.group, o.offset_m.x(), o.offset_m.y());
    if (o.sigma_m) s += fmt::format("  (sigma {:.3f}, {:.3f} m)", o.sigma_m->x(), o.sigma_m->y());
    s += fmt::format(", {} observations\n", o.num_observations);
  }
  if (result.comparison.done) {
    const StartComparison& cmp = result.comparison;
    s += fmt::format("\n  Alternative start ({}): {}, RMS {:.2f} px; {} (max difference {:.2g} m, {:.2g} deg)\n",
                     cmp.other_start, cmp.other_converged ? "converged" : "did not converge", cmp.other_rms_px,
                     cmp.same_optimum ? "same optimum" : "DIFFERENT optimum", cmp.max_centre_difference_m,
                     cmp.max_rotation_difference_deg);
  }
  if (!result.warnings.empty()) s += "\n  Warnings:\n";
  for (const std::string& w : result.warnings) s += "    - " + w + "\n";
  s += result.accepted ? fmt::format("\n  ACCEPTED (RMS {:.2f} px)\n", result.rms_px)
                       : fmt::format("\n  REJECTED: {}\n", result.rejection);
  return s;
}

void WriteCalibrationReportYaml(std::ostream& stream, const CalibrationResult& result) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "accepted" << YAML::Value << result.accepted;
  if (!result.accepted) out << YAML::Key << "rejection" << YAML::Value << result.rejection;
  out << YAML::Key << "num_points" << YAML::Value << result.num_points;
  out << YAML::Key << "rms_px" << YAML::Value << result.rms_px;
  out << YAML::Key << "max_px" << YAML::Value << result.max_px;
  out << YAML::Key << "final_cost" << YAML::Value << result.final_cost;
  out << YAML::Key << "num_joint_starts" << YAML::Value << result.num_joint_starts;
  out << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  for (const CameraCalibration& c : result.cameras) {
    out << YAML::Key << c.camera << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "solved" << YAML::Value << c.solved;
    out << YAML::Key << "num_points" << YAML::Value << c.num_points;
    if (!c.solved) {
      out << YAML::Key << "left_out_reason" << YAML::Value << c.left_out_reason << YAML::EndMap;
      continue;
    }
    out << YAML::Key << "start" << YAML::Value << c.start;
    out << YAML::Key << "rms_px" << YAML::Value << c.rms_px;
    out << YAML::Key << "max_px" << YAML::Value << c.max_px;
    const TsdPose& p = c.tsd_pose;
    out << YAML::Key << "pose" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << p.x
        << YAML::Key << "y" << YAML::Value << p.y << YAML::Key << "z" << YAML::Value << p.z << YAML::Key << "a_pan"
        << YAML::Value << p.pan << YAML::Key << "a_tilt" << YAML::Value << p.tilt << YAML::Key << "a_roll"
        << YAML::Value << p.roll << YAML::EndMap;
    if (c.centre_sigma_m) {
      out << YAML::Key << "centre_sigma_m" << YAML::Value;
      EmitSeq(out, {c.centre_sigma_m->x(), c.centre_sigma_m->y(), c.centre_sigma_m->z()});
    }
    if (c.rotation_sigma_deg) {
      out << YAML::Key << "rotation_sigma_camera_xyz_deg" << YAML::Value;
      EmitSeq(out, {c.rotation_sigma_deg->x(), c.rotation_sigma_deg->y(), c.rotation_sigma_deg->z()});
    }
    out << YAML::Key << "points" << YAML::Value << YAML::BeginSeq;
    for (const PointResidual& r : c.points) {
      out << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "group" << YAML::Value << r.group << YAML::Key << "point" << YAML::Value << r.point;
      out << YAML::Key << "observed_px" << YAML::Value;
      EmitSeq(out, {r.observed_px.x(), r.observed_px.y()});
      if (r.reprojected_px) {
        out << YAML::Key << "reprojected_px" << YAML::Value;
        EmitSeq(out, {r.reprojected_px->x(), r.reprojected_px->y()});
      }
      out << YAML::Key << "residual_px" << YAML::Value << r.residual_px;
      out << YAML::Key << "outlier" << YAML::Value << r.outlier << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "offsets" << YAML::Value << YAML::BeginMap;
  for (const GroupOffsetResult& o : result.offsets) {
    out << YAML::Key << o.group << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "offset_m" << YAML::Value;
    EmitSeq(out, {o.offset_m.x(), o.offset_m.y()});
    if (o.sigma_m) {
      out << YAML::Key << "sigma_m" << YAML::Value;
      EmitSeq(out, {o.sigma_m->x(), o.sigma_m->y()});
    }
    out << YAML::Key << "num_observations" << YAML::Value << o.num_observations << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (result.comparison.done) {
    const StartComparison& cmp = result.comparison;
    out << YAML::Key << "start_comparison" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "other_start" << YAML::Value << cmp.other_start;
    out << YAML::Key << "other_converged" << YAML::Value << cmp.other_converged;
    out << YAML::Key << "other_rms_px" << YAML::Value << cmp.other_rms_px;
    out << YAML::Key << "same_optimum" << YAML::Value << cmp.same_optimum;
    out << YAML::Key << "max_centre_difference_m" << YAML::Value << cmp.max_centre_difference_m;
    out << YAML::Key << "max_rotation_difference_deg" << YAML::Value << cmp.max_rotation_difference_deg;
    out << YAML::EndMap;
  }
  out << YAML::Key << "warnings" << YAML::Value << YAML::BeginSeq;
  for (const std::string& w : result.warnings) out << w;
  out << YAML::EndSeq << YAML::EndMap;
  stream << out.c_str() << "\n";
}

void WriteCalibrationReportYaml(const std::filesystem::path& path, const CalibrationResult& result) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteCalibrationReportYaml(out, result); });
}

}  // namespace mvtrack
