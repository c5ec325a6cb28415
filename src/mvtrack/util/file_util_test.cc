#include "mvtrack/util/file_util.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  fs::path dir = fs::temp_directory_path() /
                 ("mvtrack_util_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(WriteFileAtomically, WritesAndReplaces) {
  const fs::path dir = TempDir();
  const fs::path file = dir / "sub" / "out.txt";
  WriteFileAtomically(file, [](std::ostream& out) { out << "first"; });
  EXPECT_EQ(ReadFileToString(file), "first");
  WriteFileAtomically(file, [](std::ostream& out) { out << "second"; });
  EXPECT_EQ(ReadFileToString(file), "second");
}

TEST(WriteFileAtomically, FailureKeepsOldFileAndLeavesNoTemporary) {
  const fs::path dir = TempDir();
  const fs::path file = dir / "out.txt";
  WriteFileAtomically(file, [](std::ostream& out) { out << "kept"; });
  EXPECT_THROW(WriteFileAtomically(file,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw DataError("boom");
                                   }),
               DataError);
  EXPECT_EQ(ReadFileToString(file), "kept");
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    (void)entry;
    ++n;
  }
  EXPECT_EQ(n, 1);
}

TEST(StagedFile, PairChangesTogetherOrNotAtAll) {
  const fs::path dir = TempDir();
  const fs::path yaml = dir / "a.yaml";
  const fs::path csv = dir / "a.csv";
  WriteFileAtomically(yaml, [](std::ostream& out) { out << "old yaml"; });
  WriteFileAtomically(csv, [](std::ostream& out) { out << "old csv"; });
  {
    StagedFile first(yaml);
    StagedFile second(csv);
    first.Write([](std::ostream& out) { out << "new yaml"; });
    EXPECT_THROW(second.Write([](std::ostream& out) {
                   out << "half";
                   throw DataError("disk full");
                 }),
                 DataError);
    // Neither is committed: both go out of scope here.
  }
  EXPECT_EQ(ReadFileToString(yaml), "old yaml");
  EXPECT_EQ(ReadFileToString(csv), "old csv");
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) n += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(n, 2) << "a temporary file was left behind";
  {
    StagedFile first(yaml);
    StagedFile second(csv);
    first.Write([](std::ostream& out) { out << "new yaml"; });
    second.Write([](std::ostream& out) { out << "new csv"; });
    EXPECT_EQ(ReadFileToString(yaml), "old yaml");  // nothing visible before the commit
    first.Commit();
    second.Commit();
  }
  EXPECT_EQ(ReadFileToString(yaml), "new yaml");
  EXPECT_EQ(ReadFileToString(csv), "new csv");
  EXPECT_THROW(StagedFile(dir / "b.txt").Commit(), InternalError);
}

TEST(WriteFileAtomically, RemovesTheTemporaryOfAKilledWriter) {
  const fs::path dir = TempDir();
  const fs::path dead = dir / ".out.txt.tmp999999999";  // beyond any pid_max: no such process
  const fs::path other = dir / ".other.txt.tmp999999999";
  std::ofstream(dead) << "half";
  std::ofstream(other) << "half";
  WriteFileAtomically(dir / "out.txt", [](std::ostream& out) { out << "whole"; });
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(other)) << "only the temporaries of the file being written are touched";
  EXPECT_EQ(ReadFileToString(dir / "out.txt"), "whole");
}

TEST(WriteFileAtomically, RemovesTheTemporaryOfAKilledWriterLeftAZombie) {
  // A writer killed with its parent stays a zombie until reaped (kill(pid, 0) still
  // succeeds): it writes no more, so its temporary goes too. A live writer's stays.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  for (int i = 0; i < 200 && ReadFileToString(fmt::format("/proc/{}/stat", child)).find(") Z") == std::string::npos; ++i)
    ::usleep(10000);
  const fs::path dir = TempDir();
  const fs::path zombie = dir / fmt::format(".out.txt.tmp{}", child);
  const fs::path alive = dir / fmt::format(".out.txt.tmp{}", ::getppid());
  std::ofstream(zombie) << "half";
  std::ofstream(alive) << "half";
  WriteFileAtomically(dir / "out.txt", [](std::ostream& out) { out << "whole"; });
  EXPECT_FALSE(fs::exists(zombie));
  EXPECT_TRUE(fs::exists(alive));
  ::waitpid(child, nullptr, 0);
}

TEST(StagedFile, ReadOnlyTargetIsNotReplaced) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes any file; reliability.faults checks this as user nobody";
  const fs::path dir = TempDir();
  const fs::path file = dir / "out.txt";
  WriteFileAtomically(file, [](std::ostream& out) { out << "kept"; });
  fs::permissions(file, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  try {
    WriteFileAtomically(file, [](std::ostream& out) { out << "new"; });
    ADD_FAILURE() << "replaced a read-only file";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": cannot replace: Permission denied");
  }
  EXPECT_EQ(ReadFileToString(file), "kept");
}

TEST(OpenForReading, MissingFileNamesThePath) {
  try {
    OpenForReading("/nonexistent/dir/file.yaml");
    FAIL() << "no throw";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/file.yaml"), std::string::npos);
  }
}

TEST(ContentFingerprint, IsFnv1a64) {
  EXPECT_EQ(ContentFingerprint(""), "cbf29ce484222325");
  EXPECT_EQ(ContentFingerprint("a"), "af63dc4c8601ec8c");
  EXPECT_NE(ContentFingerprint("model A"), ContentFingerprint("model B"));
}

}  // namespace
}  // namespace mvtrack
