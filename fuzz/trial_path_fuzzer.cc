// libFuzzer harness: TrialFileGuard, the only way the web apps turn a name from a request into
// a file. The input is the name. A scratch trial folder (per process) holds a.yaml, sub/b.yaml,
// a link to a.yaml, a link to a secret beside the folder and a link to a folder outside it.
// Whatever Resolve lets through must be a regular file inside the trial folder reached without
// "..", ".", an absolute path, a backslash or a NUL; anything else must be NotFoundError.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "fuzz_harness.h"
#include "mvtrack/ui/trial_file_guard.h"
#include "mvtrack/ui/web_server.h"

namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path root;
  fs::path trial;
};

Scratch MakeScratch() {
  Scratch s;
  s.root = fs::temp_directory_path() / ("mvtrack_fuzz_guard_" + std::to_string(getpid()));
  s.trial = s.root / "trial";
  fs::remove_all(s.root);
  fs::create_directories(s.trial / "sub");
  fs::create_directories(s.root / "outside");
  std::ofstream(s.trial / "a.yaml") << "a";
  std::ofstream(s.trial / "sub" / "b.yaml") << "b";
  std::ofstream(s.root / "secret.txt") << "secret";
  std::ofstream(s.root / "outside" / "c.yaml") << "c";
  fs::create_symlink(s.trial / "a.yaml", s.trial / "inside.yaml");
  fs::create_symlink(s.root / "secret.txt", s.trial / "escape.txt");
  fs::create_symlink(s.root / "outside", s.trial / "out");
  return s;
}

bool HasDotComponent(const std::string& name) {
  size_t start = 0;
  while (start <= name.size()) {
    const size_t end = std::min(name.find('/', start), name.size());
    const std::string part = name.substr(start, end - start);
    if (part == "." || part == ".." || part.empty()) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

void FuzzOne(const std::string& bytes) {
  static const Scratch scratch = MakeScratch();
  static const mvtrack::TrialFileGuard guard(scratch.trial);
  guard.Contains(fs::path(bytes));  // must not throw for any name
  const fs::path resolved = guard.Resolve(bytes);  // NotFoundError is the expected refusal
  const std::string root = guard.root().string() + "/";
  MVTRACK_CHECK(resolved.string().rfind(root, 0) == 0);
  MVTRACK_CHECK(fs::is_regular_file(resolved));
  MVTRACK_CHECK(guard.Contains(resolved));
  MVTRACK_CHECK(!bytes.empty() && bytes.front() != '/' && !HasDotComponent(bytes));
  MVTRACK_CHECK(bytes.find('\\') == std::string::npos && bytes.find('\0') == std::string::npos);
  MVTRACK_CHECK(resolved.filename() != "secret.txt" && resolved.filename() != "c.yaml");
}
