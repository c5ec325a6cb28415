#pragma once
// The one logging facade of the library. The library never prints to stdout; it logs here
// (spdlog, to stderr) and returns reports. The CLI sets the level from -v / --quiet.

#include <spdlog/spdlog.h>

namespace mvtrack {

enum class LogLevel { kDebug, kInfo, kWarning, kError, kOff };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();

}  // namespace mvtrack

#define MVTRACK_LOG_DEBUG(...) ::spdlog::debug(__VA_ARGS__)
#define MVTRACK_LOG_INFO(...) ::spdlog::info(__VA_ARGS__)
#define MVTRACK_LOG_WARN(...) ::spdlog::warn(__VA_ARGS__)
#define MVTRACK_LOG_ERROR(...) ::spdlog::error(__VA_ARGS__)
