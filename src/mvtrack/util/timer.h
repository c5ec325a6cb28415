#pragma once
// Wall-clock timing and progress reporting (frames/s, ETA) through the log facade.

#include <chrono>
#include <cstdint>
#include <string>

namespace mvtrack {

class Timer {
 public:
  Timer() : start_(std::chrono::steady_clock::now()) {}
  void Restart() { start_ = std::chrono::steady_clock::now(); }
  double ElapsedSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Logs "<label>: done/total (pct) rate unit/s ETA mm:ss" at most every `interval_s` seconds
// and once at the end. Cheap enough to call once per frame.
class ProgressReporter {
 public:
  ProgressReporter(std::string label, int64_t total, std::string unit = "frames",
                   double interval_s = 2.0);
  // Reports that `done` items are complete.
  void Update(int64_t done);
  // Logs the final line (total, rate, elapsed).
  void Finish();

 private:
  std::string label_;
  int64_t total_;
  std::string unit_;
  double interval_s_;
  double last_report_s_ = 0.0;
  int64_t done_ = 0;
  bool finished_ = false;
  Timer timer_;
};

}  // namespace mvtrack
