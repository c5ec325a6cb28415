#include "mvtrack/pipeline/stage_stamp.h"

#include <chrono>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

TEST(StageStamp, UpToDateOnlyWhileInputsOptionsAndOutputsMatch) {
  const fs::path dir = fs::temp_directory_path() / "mvtrack_stamp_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path in = dir / "in.yaml", out = dir / "out.yaml";
  std::ofstream(in) << "a";
  std::ofstream(out) << "b";
  const std::string fp = StageFingerprint("track", "min_confidence: 0.5", {in});
  EXPECT_FALSE(StageIsUpToDate(dir, "track", fp, {out}));
  WriteStageStamp(dir, "track", fp);
  EXPECT_TRUE(StageIsUpToDate(dir, "track", fp, {out}));
  // Other options: stale.
  EXPECT_FALSE(StageIsUpToDate(dir, "track", StageFingerprint("track", "min_confidence: 0.4", {in}), {out}));
  // Changed input: stale.
  std::ofstream(in) << "longer content";
  EXPECT_FALSE(StageIsUpToDate(dir, "track", StageFingerprint("track", "min_confidence: 0.5", {in}), {out}));
  // Missing output: stale.
  const std::string fp2 = StageFingerprint("track", "min_confidence: 0.5", {in});
  WriteStageStamp(dir, "track", fp2);
  EXPECT_TRUE(StageIsUpToDate(dir, "track", fp2, {out}));
  fs::remove(out);
  EXPECT_FALSE(StageIsUpToDate(dir, "track", fp2, {out}));
  // An input that appears later makes the stamp stale.
  const std::string fp3 = StageFingerprint("track", "", {dir / "later.yaml"});
  std::ofstream(dir / "later.yaml") << "x";
  EXPECT_NE(fp3, StageFingerprint("track", "", {dir / "later.yaml"}));
  RemoveStageStamp(dir, "track");
  EXPECT_FALSE(fs::exists(StampPath(dir, "track")));
}

}  // namespace
}  // namespace mvtrack
