#include "mvtrack/io/ultralytics_labels.h"

#include <fstream>

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

class UltralyticsLabels : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mvtrack_ultra_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "labels");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void Write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  UltralyticsImportOptions Options() const {
    UltralyticsImportOptions o;
    o.class_names = {"plate", "cup-coffee", "fork"};
    o.image_width_px = 1280;
    o.image_height_px = 720;
    return o;
  }
  std::filesystem::path dir_;
};

TEST_F(UltralyticsLabels, NormalisedBoxesBecomePixelsAndFileNumbersFrames) {
  Write("labels/video.front_1.txt", "1 0.5 0.5 0.1 0.2 0.91\n0 0.25 0.75 0.05 0.05 0.4\n");
  Write("labels/video.front_4.txt", "2 0.2957 0.53843 0.0323 0.0249 0.6627\n");
  Write("labels/notes.md", "ignored: not a label file");
  const CameraDetections d = ReadUltralyticsLabels(dir_ / "labels", Options());
  ASSERT_EQ(d.frames.size(), 4u);  // numbers 1..4 → frames 0..3
  ASSERT_EQ(d.frames[0].size(), 2u);
  EXPECT_TRUE(d.frames[1].empty());
  EXPECT_TRUE(d.frames[2].empty());
  ASSERT_EQ(d.frames[3].size(), 1u);
  EXPECT_EQ(d.frames[0][0].class_id, 1);
  EXPECT_DOUBLE_EQ(d.frames[0][0].x_centre_px, 640.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].y_centre_px, 360.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].width_px, 128.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].height_px, 144.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].confidence, 0.91);
  EXPECT_DOUBLE_EQ(d.frames[0][1].x_centre_px, 320.0);
  EXPECT_DOUBLE_EQ(d.frames[0][1].y_centre_px, 540.0);
  EXPECT_NEAR(d.frames[3][0].x_centre_px, 378.496, 1e-9);
  EXPECT_NEAR(d.frames[3][0].y_centre_px, 387.6696, 1e-9);
  EXPECT_EQ(d.class_names[2], "fork");
}

TEST_F(UltralyticsLabels, StemChoiceFirstFrameNumberAndMinFrames) {
  Write("labels/a_0.txt", "0 0.5 0.5 0.1 0.1 0.5\n");
  Write("labels/a_2.txt", "0 0.5 0.5 0.1 0.1 0.5\n");
  Write("labels/b_1.txt", "1 0.5 0.5 0.1 0.1 0.5\n");
  EXPECT_THROW(ReadUltralyticsLabels(dir_ / "labels", Options()), DataError);
  UltralyticsImportOptions o = Options();
  o.stem = "a_";
  o.first_frame_number = 0;
  o.min_num_frames = 10;
  const CameraDetections d = ReadUltralyticsLabels(dir_ / "labels", o);
  EXPECT_EQ(d.frames.size(), 10u);
  EXPECT_EQ(d.frames[0].size(), 1u);
  EXPECT_EQ(d.frames[2].size(), 1u);
  o.stem = "c_";
  EXPECT_THROW(ReadUltralyticsLabels(dir_ / "labels", o), FileError);
  EXPECT_THROW(ReadUltralyticsLabels(dir_ / "nonexistent", Options()), FileError);
  o.stem = "a_";
  o.first_frame_number = 1;  // a_0 is below it
  EXPECT_THROW(ReadUltralyticsLabels(dir_ / "labels", o), ParseError);
}

TEST_F(UltralyticsLabels, BrokenLinesNameFileLineAndColumn) {
  struct Case {
    const char* line;
    const char* fragment;
  };
  const Case cases[] = {
      {"0 0.5 0.5 0.1 0.1", "expected 6 fields"},
      {"0 0.5 0.5 0.1 0.1 0.5 0.3", "got 7"},
      {"3 0.5 0.5 0.1 0.1 0.5", "column 1 (cls): expected a class index in [0, 2]"},
      {"x 0.5 0.5 0.1 0.1 0.5", "column 1 (cls): expected a number, got 'x'"},
      {"0 nan 0.5 0.1 0.1 0.5", "column 2 (cx): expected a finite number"},
      {"0 640 360 0.1 0.1 0.5", "column 2 (cx): expected a coordinate normalised"},
      {"0 0.5 0.5 -0.1 0.1 0.5", "column 4 (w): expected a non-negative size"},
      {"0 0.5 0.5 0.1 0.1 1.2", "column 6 (conf)"},
  };
  for (const Case& c : cases) {
    Write("labels/v_1.txt", std::string("0 0.5 0.5 0.1 0.1 0.5\n") + c.line + "\n");
    try {
      ReadUltralyticsLabels(dir_ / "labels", Options());
      ADD_FAILURE() << "no error for " << c.line;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("v_1.txt:2:"), std::string::npos) << e.what();
    }
  }
}

TEST_F(UltralyticsLabels, NamesFilesAsLinesYamlListAndYamlMap) {
  Write("names.txt", "plate\ncup-coffee\nutensil, salad\n\n");
  EXPECT_EQ(ReadClassNames(dir_ / "names.txt"), (std::vector<std::string>{"plate", "cup-coffee", "utensil, salad"}));
  Write("list.yaml", "path: ../datasets\nnames: [plate, 'utensil, salad']\n");
  EXPECT_EQ(ReadClassNames(dir_ / "list.yaml"), (std::vector<std::string>{"plate", "utensil, salad"}));
  Write("map.yaml", "names:\n  1: fork\n  0: plate\n  2: knife\n");
  EXPECT_EQ(ReadClassNames(dir_ / "map.yaml"), (std::vector<std::string>{"plate", "fork", "knife"}));
  WriteClassNames(dir_ / "out.names", {"a b", "c"});
  EXPECT_EQ(ReadClassNames(dir_ / "out.names"), (std::vector<std::string>{"a b", "c"}));

  Write("gap.yaml", "names:\n  0: plate\n  2: knife\n");
  EXPECT_THROW(ReadClassNames(dir_ / "gap.yaml"), ParseError);
  Write("dup.txt", "plate\nplate\n");
  EXPECT_THROW(ReadClassNames(dir_ / "dup.txt"), ParseError);
  Write("blank.txt", "plate\n\nfork\n");
  EXPECT_THROW(ReadClassNames(dir_ / "blank.txt"), ParseError);
  Write("nonames.yaml", "nc: 3\n");
  EXPECT_THROW(ReadClassNames(dir_ / "nonames.yaml"), ParseError);
  EXPECT_THROW(ReadClassNames(dir_ / "missing.txt"), FileError);
}

}  // namespace
}  // namespace mvtrack
