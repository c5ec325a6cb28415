#pragma once
// The only way the web apps turn a name from a request into a file path: the name must
// stay inside the served trial folder (no absolute path, no "..", no symlink that leads
// out), name a regular file, and be given as '/'-separated relative components.

#include <filesystem>
#include <string_view>

namespace mvtrack {

class TrialFileGuard {
 public:
  // Throws FileError when `trial_dir` is not a folder.
  explicit TrialFileGuard(const std::filesystem::path& trial_dir);

  const std::filesystem::path& root() const { return root_; }

  // The canonical path of `relative` inside the trial folder. Throws NotFoundError for a
  // name that is empty, absolute, has a ".." or "." component, a backslash or a NUL, leads
  // outside the folder after resolving symlinks, or is not an existing regular file.
  std::filesystem::path Resolve(std::string_view relative) const;

  // Whether `path` (any form) lies inside the trial folder after resolving symlinks.
  bool Contains(const std::filesystem::path& path) const;

 private:
  std::filesystem::path root_;  // canonical
};

}  // namespace mvtrack
