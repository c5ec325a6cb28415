#include "mvtrack/io/mot.h"

#include <sstream>

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

CameraDetections ReadMotText(const std::string& text, const MotReadOptions& options) {
  std::istringstream in(text);
  return ReadMotDetections(in, "cam.txt", options);
}

TEST(MotDetections, ReadsTopLeftBoxesAsCentresWithOneBasedFrames) {
  MotReadOptions options;
  options.class_name = "cup-coffee";
  const CameraDetections d = ReadMotText(
      "# MOT16 det.txt style\n"
      "1,-1,100,200,50,80,0.9,-1,-1,-1\n"
      "3,-1,10.5,20.25,4,6,0.25,-1,-1,-1\n"
      "\n"
      "1,-1,0,0,1280,720,1\n",
      options);
  ASSERT_EQ(d.class_names, std::vector<std::string>{"cup-coffee"});
  ASSERT_EQ(d.frames.size(), 3u);
  ASSERT_EQ(d.frames[0].size(), 2u);
  EXPECT_TRUE(d.frames[1].empty());
  ASSERT_EQ(d.frames[2].size(), 1u);
  EXPECT_DOUBLE_EQ(d.frames[0][0].x_centre_px, 125.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].y_centre_px, 240.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].width_px, 50.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].height_px, 80.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].confidence, 0.9);
  EXPECT_DOUBLE_EQ(d.frames[0][1].x_centre_px, 640.0);
  EXPECT_DOUBLE_EQ(d.frames[2][0].x_centre_px, 12.5);
  EXPECT_DOUBLE_EQ(d.frames[2][0].y_centre_px, 23.25);
  EXPECT_EQ(d.frames[2][0].class_id, 0);
}

TEST(MotDetections, RoundTripWithClassIndicesAndEmptyFrames) {
  CameraDetections original;
  original.class_names = {"plate", "fork", "utensil, salad"};
  original.frames.resize(5);
  original.frames[0].push_back({1, 378.714, 387.674, 41.3, 17.9, 0.87});
  original.frames[0].push_back({0, 1145.846, 641.467, 120.01, 60.5, 0.3333333333333333});
  original.frames[3].push_back({2, 0.1, 719.9, 0.2, 0.2, 1.0});
  std::stringstream ss;
  WriteMotDetections(ss, original);
  EXPECT_EQ(ss.str().substr(0, 2), "1,");
  MotReadOptions options;
  options.class_names = original.class_names;
  options.min_num_frames = 5;
  const CameraDetections back = ReadMotDetections(ss, "roundtrip.txt", options);
  ASSERT_EQ(back.frames.size(), original.frames.size());
  EXPECT_EQ(back.class_names, original.class_names);
  for (size_t f = 0; f < original.frames.size(); ++f) {
    ASSERT_EQ(back.frames[f].size(), original.frames[f].size()) << f;
    for (size_t i = 0; i < original.frames[f].size(); ++i) {
      const Detection& a = original.frames[f][i];
      const Detection& b = back.frames[f][i];
      EXPECT_EQ(a.class_id, b.class_id);
      EXPECT_NEAR(a.x_centre_px, b.x_centre_px, 1e-9);
      EXPECT_NEAR(a.y_centre_px, b.y_centre_px, 1e-9);
      EXPECT_DOUBLE_EQ(a.width_px, b.width_px);
      EXPECT_DOUBLE_EQ(a.height_px, b.height_px);
      EXPECT_DOUBLE_EQ(a.confidence, b.confidence);
    }
  }
}

TEST(MotDetections, BrokenInputsNameFileLineAndColumn) {
  struct Case {
    const char* text;
    const char* fragment;
  };
  const Case cases[] = {
      {"1,0,1,2,3\n", "expected 7 to 10"},
      {"1,0,1,2,3,4,0.5,-1,-1,-1,7\n", "got 11"},
      {"1,0,abc,2,3,4,0.5\n", "column 3 (bb_left): expected a number, got 'abc'"},
      {"1,0,nan,2,3,4,0.5\n", "column 3 (bb_left): expected a finite number"},
      {"0,0,1,2,3,4,0.5\n", "expected a 1-based frame number, got 0"},
      {"1.5,0,1,2,3,4,0.5\n", "column 1 (frame): expected an integer"},
      {"1,0,1,2,-3,4,0.5\n", "column 5 (bb_width): expected a non-negative size"},
      {"1,0,1,2,3,4,1.5\n", "column 7 (conf): expected a confidence in [0, 1]"},
      {"1,0,1,2,3,4,-0.1\n", "column 7 (conf)"},
      {"1,5,1,2,3,4,0.5\n", "column 2 (id): expected a class index in [0, 1]"},
      {"1,-1,1,2,3,4,0.5\n", "column 2 (id)"},
      {"1,0,1,,3,4,0.5\n", "column 4 (bb_top): expected a number, got ''"},
  };
  MotReadOptions options;
  options.class_names = {"a", "b"};
  for (const Case& c : cases) {
    try {
      ReadMotText(std::string("1,0,1,2,3,4,0.5\n") + c.text, options);
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("cam.txt:2:"), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), 2);
    }
  }
}

TEST(MotDetections, ClassOptionMustBeOneOrTheOther) {
  EXPECT_THROW(ReadMotText("1,-1,1,2,3,4,0.5\n", MotReadOptions{}), OptionError);
  MotReadOptions both;
  both.class_name = "x";
  both.class_names = {"x"};
  EXPECT_THROW(ReadMotText("1,-1,1,2,3,4,0.5\n", both), OptionError);
}

TEST(Mot3dTrajectories, OneBasedFramesAndIdsSortedByFrame) {
  std::vector<Tracklet> tracklets(2);
  tracklets[0].id = 0;
  tracklets[0].class_name = "plate";
  tracklets[0].points = {{4, Eigen::Vector3d(0.38, -1.6, 0.73), Eigen::Matrix3d::Identity(), 2},
                         {5, Eigen::Vector3d(0.5, -1.5, 0.75), Eigen::Matrix3d::Identity(), 0}};
  tracklets[1].id = 7;
  tracklets[1].points = {{0, Eigen::Vector3d(-1.66, 1.385, 0.74), Eigen::Matrix3d::Identity(), 3}};
  std::ostringstream out;
  WriteMot3dTrajectories(out, tracklets);
  EXPECT_EQ(out.str(),
            "1,8,-1,-1,-1,-1,1,-1.66,1.385,0.74\n"
            "5,1,-1,-1,-1,-1,1,0.38,-1.6,0.73\n"
            "6,1,-1,-1,-1,-1,0.5,0.5,-1.5,0.75\n");
}

}  // namespace
}  // namespace mvtrack
