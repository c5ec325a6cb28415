#include "mvtrack/ui/trial_file_guard.h"

#include <string>
#include <system_error>

#include "mvtrack/ui/web_server.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

bool HasBadComponent(std::string_view relative) {
  size_t start = 0;
  while (start <= relative.size()) {
    const size_t end = std::min(relative.find('/', start), relative.size());
    const std::string_view part = relative.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

TrialFileGuard::TrialFileGuard(const std::filesystem::path& trial_dir) {
  std::error_code error;
  if (!std::filesystem::is_directory(trial_dir, error))
    throw FileError(trial_dir.string() + ": not a folder");
  root_ = std::filesystem::canonical(trial_dir, error);
  if (error) throw FileError(trial_dir.string() + ": " + error.message());
}

bool TrialFileGuard::Contains(const std::filesystem::path& path) const {
  std::error_code error;
  const auto resolved = std::filesystem::weakly_canonical(path, error);
  if (error) return false;
  const auto relative = resolved.lexically_relative(root_);
  return !relative.empty() && *relative.begin() != ".." && !relative.is_absolute();
}

std::filesystem::path TrialFileGuard::Resolve(std::string_view relative) const {
  const std::string name(relative);
  if (relative.empty() || relative.front() == '/' || relative.find('\\') != std::string_view::npos ||
      relative.find('\0') != std::string_view::npos || HasBadComponent(relative))
    throw NotFoundError("not a file of the trial: '" + name + "'");
  const std::filesystem::path candidate = root_ / std::filesystem::path(name);
  std::error_code error;
  const auto resolved = std::filesystem::canonical(candidate, error);
  if (error || !Contains(resolved) || !std::filesystem::is_regular_file(resolved, error))
    throw NotFoundError("not a file of the trial: '" + name + "'");
  return resolved;
}

}  // namespace mvtrack
