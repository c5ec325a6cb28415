#include "mvtrack/util/file_util.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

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

TEST(OpenForReading, MissingFileNamesThePath) {
  try {
    OpenForReading("/nonexistent/dir/file.yaml");
    FAIL() << "no throw";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/file.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace mvtrack
