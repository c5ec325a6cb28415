#include "mvtrack/util/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace mvtrack {
namespace {

// Logs go to stderr so stdout stays clean for tables and --json output.
std::shared_ptr<spdlog::logger> MakeLogger() {
  auto logger = spdlog::stderr_color_mt("mvtrack");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  return logger;
}

LogLevel g_level = LogLevel::kInfo;

}  // namespace

void SetLogLevel(LogLevel level) {
  static const auto logger = [] {
    auto l = MakeLogger();
    spdlog::set_default_logger(l);
    return l;
  }();
  g_level = level;
  switch (level) {
    case LogLevel::kDebug: logger->set_level(spdlog::level::debug); break;
    case LogLevel::kInfo: logger->set_level(spdlog::level::info); break;
    case LogLevel::kWarning: logger->set_level(spdlog::level::warn); break;
    case LogLevel::kError: logger->set_level(spdlog::level::err); break;
    case LogLevel::kOff: logger->set_level(spdlog::level::off); break;
  }
}

LogLevel GetLogLevel() { return g_level; }

}  // namespace mvtrack
