#include "mvtrack/io/trial.h"

#include <fstream>

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

TEST(DiscoverTrial, FindsRealAnnotations) {
  const fs::path dir = fs::path(MVTRACK_SHARED_DIR) / "data" / "tsd-s028t01";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not present";
  const TrialFiles t = DiscoverTrial(dir);
  EXPECT_EQ(t.prefix, "s028t01");
  ASSERT_TRUE(t.annotations.has_value());
  EXPECT_EQ(t.annotations->filename(), "s028t01.mocap.objecttracking.imageannotations.yaml");
  EXPECT_TRUE(MissingForCalibration(t).empty());
  EXPECT_EQ(MissingForTracking(t).size(), 2u);
}

TEST(DiscoverTrial, FindsCamerasAndRejectsMixedTrials) {
  const fs::path dir = fs::temp_directory_path() / "mvtrack_trial_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* name : {"s001t02.video.back.data.mp4", "s001t02.video.front.data.mp4",
                           "s001t02.mocap.objecttracking.back.yolodetections.yaml"})
    std::ofstream(dir / name) << "x";
  TrialFiles t = DiscoverTrial(dir);
  EXPECT_EQ(t.prefix, "s001t02");
  EXPECT_EQ(t.videos.size(), 2u);
  EXPECT_EQ(t.detections.count("back"), 1u);
  EXPECT_EQ(t.DetectionsPath("front").filename(), "s001t02.mocap.objecttracking.front.yolodetections.yaml");
  std::ofstream(dir / "s001t03.video.back.data.mp4") << "x";
  EXPECT_THROW(DiscoverTrial(dir), DataError);
  EXPECT_THROW(DiscoverTrial(dir / "nope"), FileError);
  EXPECT_EQ(TrialPrefix(28, 1), "s028t01");
}

}  // namespace
}  // namespace mvtrack
