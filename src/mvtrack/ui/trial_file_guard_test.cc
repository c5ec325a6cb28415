#include "mvtrack/ui/trial_file_guard.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mvtrack/ui/web_server.h"

namespace mvtrack {
namespace {

TEST(TrialFileGuard, ResolvesOnlyFilesInsideTheTrial) {
  const auto root = std::filesystem::temp_directory_path() / "mvtrack_guard_test";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root / "trial" / "sub");
  std::ofstream(root / "trial" / "a.yaml") << "a";
  std::ofstream(root / "trial" / "sub" / "b.yaml") << "b";
  std::ofstream(root / "secret.txt") << "secret";
  std::filesystem::create_symlink(root / "secret.txt", root / "trial" / "escape.txt");
  std::filesystem::create_symlink(root / "trial" / "a.yaml", root / "trial" / "inside.yaml");
  const TrialFileGuard guard(root / "trial");

  EXPECT_EQ(guard.Resolve("a.yaml"), std::filesystem::canonical(root / "trial" / "a.yaml"));
  EXPECT_EQ(guard.Resolve("sub/b.yaml").filename(), "b.yaml");
  EXPECT_EQ(guard.Resolve("inside.yaml").filename(), "a.yaml");
  std::filesystem::create_directories(root / "outside");
  std::ofstream(root / "outside" / "c.yaml") << "c";
  std::filesystem::create_symlink(root / "outside", root / "trial" / "out");
  for (const std::string& bad : std::vector<std::string>{
           "../secret.txt", "sub/../a.yaml", "./a.yaml", "/etc/passwd", (root / "trial" / "a.yaml").string(),
           "escape.txt", "out/c.yaml", "sub", "", "missing.yaml", "sub//b.yaml", "sub/b.yaml/", "sub/./b.yaml",
           "sub\\b.yaml", "..\\secret.txt", std::string("a.yaml\0.png", 10), std::string("\0", 1),
           "%2e%2e/secret.txt", "..", "."})
    EXPECT_THROW(guard.Resolve(bad), NotFoundError) << bad;
  EXPECT_FALSE(guard.Contains(root / "secret.txt"));
  EXPECT_FALSE(guard.Contains(root / "trial" / "out" / "c.yaml"));
  EXPECT_TRUE(guard.Contains(root / "trial" / "sub" / "b.yaml"));
  EXPECT_THROW(TrialFileGuard(root / "secret.txt"), FileError);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace mvtrack
