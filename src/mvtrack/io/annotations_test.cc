#include "mvtrack/io/annotations.h"

#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

const std::filesystem::path kRealAnnotations =
    std::filesystem::path(MVTRACK_SHARED_DIR) / "data/tsd-s028t01/s028t01.mocap.objecttracking.imageannotations.yaml";

TEST(ImageAnnotations, ReadsRealTsdFile) {
  const ImageAnnotations a = ReadImageAnnotations(kRealAnnotations);
  ASSERT_EQ(a.cameras.size(), 6u);
  const std::vector<std::string> names = {"table-side", "table-top", "back", "counter-top", "ceiling", "front"};
  int annotated = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(a.cameras[i].camera, names[i]);
    annotated += a.cameras[i].NumAnnotated();
  }
  EXPECT_EQ(annotated, 40);
  const CameraAnnotations* side = a.Find("table-side");
  ASSERT_NE(side, nullptr);
  ASSERT_EQ(side->points.size(), 9u);
  EXPECT_EQ(side->points[0].group, "counter");
  EXPECT_EQ(side->points[0].point, "ul");
  EXPECT_EQ(side->points[0].line, 3);
  ASSERT_TRUE(side->points[0].pixel.has_value());
  EXPECT_EQ(*side->points[0].pixel, Eigen::Vector2d(764, 196));
  EXPECT_EQ(side->points[1].point, "ur");
  EXPECT_FALSE(side->points[1].pixel.has_value());
  EXPECT_EQ(a.Find("spaceship"), nullptr);
}

TEST(ImageAnnotations, RoundTripKeepsValuesAndNulls) {
  const ImageAnnotations a = ReadImageAnnotations(kRealAnnotations);
  ImageAnnotations modified = a;
  modified.cameras[0].points[0].pixel = Eigen::Vector2d(764.123456789012, 1.0 / 3.0);
  std::stringstream ss;
  WriteImageAnnotations(ss, modified);
  const ImageAnnotations back = ReadImageAnnotations(ss, "roundtrip.yaml");
  ASSERT_EQ(back.cameras.size(), modified.cameras.size());
  for (size_t c = 0; c < back.cameras.size(); ++c) {
    EXPECT_EQ(back.cameras[c].camera, modified.cameras[c].camera);
    ASSERT_EQ(back.cameras[c].points.size(), modified.cameras[c].points.size());
    for (size_t p = 0; p < back.cameras[c].points.size(); ++p) {
      const auto& x = back.cameras[c].points[p];
      const auto& y = modified.cameras[c].points[p];
      EXPECT_EQ(x.group, y.group);
      EXPECT_EQ(x.point, y.point);
      ASSERT_EQ(x.pixel.has_value(), y.pixel.has_value());
      if (x.pixel) {
        EXPECT_EQ(*x.pixel, *y.pixel);  // exact: shortest round-trip digits
      }
    }
  }
}

TEST(ImageAnnotations, WritesFileAtomically) {
  const auto dir = std::filesystem::temp_directory_path() / "mvtrack_annotations_test";
  std::filesystem::remove_all(dir);
  ImageAnnotations a;
  a.cameras.push_back({"cam one", {{"table", "ul", Eigen::Vector2d(1.5, 2.5), 0}, {"table", "ur", std::nullopt, 0}}});
  WriteImageAnnotations(dir / "a.yaml", a);
  const ImageAnnotations back = ReadImageAnnotations(dir / "a.yaml");
  ASSERT_EQ(back.cameras.size(), 1u);
  EXPECT_EQ(back.cameras[0].camera, "cam one");
  EXPECT_EQ(back.cameras[0].NumAnnotated(), 1);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  std::filesystem::remove_all(dir);
}

struct BrokenInput {
  const char* name;
  const char* yaml;
  int line;              // expected line in the message; 0: no line expected
  const char* fragment;  // part of the message
};

TEST(ImageAnnotations, AMovingCamerasClicksArePerFrameAndRoundTrip) {
  // The same point in two frames is two clicks; a stationary camera's points have frame -1.
  std::istringstream in(
      "front:\n  table:\n    ul: [10, 20]\n"
      "pov:\n  1200:\n    table:\n      ul: [100.5, 200]\n      ur: null\n  45:\n    table:\n      ul: [300, 400]\n");
  const ImageAnnotations a = ReadImageAnnotations(in, "pov.yaml");
  ASSERT_EQ(a.cameras.size(), 2u);
  EXPECT_EQ(a.cameras[0].points[0].frame, -1);
  const CameraAnnotations& pov = a.cameras[1];
  ASSERT_EQ(pov.points.size(), 3u);
  EXPECT_EQ(pov.points[0].frame, 1200);
  EXPECT_EQ(pov.points[0].line, 7);
  EXPECT_EQ(*pov.points[0].pixel, Eigen::Vector2d(100.5, 200));
  EXPECT_FALSE(pov.points[1].pixel.has_value());
  EXPECT_EQ(pov.points[2].frame, 45);
  EXPECT_EQ(pov.points[2].point, "ul");
  std::stringstream ss;
  WriteImageAnnotations(ss, a);
  const ImageAnnotations back = ReadImageAnnotations(ss, "roundtrip.yaml");
  ASSERT_EQ(back.cameras[1].points.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.cameras[1].points[i].frame, pov.points[i].frame);
    EXPECT_EQ(back.cameras[1].points[i].pixel, pov.points[i].pixel);
  }
}

TEST(ImageAnnotations, BrokenInputsNameFileAndLine) {
  const std::vector<BrokenInput> cases = {
      {"empty file", "", 0, "empty file"},
      {"truncated", "cam:\n  table:\n    ul: [1, 2\n", -1, "invalid YAML"},
      {"wrong nesting: camera is a list", "cam:\n  - 1\n  - 2\n", 2, "cam"},
      {"wrong nesting: group is a pixel", "cam:\n  table: [1, 2]\n", 2, "cam.table"},
      {"string where a number belongs", "cam:\n  table:\n    ul: [12, abc]\n", 3, "cam.table.ul"},
      {"NaN", "cam:\n  table:\n    ul: [12, .nan]\n", 3, "finite"},
      {"pixel not a pair", "cam:\n  table:\n    ul: [1, 2, 3]\n", 3, "pair"},
      {"duplicate camera", "cam:\n  table:\n    ul: [1, 2]\ncam:\n  table:\n    ul: [1, 2]\n", 4, "twice"},
      {"top level is a list", "- cam\n", 1, "top level"},
      {"frames and groups mixed", "pov:\n  120:\n    table:\n      ul: [1, 2]\n  table:\n    ul: [1, 2]\n", 1, "mixes"},
      {"frame is a pixel", "pov:\n  120: [1, 2]\n", 2, "frame 120"},
      {"duplicate point in a frame", "pov:\n  120:\n    table:\n      ul: [1, 2]\n      ul: [3, 4]\n", 5,
       "listed twice"},
  };
  for (const auto& c : cases) {
    std::istringstream in(c.yaml);
    try {
      ReadImageAnnotations(in, "bad.imageannotations.yaml");
      ADD_FAILURE() << c.name << ": no error";
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), "bad.imageannotations.yaml") << c.name;
      EXPECT_NE(msg.find("bad.imageannotations.yaml"), std::string::npos) << c.name << ": " << msg;
      if (c.line > 0) {
        EXPECT_EQ(e.line(), c.line) << c.name << ": " << msg;
      }
      if (c.line < 0) {
        EXPECT_GT(e.line(), 0) << c.name << ": " << msg;
      }
      EXPECT_NE(msg.find(c.fragment), std::string::npos) << c.name << ": " << msg;
    }
  }
}

TEST(ImageAnnotations, MissingFileIsFileError) {
  EXPECT_THROW(ReadImageAnnotations(std::filesystem::path("/nonexistent/x.yaml")), FileError);
}

}  // namespace
}  // namespace mvtrack
