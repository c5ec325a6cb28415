#include "mvtrack/pipeline/batch.h"
#include "mvtrack/pipeline/batch_summary.h"
#include "mvtrack/pipeline/stage_stamp.h"

#include <fstream>

#include <sstream>

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

// One folder per test: ctest runs the tests of this file as parallel processes.
fs::path MakeDataset() {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path root =
      fs::temp_directory_path() / fmt::format("mvtrack_batch_test_{}_{}", test->test_suite_name(), test->name());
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

TEST(SummarizeTrialFolders, ReadsRecordedStagesAndNamesTheMissingOutput) {
  const fs::path root = MakeDataset();
  const fs::path done = root / "s001" / "t01";
  for (const char* suffix : {"mocap.objecttracking.cameraposes.yaml", "mocap.objecttracking.cam1.yolodetections.yaml",
                             "mocap.objecttracking.3dtrajetories.yaml", "evaluation.json"})
    std::ofstream(done / (std::string("s001t01.") + suffix)) << "x";
  std::ofstream(done / "groundtruth.csv") << "x";
  std::ofstream(done / "s001t01.evaluation.json") << R"({"overall": {"mota": 0.875, "idf1": null, "within_95_share": 0.93}})";
  WriteStageSummary(done, "calibrate", {{"cameras", "6"}, {"rms_px", "1.250"}, {"seconds", "0.5"}});
  WriteStageSummary(done, "track", {{"cameras", "5"}, {"frames", "300"}, {"tracklets", "3"}, {"class:cup", "2"},
                                    {"class:plate", "1"}, {"seconds", "1.25"}, {"detected:cam1", "0.9000"},
                                    {"detected:cam2", "0.6000"}, {"detected:cam3", "0.8000"},
                                    {"speed_p95_m_per_s", "1.500"}, {"accelerations_m_per_s2", "0.4300"},
                                    {"persistent_error_px", "2.500"}});
  const auto rows = SummarizeTrialFolders(FindDatasetTrials(root, IndexRanges("1"), IndexRanges()));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].status, "ok") << rows[0].error;
  EXPECT_DOUBLE_EQ(rows[0].seconds, 1.75);
  EXPECT_EQ(rows[0].cameras_used, 5);
  EXPECT_DOUBLE_EQ(rows[0].calibration_rms_px.value(), 1.25);
  EXPECT_EQ(rows[0].frames, 300);
  EXPECT_EQ(rows[0].tracklets, 3);
  EXPECT_EQ(rows[0].tracklets_per_class.at("cup"), 2);
  EXPECT_DOUBLE_EQ(rows[0].mota.value(), 0.875);
  EXPECT_FALSE(rows[0].idf1.has_value());
  // What the sequence showed: the camera that detected least, the speeds, the accelerations.
  EXPECT_DOUBLE_EQ(rows[0].detection_probability_min.value(), 0.6);
  EXPECT_EQ(rows[0].camera_detecting_least, "cam2");
  EXPECT_DOUBLE_EQ(rows[0].speed_p95_m_per_s.value(), 1.5);
  EXPECT_DOUBLE_EQ(rows[0].accelerations_m_per_s2.value(), 0.43);
  EXPECT_DOUBLE_EQ(rows[0].persistent_error_px.value(), 2.5);
  EXPECT_DOUBLE_EQ(rows[0].within_95_share.value(), 0.93);
  std::ostringstream csv;
  WriteBatchSummaryCsv(csv, rows);
  EXPECT_NE(csv.str().find("mota,idf1,detection_probability_min,camera_detecting_least,speed_p95_m_per_s,"
                           "accelerations_m_per_s2,persistent_error_px,within_95_share,error"),
            std::string::npos)
      << csv.str();
  EXPECT_NE(csv.str().find(",0.8750,,0.6000,cam2,1.5000,0.4300,2.5000,0.9300,"), std::string::npos) << csv.str();
  // s001t02 has annotations only: its poses are the first missing output.
  EXPECT_EQ(rows[1].status, "incomplete");
  EXPECT_EQ(rows[1].error, "missing s001t02.mocap.objecttracking.cameraposes.yaml");
  EXPECT_FALSE(rows[1].tracklets.has_value());
}

}  // namespace
}  // namespace mvtrack
