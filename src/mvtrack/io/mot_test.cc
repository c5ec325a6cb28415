#include "mvtrack/io/mot.h"

#include <cmath>
#include <limits>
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

TEST(MotDetections, WhitespaceSeparatedWithMinusOneConfidenceAsMotWritesThem) {
  // MOT's own gt.txt/det.txt convention: -1 for "not given"; some files are space-separated.
  MotReadOptions options;
  options.class_name = "person";
  const CameraDetections d = ReadMotText(
      "1 -1 100 200 50 80 -1 -1 -1 -1\n"
      "2\t-1\t10\t20\t4\t6\t0.75\n"
      "2,-1,0,0,2,2,-1\n",
      options);
  ASSERT_EQ(d.frames.size(), 2u);
  ASSERT_EQ(d.frames[0].size(), 1u);
  EXPECT_DOUBLE_EQ(d.frames[0][0].x_centre_px, 125.0);
  EXPECT_DOUBLE_EQ(d.frames[0][0].confidence, 1.0);
  ASSERT_EQ(d.frames[1].size(), 2u);
  EXPECT_DOUBLE_EQ(d.frames[1][0].y_centre_px, 23.0);
  EXPECT_DOUBLE_EQ(d.frames[1][0].confidence, 0.75);
  EXPECT_DOUBLE_EQ(d.frames[1][1].confidence, 1.0);
  // Whitespace lines are checked like comma lines.
  try {
    ReadMotText("1 -1 100 200 50 80 -1\n1 -1 100 abc 50 80 -1\n", options);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("column 4 (bb_top): expected a number, got 'abc'"), std::string::npos)
        << e.what();
  }
}

TEST(Mot3dRows, ReadsCmcCentroidFilesWithExtraColumns) {
  // The layout of CMC's GT_J_*_WORLD_CENTROID.txt: 13 whitespace-separated fields.
  std::istringstream in(
      "1 1 -1 -1 -1 -1 -1 2.17256 0.55355 0.82115 0.53290 0.53290 0.82115\n"
      "2 1 -1 -1 -1 -1 -1 2.28427 0.55215 0.82115 0.53290 0.53290 0.82115\n"
      "1 2 -1 -1 -1 -1 0.5 4 1 0.9 0.5 0.5 0.9\n");
  const std::vector<Mot3dRow> rows = ReadMot3dRows(in, "GT.txt", Mot3dReadOptions());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].frame, 0);
  EXPECT_EQ(rows[1].frame, 1);
  EXPECT_EQ(rows[2].id, 2);
  EXPECT_DOUBLE_EQ(rows[0].confidence, 1.0);
  EXPECT_DOUBLE_EQ(rows[1].position.x(), 2.28427);
  const std::vector<Tracklet> tracklets = Mot3dRowsToTracklets(rows, "person", "GT.txt");
  ASSERT_EQ(tracklets.size(), 2u);
  EXPECT_EQ(tracklets[0].id, 0);
  EXPECT_EQ(tracklets[0].class_name, "person");
  ASSERT_EQ(tracklets[0].points.size(), 2u);
  EXPECT_EQ(tracklets[0].points[1].frame, 1);
  EXPECT_EQ(tracklets[0].points[0].num_cameras, 1);
  EXPECT_EQ(tracklets[1].points[0].num_cameras, 0);  // confidence 0.5: predicted only
}

TEST(Mot3dRows, WriterOutputReadsBackInCentimetres) {
  std::vector<Tracklet> tracklets(1);
  tracklets[0].id = 3;
  tracklets[0].class_name = "plate";
  tracklets[0].points = {{2, Eigen::Vector3d(0.38, -1.6, 0.73), Eigen::Matrix3d::Identity(), 2}};
  std::stringstream ss;
  WriteMot3dTrajectories(ss, tracklets);
  Mot3dReadOptions cm;
  cm.metres_per_unit = 0.01;
  const std::vector<Tracklet> back = Mot3dRowsToTracklets(ReadMot3dRows(ss, "t.txt", cm), "plate", "t.txt");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].id, 3);
  EXPECT_EQ(back[0].points[0].frame, 2);
  EXPECT_NEAR(back[0].points[0].position_in_world.y(), -0.016, 1e-15);
}

TEST(Mot3dRows, BrokenInputsNameFileLineAndColumn) {
  const std::pair<const char*, const char*> cases[] = {
      {"1 1 -1 -1 -1 -1 -1 2 0.5\n", "expected at least 10"},
      {"0 1 -1 -1 -1 -1 -1 2 0.5 0.8\n", "expected a 1-based frame number, got 0"},
      {"1 -2 -1 -1 -1 -1 -1 2 0.5 0.8\n", "column 2 (id): expected an object id >= 0"},
      {"1 1 -1 -1 -1 -1 -1 2 inf 0.8\n", "column 9 (y): expected a finite number"},
      {"1 1 -1 -1 -1 -1 2 2 0.5 0.8\n", "column 7 (conf)"},
  };
  for (const auto& [text, fragment] : cases) {
    std::istringstream in(std::string("# header\n") + text);
    try {
      ReadMot3dRows(in, "GT.txt", Mot3dReadOptions());
      ADD_FAILURE() << "no error for " << text;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.line(), 2) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  std::istringstream twice("1 1 -1 -1 -1 -1 -1 2 0.5 0.8\n1 1 -1 -1 -1 -1 -1 2 0.5 0.8\n");
  EXPECT_THROW(Mot3dRowsToTracklets(ReadMot3dRows(twice, "GT.txt", Mot3dReadOptions()), "person", "GT.txt"),
               DataError);
}

TEST(MotWriters, RefuseNonFiniteValuesNamingTrackletAndFrame) {
  std::vector<Tracklet> tracklets(1);
  tracklets[0].id = 4;
  tracklets[0].class_name = "person";
  tracklets[0].points = {{7, Eigen::Vector3d(1, 2, 3), Eigen::Matrix3d::Identity(), 2},
                         {9, Eigen::Vector3d(1, std::nan(""), 3), Eigen::Matrix3d::Identity(), 2}};
  std::ostringstream out;
  try {
    WriteMot3dTrajectories(out, tracklets);
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("tracklet 4 (person), frame 9: non-finite position"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(out.str().empty());
  CameraDetections detections;
  detections.class_names = {"person"};
  detections.frames.resize(3);
  detections.frames[2].push_back({0, 10, std::numeric_limits<double>::infinity(), 5, 5, 0.9});
  std::ostringstream det_out;
  try {
    WriteMotDetections(det_out, detections);
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2, detection 0: non-finite"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(det_out.str().empty());
}

}  // namespace
}  // namespace mvtrack
