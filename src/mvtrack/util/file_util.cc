#include "mvtrack/util/file_util.h"

#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "mvtrack/util/error.h"

namespace mvtrack {

void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw FileError(fmt::format("{}: cannot create folder: {}", parent.string(), ec.message()));
  // The pid makes concurrent writers (batch jobs) never share a temporary file.
  const fs::path tmp = parent / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw FileError(fmt::format("{}: cannot open for writing", tmp.string()));
      write(out);
      out.flush();
      if (!out) throw FileError(fmt::format("{}: write failed", path.string()));
    }
    fs::rename(tmp, path, ec);
    if (ec) throw FileError(fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

std::ifstream OpenForReading(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!std::filesystem::exists(path)) throw FileError(fmt::format("{}: no such file", path.string()));
    throw FileError(fmt::format("{}: cannot open for reading", path.string()));
  }
  return in;
}

std::string ReadFileToString(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace mvtrack
