#include "mvtrack/pipeline/batch.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

extern char** environ;

namespace mvtrack {

namespace fs = std::filesystem;

IndexRanges::IndexRanges(const std::string& spec) {
  static const std::regex kPart(R"(^\s*(\d+)\s*(?:-\s*(\d+)\s*)?$)");
  if (spec.find_first_not_of(" \t") == std::string::npos) return;  // empty: everything
  size_t start = 0;
  while (start <= spec.size()) {
    const size_t end = spec.find(',', start);
    const std::string part = spec.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::smatch m;
    if (!std::regex_match(part, m, kPart))
      throw OptionError(fmt::format("range '{}': expected numbers and ranges like 1-5,8", spec));
    const int lo = std::stoi(m[1]);
    const int hi = m[2].matched ? std::stoi(m[2]) : lo;
    if (hi < lo) throw OptionError(fmt::format("range '{}': {} is after {}", spec, lo, hi));
    ranges_.emplace_back(lo, hi);
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

bool IndexRanges::Contains(int index) const {
  if (ranges_.empty()) return true;
  return std::any_of(ranges_.begin(), ranges_.end(),
                     [index](const auto& r) { return index >= r.first && index <= r.second; });
}

namespace {

std::optional<DatasetTrial> TrialInFolder(const fs::path& dir) {
  static const std::regex kPrefix(R"(^s(\d{3})t(\d{2})\.)");
  std::set<std::string> prefixes;
  DatasetTrial t;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (std::regex_search(name, m, kPrefix)) {
      prefixes.insert(name.substr(0, 7));
      t.session = std::stoi(m[1]);
      t.trial = std::stoi(m[2]);
    }
  }
  if (prefixes.size() != 1) return std::nullopt;
  t.dir = dir;
  t.prefix = *prefixes.begin();
  return t;
}

}  // namespace

std::vector<DatasetTrial> SelectDatasetTrials(const std::filesystem::path& root, const std::string& sessions,
                                              const std::string& trials) {
  std::vector<DatasetTrial> found = FindDatasetTrials(root, IndexRanges(sessions), IndexRanges(trials));
  if (found.empty())
    throw DataError(fmt::format("{}: no trials found (expected <session>/<trial>/sSSStTT.* files)", root.string()));
  return found;
}

std::vector<DatasetTrial> FindDatasetTrials(const fs::path& root, const IndexRanges& sessions,
                                            const IndexRanges& trials) {
  if (!fs::is_directory(root)) throw FileError(fmt::format("{}: not a folder", root.string()));
  std::vector<DatasetTrial> out;
  const auto consider = [&](const fs::path& dir) {
    const auto t = TrialInFolder(dir);
    if (t && sessions.Contains(t->session) && trials.Contains(t->trial)) out.push_back(*t);
    return t.has_value();
  };
  if (consider(root)) return out;
  for (const auto& level1 : fs::directory_iterator(root)) {
    if (!level1.is_directory() || level1.path().filename().string().starts_with(".")) continue;
    if (consider(level1.path())) continue;
    for (const auto& level2 : fs::directory_iterator(level1.path()))
      if (level2.is_directory()) consider(level2.path());
  }
  std::sort(out.begin(), out.end(), [](const DatasetTrial& a, const DatasetTrial& b) {
    return std::tie(a.session, a.trial, a.dir) < std::tie(b.session, b.trial, b.dir);
  });
  return out;
}

void BatchOptions::Check() const {
  MVTRACK_CHECK_OPTION(jobs >= 1 && jobs <= 256, "batch: --jobs must be in 1..256 (got {})", jobs);
}

namespace {

pid_t SpawnRun(const DatasetTrial& trial, const BatchOptions& options, const fs::path& exe,
               const fs::path& log_path) {
  std::vector<std::string> args = {exe.string(), "--quiet", "run", trial.dir.string()};
  if (!options.config_path.empty()) args.insert(args.end(), {"--config", options.config_path});
  if (options.force) args.push_back("--force");
  args.insert(args.end(), options.extra_run_args.begin(), options.extra_run_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  fs::create_directories(log_path.parent_path());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw FileError(fmt::format("{}: cannot start: {}", exe.string(), std::strerror(rc)));
  return pid;
}

std::string LastErrorLine(const fs::path& log_path) {
  std::ifstream in(log_path);
  std::string line, last_error, last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error") != std::string::npos) last_error = line;
  }
  return last_error.empty() ? last : last_error;
}

}  // namespace

std::vector<BatchTrialResult> RunBatch(const std::vector<DatasetTrial>& trials, const BatchOptions& options,
                                       const fs::path& mvtrack_exe) {
  options.Check();
  std::vector<BatchTrialResult> results(trials.size());
  std::map<pid_t, std::pair<size_t, Timer>> running;
  size_t next = 0, done = 0;
  ProgressReporter progress("batch", static_cast<int64_t>(trials.size()), "trials", 0.0);
  while (done < trials.size()) {
    while (next < trials.size() && static_cast<int>(running.size()) < options.jobs) {
      BatchTrialResult& r = results[next];
      r.trial = trials[next];
      r.log_path = trials[next].dir / ".mvtrack" / "run.log";
      const pid_t pid = SpawnRun(trials[next], options, mvtrack_exe, r.log_path);
      running.emplace(pid, std::make_pair(next, Timer()));
      MVTRACK_LOG_DEBUG("batch: started {} (pid {})", trials[next].prefix, pid);
      ++next;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw InternalError(fmt::format("batch: waitpid failed: {}", std::strerror(errno)));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    BatchTrialResult& r = results[it->second.first];
    r.seconds = it->second.second.ElapsedSeconds();
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.ok = r.exit_code == 0;
    if (!r.ok) {
      r.error = LastErrorLine(r.log_path);
      MVTRACK_LOG_WARN("batch: {} failed (exit {}): {}", r.trial.prefix, r.exit_code, r.error);
    }
    running.erase(it);
    progress.Update(static_cast<int64_t>(++done));
  }
  progress.Finish();
  return results;
}

}  // namespace mvtrack
