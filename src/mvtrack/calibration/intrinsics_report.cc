#include "mvtrack/calibration/intrinsics_report.h"

#include <ostream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

constexpr const char* kParameterNames[6] = {"fx", "fy", "cx", "cy", "k1", "k2"};

std::array<double, 6> Values(const Intrinsics& k) { return {k.fx, k.fy, k.cx, k.cy, k.k1, k.k2}; }

}  // namespace

std::string FormatIntrinsicsRefinementReport(const IntrinsicsRefinementResult& result) {
  std::string s = fmt::format("Intrinsics refinement over {} trials: {} of {} cameras refined, RMS {:.3f} -> {:.3f} px\n",
                              result.trials.size(), result.NumRefined(), result.cameras.size(), result.rms_before_px,
                              result.rms_after_px);
  for (const CameraIntrinsicsRefinement& c : result.cameras) {
    s += fmt::format("\n  {}: {} trials, {} points", c.camera, c.num_trials, c.num_points);
    if (!c.refined) {
      s += fmt::format(", KEPT ({})\n", c.held_reason);
      continue;
    }
    s += "\n";
    const auto before = Values(c.before), after = Values(c.after);
    for (int k = 0; k < 6; ++k) {
      const int decimals = k < 4 ? 2 : 5;
      if ((*c.sigma)[k] == 0.0)
        s += fmt::format("    {:<3} {:>11.{}f}  (held)\n", kParameterNames[k], before[k], decimals);
      else
        s += fmt::format("    {:<3} {:>11.{}f} -> {:>11.{}f} ± {:.{}f}\n", kParameterNames[k], before[k], decimals,
                         after[k], decimals, (*c.sigma)[k], decimals);
    }
  }
  s += "\n  RMS per trial (px, before -> after):\n";
  for (const TrialRefinement& t : result.trials)
    s += fmt::format("    {:<12} {} cameras, {:3} points  {:6.3f} -> {:6.3f}\n", t.name, t.num_cameras, t.num_points,
                     t.rms_before_px, t.rms_after_px);
  if (!result.warnings.empty()) s += "\n  Warnings:\n";
  for (const std::string& w : result.warnings) s += "    - " + w + "\n";
  return s;
}

void WriteIntrinsicsRefinementReportYaml(std::ostream& stream, const IntrinsicsRefinementResult& result) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "num_trials" << YAML::Value << result.trials.size();
  out << YAML::Key << "num_refined" << YAML::Value << result.NumRefined();
  out << YAML::Key << "rms_before_px" << YAML::Value << result.rms_before_px;
  out << YAML::Key << "rms_after_px" << YAML::Value << result.rms_after_px;
  out << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  for (const CameraIntrinsicsRefinement& c : result.cameras) {
    out << YAML::Key << c.camera << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "refined" << YAML::Value << c.refined;
    out << YAML::Key << "num_trials" << YAML::Value << c.num_trials;
    out << YAML::Key << "num_points" << YAML::Value << c.num_points;
    if (!c.refined) out << YAML::Key << "kept_reason" << YAML::Value << c.held_reason;
    const auto before = Values(c.before), after = Values(c.after);
    for (int k = 0; k < 6; ++k) {
      out << YAML::Key << kParameterNames[k] << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "before" << YAML::Value << before[k] << YAML::Key << "after" << YAML::Value << after[k];
      if (c.sigma) out << YAML::Key << "sigma" << YAML::Value << (*c.sigma)[k];
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "trials" << YAML::Value << YAML::BeginSeq;
  for (const TrialRefinement& t : result.trials)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << t.name << YAML::Key << "cameras"
        << YAML::Value << t.num_cameras << YAML::Key << "points" << YAML::Value << t.num_points << YAML::Key
        << "rms_before_px" << YAML::Value << t.rms_before_px << YAML::Key << "rms_after_px" << YAML::Value
        << t.rms_after_px << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::Key << "warnings" << YAML::Value << YAML::BeginSeq;
  for (const std::string& w : result.warnings) out << w;
  out << YAML::EndSeq << YAML::EndMap;
  stream << out.c_str() << "\n";
}

void WriteIntrinsicsRefinementReportYaml(const std::filesystem::path& path, const IntrinsicsRefinementResult& result) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteIntrinsicsRefinementReportYaml(out, result); });
}

}  // namespace mvtrack
