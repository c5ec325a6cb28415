#include "mvtrack/pipeline/stage_stamp.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mvtrack/io/yaml_util.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {

namespace fs = std::filesystem;

std::string StageFingerprint(const std::string& stage, const std::string& options_text,
                             const std::vector<fs::path>& inputs) {
  std::string out = fmt::format("stage: {}\nversion: {}\noptions: |\n", stage, MVTRACK_VERSION_STRING);
  size_t start = 0;
  while (start < options_text.size()) {
    const size_t end = options_text.find('\n', start);
    out += "  " + options_text.substr(start, end == std::string::npos ? std::string::npos : end - start) + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  out += "inputs:\n";
  for (const auto& p : inputs) {
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (ec) {
      out += fmt::format("  - {{path: '{}', missing: true}}\n", p.string());
      continue;
    }
    const auto mtime = fs::last_write_time(p, ec).time_since_epoch().count();
    out += fmt::format("  - {{path: '{}', size: {}, mtime: {}}}\n", p.string(), size, mtime);
  }
  return out;
}

fs::path StampPath(const fs::path& trial_dir, const std::string& stage) {
  return trial_dir / ".mvtrack" / (stage + ".stamp");
}

bool StageIsUpToDate(const fs::path& trial_dir, const std::string& stage, const std::string& fingerprint,
                     const std::vector<fs::path>& outputs) {
  for (const auto& o : outputs)
    if (!fs::exists(o)) return false;
  const fs::path stamp = StampPath(trial_dir, stage);
  if (!fs::exists(stamp)) return false;
  return ReadFileToString(stamp) == fingerprint;
}

void WriteStageStamp(const fs::path& trial_dir, const std::string& stage, const std::string& fingerprint) {
  WriteFileAtomically(StampPath(trial_dir, stage), [&](std::ostream& out) { out << fingerprint; });
}

void RemoveStageStamp(const fs::path& trial_dir, const std::string& stage) {
  std::error_code ec;
  fs::remove(StampPath(trial_dir, stage), ec);
}

fs::path StageSummaryPath(const fs::path& trial_dir, const std::string& stage) {
  return trial_dir / ".mvtrack" / (stage + ".summary.yaml");
}

void WriteStageSummary(const fs::path& trial_dir, const std::string& stage, const StageSummary& summary) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  for (const auto& [k, v] : summary) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  WriteFileAtomically(StageSummaryPath(trial_dir, stage), [&](std::ostream& out) { out << e.c_str() << "\n"; });
}

StageSummary ReadStageSummary(const fs::path& trial_dir, const std::string& stage) {
  StageSummary out;
  const fs::path path = StageSummaryPath(trial_dir, stage);
  if (!fs::exists(path)) return out;
  const YAML::Node node = LoadYamlDocument(ReadFileToString(path), path.string());
  if (!node.IsMap()) return out;
  for (const auto& kv : node) out[kv.first.Scalar()] = kv.second.Scalar();
  return out;
}

void RemoveStageSummary(const fs::path& trial_dir, const std::string& stage) {
  std::error_code ec;
  fs::remove(StageSummaryPath(trial_dir, stage), ec);
}

}  // namespace mvtrack
