#include "mvtrack/util/timer.h"

#include <cmath>

#include "mvtrack/util/logging.h"

namespace mvtrack {

ProgressReporter::ProgressReporter(std::string label, int64_t total, std::string unit,
                                   double interval_s)
    : label_(std::move(label)), total_(total), unit_(std::move(unit)), interval_s_(interval_s) {}

void ProgressReporter::Update(int64_t done) {
  done_ = done;
  const double t = timer_.ElapsedSeconds();
  if (t - last_report_s_ < interval_s_) return;
  last_report_s_ = t;
  const double rate = t > 0 ? static_cast<double>(done_) / t : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
  const int eta_s = static_cast<int>(std::lround(eta));
  MVTRACK_LOG_INFO("{}: {}/{} {} ({:.0f}%) {:.1f} {}/s ETA {:02d}:{:02d}", label_, done_, total_,
                   unit_, total_ > 0 ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0,
                   rate, unit_, eta_s / 60, eta_s % 60);
}

void ProgressReporter::Finish() {
  if (finished_) return;
  finished_ = true;
  const double t = timer_.ElapsedSeconds();
  MVTRACK_LOG_INFO("{}: {} {} in {:.2f} s ({:.1f} {}/s)", label_, done_, unit_, t,
                   t > 0 ? static_cast<double>(done_) / t : 0.0, unit_);
}

}  // namespace mvtrack
