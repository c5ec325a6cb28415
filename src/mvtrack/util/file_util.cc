#include "mvtrack/util/file_util.h"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <signal.h>
#include <unistd.h>

#include "mvtrack/util/error.h"

namespace mvtrack {

namespace {

// The system's reason for the last failed write ("No space left on device", "File too large").
std::string WriteFailure(const std::filesystem::path& path) {
  const int err = errno;
  return err != 0 ? fmt::format("{}: write failed: {}", path.string(), std::strerror(err))
                  : fmt::format("{}: write failed", path.string());
}

// Whether `pid` names a live process. A killed process whose parent died too stays a zombie
// until something reaps it (in a container, often nothing does): a zombie writes no more.
bool ProcessIsRunning(pid_t pid) {
  if (::kill(pid, 0) != 0) return errno != ESRCH;
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string line;
  if (!std::getline(stat, line)) return true;
  // "pid (comm) S ...": the state follows the last ')' (comm may hold parentheses).
  const size_t close = line.rfind(')');
  return close == std::string::npos || close + 2 >= line.size() || (line[close + 2] != 'Z' && line[close + 2] != 'X');
}

// A process killed between writing and renaming leaves `.name.tmp<pid>`: removed by the next
// writer of the same file once no process of that pid is alive.
void RemoveStaleTemporaries(const std::filesystem::path& folder, const std::string& stem) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= stem.size() || name.compare(0, stem.size(), stem) != 0) continue;
    const std::string digits = name.substr(stem.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid != ::getpid() && !ProcessIsRunning(pid)) std::filesystem::remove(entry.path(), ec);
  }
}

}  // namespace

StagedFile::StagedFile(std::filesystem::path path) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  const fs::path parent = path_.has_parent_path() ? path_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw FileError(fmt::format("{}: cannot create folder: {}", parent.string(), ec.message()));
  // The pid makes concurrent writers (batch jobs) never share a temporary file.
  const std::string stem = fmt::format(".{}.tmp", path_.filename().string());
  tmp_ = parent / fmt::format("{}{}", stem, ::getpid());
  RemoveStaleTemporaries(parent, stem);
}

StagedFile::~StagedFile() {
  std::error_code ec;
  if (!tmp_.empty()) std::filesystem::remove(tmp_, ec);
}

void StagedFile::Write(const std::function<void(std::ostream&)>& write) {
  // The rename would replace a file the user made read-only (chmod a-w) whatever its mode:
  // refuse it as `cp` would. Root may write any file, so only a read-only mount stops root.
  errno = 0;
  if (::access(path_.c_str(), F_OK) == 0 && ::access(path_.c_str(), W_OK) != 0)
    throw FileError(fmt::format("{}: cannot replace: {}", path_.string(), std::strerror(errno)));
  std::ofstream out(tmp_, std::ios::binary | std::ios::trunc);
  if (!out) {
    const int err = errno;
    throw FileError(fmt::format("{}: cannot write: {} (creating the temporary file {} in {})", path_.string(),
                                std::strerror(err), tmp_.filename().string(), tmp_.parent_path().string()));
  }
  errno = 0;
  write(out);
  out.flush();
  if (!out) throw FileError(WriteFailure(path_));
  out.close();
  if (!out) throw FileError(WriteFailure(path_));
  written_ = true;
}

void StagedFile::Commit() {
  MVTRACK_CHECK_MSG(written_, "StagedFile::Commit before a successful Write: {}", path_.string());
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw FileError(fmt::format("{}: cannot rename into place: {}", path_.string(), ec.message()));
  tmp_.clear();
}

void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write) {
  StagedFile file(path);
  file.Write(write);
  file.Commit();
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

std::string ContentFingerprint(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace mvtrack
