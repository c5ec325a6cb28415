#include "mvtrack/detection/detection_checkpoint.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

constexpr char kMagic[] = "mvtrack-detections-checkpoint 1 ";

// The system's reason for the last failed open or write ("Read-only file system").
std::string SystemReason() { return errno != 0 ? std::strerror(errno) : "I/O error"; }

std::string Hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%a", v);
  return buf;
}

bool ReadDouble(std::istringstream& in, double* v) {
  std::string token;
  if (!(in >> token)) return false;
  char* end = nullptr;
  *v = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size();
}

// One record, or false when the line is incomplete or malformed.
bool ParseRecord(const std::string& line, CheckpointFrame* record) {
  std::istringstream in(line);
  int n = 0;
  if (!(in >> record->frame >> n) || record->frame < 0 || n < 0) return false;
  record->detections.assign(n, {});
  for (FrameDetection& d : record->detections) {
    if (!(in >> d.class_id) || !ReadDouble(in, &d.x_centre_px) || !ReadDouble(in, &d.y_centre_px) ||
        !ReadDouble(in, &d.width_px) || !ReadDouble(in, &d.height_px) || !ReadDouble(in, &d.confidence))
      return false;
  }
  std::string end;
  return (in >> end) && end == ";" && !(in >> end);
}

std::string FormatRecord(const CheckpointFrame& r) {
  std::string s = std::to_string(r.frame) + " " + std::to_string(r.detections.size());
  for (const FrameDetection& d : r.detections) {
    s += " " + std::to_string(d.class_id) + " " + Hex(d.x_centre_px) + " " + Hex(d.y_centre_px) +
         " " + Hex(d.width_px) + " " + Hex(d.height_px) + " " + Hex(d.confidence);
  }
  return s + " ;\n";
}

}  // namespace

std::vector<CheckpointFrame> ReadDetectionCheckpoint(const std::filesystem::path& path,
                                                     const std::string& settings) {
  std::vector<CheckpointFrame> records;
  std::ifstream in(path);
  if (!in) return records;
  std::string line;
  if (!std::getline(in, line) || line != kMagic + settings) {
    MVTRACK_LOG_WARN("{}: written with other settings or unreadable; starting this camera again",
                     path.string());
    return records;
  }
  while (std::getline(in, line)) {
    CheckpointFrame r;
    if (in.eof() || !ParseRecord(line, &r)) break;  // a cut last line (no newline) is dropped
    if (!records.empty() && r.frame <= records.back().frame) break;
    records.push_back(std::move(r));
  }
  return records;
}

std::string ReadDetectionCheckpointSettings(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  const std::string magic = kMagic;
  if (!in || !std::getline(in, line) || line.rfind(magic, 0) != 0) return "";
  return line.substr(magic.size());
}

DetectionCheckpointWriter::DetectionCheckpointWriter(const std::filesystem::path& path,
                                                     const std::string& settings,
                                                     const std::vector<CheckpointFrame>& records)
    : path_(path) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw FileError(fmt::format("{}: cannot write: {}", tmp.string(), SystemReason()));
    out << kMagic << settings << "\n";
    for (const CheckpointFrame& r : records) out << FormatRecord(r);
    out.flush();
    if (!out) throw FileError(fmt::format("{}: write failed: {}", tmp.string(), SystemReason()));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw FileError(fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
  errno = 0;
  out_.open(path, std::ios::app);
  if (!out_) throw FileError(fmt::format("{}: cannot open for appending: {}", path.string(), SystemReason()));
}

void DetectionCheckpointWriter::Append(const CheckpointFrame& record) { out_ << FormatRecord(record); }

void DetectionCheckpointWriter::Flush() {
  errno = 0;
  out_.flush();
  if (!out_) throw FileError(fmt::format("{}: write failed: {}", path_.string(), SystemReason()));
}

}  // namespace mvtrack
