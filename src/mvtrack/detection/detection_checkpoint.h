#pragma once
// The resumable sidecar of a detection run: an append-only text file of one record per
// processed frame, flushed every few seconds. Doubles are written as hexadecimal floats so
// a resumed run reproduces an uninterrupted one bit for bit. A record ends with ';', so a
// line cut by a crash is recognised and dropped.
//
//   mvtrack-detections-checkpoint 1 <settings>
//   <frame> <n> (<class> <cx> <cy> <w> <h> <conf>){n} ;

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mvtrack/detection/detector.h"

namespace mvtrack {

struct CheckpointFrame {
  int frame = 0;
  std::vector<FrameDetection> detections;
};

// The complete records of `path` when its header matches `settings`; empty (and the
// file is to be restarted) when absent or written with other settings.
std::vector<CheckpointFrame> ReadDetectionCheckpoint(const std::filesystem::path& path,
                                                     const std::string& settings);

// The settings in `path`'s header; empty when there is no such file or no header.
std::string ReadDetectionCheckpointSettings(const std::filesystem::path& path);

class DetectionCheckpointWriter {
 public:
  // Rewrites `path` with the header and `records` (dropping any partial tail), then
  // appends; so a resumed file never keeps a cut line in the middle.
  DetectionCheckpointWriter(const std::filesystem::path& path, const std::string& settings,
                            const std::vector<CheckpointFrame>& records);
  void Append(const CheckpointFrame& record);
  // Flushes to the OS (survives a kill of the process).
  void Flush();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace mvtrack
