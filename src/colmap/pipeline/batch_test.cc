#include "colmap/pipeline/batch.h"

#include <fstream>

#include <gtest/gtest.h>

#include "colmap/util/error.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

fs::path MakeDataset() {
  const fs::path root = fs::temp_directory_path() / "mvtrack_batch_test";
  fs::remove_all(root);
  for (const auto& [session, trial] : std::vector<std::pair<int, int>>{{1, 1}, {1, 2}, {2, 1}, {3, 4}}) {
    const fs::path dir = root / fmt::format("s{:03d}", session) / fmt::format("t{:02d}", trial);
    fs::create_directories(dir);
    std::ofstream(dir / fmt::format("s{:03d}t{:02d}.mocap.objecttracking.imageannotations.yaml", session, trial))
        << "x";
  }
  fs::create_directories(root / "notes");
  return root;
}

TEST(IndexRanges, ParsesAndRejects) {
  const IndexRanges r("1-3, 7,10-11");
  EXPECT_TRUE(r.Contains(1));
  EXPECT_TRUE(r.Contains(3));
  EXPECT_FALSE(r.Contains(4));
  EXPECT_TRUE(r.Contains(7));
  EXPECT_TRUE(r.Contains(11));
  EXPECT_TRUE(IndexRanges().Contains(99));
  EXPECT_TRUE(IndexRanges("").Contains(99));
  EXPECT_THROW(IndexRanges("3-1"), OptionError);
  EXPECT_THROW(IndexRanges("a"), OptionError);
  EXPECT_THROW(IndexRanges("1,,2"), OptionError);
}

TEST(FindDatasetTrials, SelectsSessionsAndTrialsInOrder) {
  const fs::path root = MakeDataset();
  const auto all = FindDatasetTrials(root, IndexRanges(), IndexRanges());
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].prefix, "s001t01");
  EXPECT_EQ(all[3].prefix, "s003t04");
  const auto some = FindDatasetTrials(root, IndexRanges("1-2"), IndexRanges("1"));
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[1].prefix, "s002t01");
  EXPECT_THROW(FindDatasetTrials(root / "missing", IndexRanges(), IndexRanges()), FileError);
}

TEST(RunBatch, OneFailingTrialDoesNotStopTheOthers) {
  const fs::path root = MakeDataset();
  // A stand-in for mvtrack: fails for session 2, succeeds otherwise.
  const fs::path exe = root / "fake_mvtrack.sh";
  std::ofstream(exe) << "#!/bin/sh\ncase \"$3\" in *s002*) echo 'mvtrack: error: broken file' >&2; exit 1;; esac\n"
                        "echo ran \"$3\"\nexit 0\n";
  fs::permissions(exe, fs::perms::owner_all);
  BatchOptions options;
  options.jobs = 2;
  const auto trials = FindDatasetTrials(root, IndexRanges(), IndexRanges());
  const auto results = RunBatch(trials, options, exe);
  ASSERT_EQ(results.size(), 4u);
  int ok = 0;
  for (const auto& r : results) {
    if (r.trial.session == 2) {
      EXPECT_FALSE(r.ok);
      EXPECT_EQ(r.exit_code, 1);
      EXPECT_NE(r.error.find("broken file"), std::string::npos) << r.error;
    } else {
      EXPECT_TRUE(r.ok) << r.trial.prefix;
      ++ok;
    }
    EXPECT_TRUE(fs::exists(r.log_path));
  }
  EXPECT_EQ(ok, 3);
}

}  // namespace
}  // namespace mvtrack
