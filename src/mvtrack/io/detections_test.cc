#include "mvtrack/io/detections.h"

#include <filesystem>
#include <functional>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

CameraDetections RandomDetections(int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> px(0.0, 1280.0), conf(0.0, 1.0);
  std::uniform_int_distribution<int> count(0, 4), cls(0, 3);
  CameraDetections d;
  for (const char* name : {"plate", "utensil, pasta", "salt/sugar", "cup-coffee"}) d.InternClass(name);
  d.frames.resize(frames);
  for (auto& frame : d.frames) {
    const int n = count(rng);
    for (int i = 0; i < n; ++i) frame.push_back({cls(rng), px(rng), px(rng), px(rng) / 10, px(rng) / 10, conf(rng)});
  }
  return d;
}

void ExpectSameDetections(const CameraDetections& a, const CameraDetections& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t f = 0; f < a.frames.size(); ++f) {
    ASSERT_EQ(a.frames[f].size(), b.frames[f].size()) << "frame " << f;
    for (size_t i = 0; i < a.frames[f].size(); ++i) {
      const Detection& x = a.frames[f][i];
      const Detection& y = b.frames[f][i];
      EXPECT_EQ(a.class_names[x.class_id], b.class_names[y.class_id]);
      // Exact: the writer prints the shortest digits that read back as the same double.
      EXPECT_EQ(x.x_centre_px, y.x_centre_px);
      EXPECT_EQ(x.y_centre_px, y.y_centre_px);
      EXPECT_EQ(x.width_px, y.width_px);
      EXPECT_EQ(x.height_px, y.height_px);
      EXPECT_EQ(x.confidence, y.confidence);
    }
  }
}

TEST(TsdDetections, ReadsPyYamlBlockLayoutWithUnsortedKeys) {
  // PyYAML sorts keys as strings ('10' before '2') and writes block lists.
  std::istringstream in(R"('0':
- - plate
  - - 612.5
    - 300.25
    - 80
    - 40.0
  - 0.91
- - utensil, pasta
  - [10, 20, 3.5e+1, 4]
  - 1
'10': []
'2':
- [salt, [1.0, 2.0, 3.0, 4.0], 0.5]
)");
  const CameraDetections d = ReadTsdDetections(in, "cam.yolodetections.yaml");
  ASSERT_EQ(d.frames.size(), 11u);
  EXPECT_EQ(d.NumDetections(), 3u);
  ASSERT_EQ(d.frames[0].size(), 2u);
  EXPECT_TRUE(d.frames[1].empty());
  EXPECT_TRUE(d.frames[10].empty());
  const Detection& a = d.frames[0][0];
  EXPECT_EQ(d.class_names[a.class_id], "plate");
  EXPECT_EQ(a.x_centre_px, 612.5);
  EXPECT_EQ(a.y_centre_px, 300.25);
  EXPECT_EQ(a.width_px, 80.0);
  EXPECT_EQ(a.height_px, 40.0);
  EXPECT_EQ(a.confidence, 0.91);
  EXPECT_EQ(d.class_names[d.frames[0][1].class_id], "utensil, pasta");
  EXPECT_EQ(d.frames[0][1].width_px, 35.0);
  EXPECT_EQ(d.FindClass("salt"), d.frames[2][0].class_id);
  EXPECT_EQ(d.FindClass("spoon"), -1);
}

// The warnings logged while `read` runs.
std::string LoggedWarnings(const std::function<void()>& read) {
  std::ostringstream log;
  const auto previous = spdlog::default_logger();
  auto logger = std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
  logger->set_pattern("%v");
  spdlog::set_default_logger(logger);
  read();
  spdlog::set_default_logger(previous);
  return log.str();
}

TEST(TsdDetections, FramesInStringOrderReadAsNumbersWithoutAWarning) {
  // Frames 0..11 as PyYAML writes them: '0', '1', '10', '11', '2', …, '9'.
  std::string text;
  for (const char* key : {"0", "1", "10", "11", "2", "3", "4", "5", "6", "7", "8", "9"})
    text += fmt::format("'{}':\n- [plate, [{}.0, 1.0, 2.0, 2.0], 0.5]\n", key, key);
  std::istringstream in(text);
  CameraDetections d;
  EXPECT_EQ(LoggedWarnings([&] { d = ReadTsdDetections(in, "cam.yolodetections.yaml"); }), "");
  ASSERT_EQ(d.frames.size(), 12u);
  for (int f = 0; f < 12; ++f) {
    ASSERT_EQ(d.frames[f].size(), 1u) << f;
    EXPECT_EQ(d.frames[f][0].x_centre_px, f) << "frame " << f << " holds another frame's detection";
  }
}

TEST(TsdDetections, FramesNotListedAreEmptyAndSaidSo) {
  std::istringstream in("'0': []\n'1': []\n'5':\n- [plate, [1, 1, 2, 2], 0.5]\n'2': []\n'9': []\n");
  CameraDetections d;
  const std::string log = LoggedWarnings([&] { d = ReadTsdDetections(in, "cam.yolodetections.yaml"); });
  EXPECT_EQ(log, "cam.yolodetections.yaml: 5 of 10 frames are not listed (3-4, 6-8); read as frames without "
                 "detections\n");
  ASSERT_EQ(d.frames.size(), 10u);
  EXPECT_EQ(d.NumDetections(), 1u);
  EXPECT_EQ(d.frames[5].size(), 1u);
}

TEST(TsdDetections, RoundTripKeepsEveryFrameAndExactNumbers) {
  CameraDetections d = RandomDetections(300, 7);
  d.frames.resize(320);  // trailing empty frames must survive
  d.frames[0].push_back({0, 1e-7, 1e22, 0.0, 1e-300, 1.0});
  std::stringstream ss;
  WriteTsdDetections(ss, d);
  EXPECT_NE(ss.str().find("'319': []"), std::string::npos);
  const CameraDetections back = ReadTsdDetections(ss, "roundtrip");
  ExpectSameDetections(d, back);
}

TEST(TsdDetections, FileRoundTripIsAtomic) {
  const auto dir = std::filesystem::temp_directory_path() / "mvtrack_detections_test";
  std::filesystem::remove_all(dir);
  const CameraDetections d = RandomDetections(50, 3);
  WriteTsdDetections(dir / "a.yolodetections.yaml", d);
  ExpectSameDetections(d, ReadTsdDetections(dir / "a.yolodetections.yaml"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  std::filesystem::remove_all(dir);
}

TEST(TsdDetections, EmptyMapIsNoFrames) {
  std::istringstream in("{}\n");
  EXPECT_TRUE(ReadTsdDetections(in, "empty").frames.empty());
  std::stringstream ss;
  WriteTsdDetections(ss, CameraDetections{});
  EXPECT_TRUE(ReadTsdDetections(ss, "written").frames.empty());
}

struct BrokenInput {
  const char* name;
  std::string yaml;
  int line;              // expected line; -1: any line > 0; 0: no line
  const char* fragment;  // part of the message
};

std::string Truncated() {
  std::stringstream ss;
  WriteTsdDetections(ss, RandomDetections(40, 11));
  const std::string full = ss.str();
  return full.substr(0, full.size() * 2 / 3 + 5);
}

TEST(TsdDetections, BrokenInputsNameFileAndLine) {
  const std::vector<BrokenInput> cases = {
      {"empty file", "", 0, "empty file"},
      {"comments only", "# nothing\n", 0, "empty file"},
      {"truncated file", Truncated(), -1, "invalid YAML"},
      {"truncated after a key", "'0': []\n'1':\n", 2, "frame '1': expected a list of detections"},
      {"top level is a list", "- [plate, [1, 2, 3, 4], 0.5]\n", 1, "top level"},
      {"wrong nesting: box is a number", "'0':\n- [plate, 5, 0.5]\n", 2, "box"},
      {"wrong nesting: frame is a map", "'0':\n  plate: [1, 2, 3, 4]\n", 2, "frame '0'"},
      {"box with 3 numbers", "'0':\n- [plate, [1, 2, 3], 0.5]\n", 2, "box h"},
      {"box with 5 numbers", "'0':\n- [plate, [1, 2, 3, 4, 5], 0.5]\n", 2, "4 numbers"},
      {"string where a number belongs", "'0': []\n'1':\n- [plate, [1, abc, 3, 4], 0.5]\n", 3, "y_centre"},
      {"quoted number", "'0':\n- [plate, [1, '2', 3, 4], 0.5]\n", 2, "the string '2'"},
      {"NaN", "'0':\n- [plate, [.nan, 2, 3, 4], 0.5]\n", 2, "finite"},
      {"nan spelled plainly", "'0':\n- [plate, [nan, 2, 3, 4], 0.5]\n", 2, "finite"},
      {"infinity", "'0':\n- [plate, [1, 2, 3, 4], .inf]\n", 2, "finite"},
      {"negative confidence", "'0': []\n'1': []\n'2':\n- [plate, [1, 2, 3, 4], -0.1]\n", 4, "confidence"},
      {"confidence above 1", "'0':\n- [plate, [1, 2, 3, 4], 1.5]\n", 2, "[0, 1]"},
      {"negative width", "'0':\n- [plate, [1, 2, -3, 4], 0.5]\n", 2, "non-negative width"},
      {"negative frame key", "'-1': []\n", 1, "non-negative"},
      {"non-numeric frame key", "'first': []\n", 1, "frame index"},
      {"duplicate frame key", "'0': []\n'1': []\n'0': []\n", 3, "listed twice (first at line 1)"},
      {"missing confidence", "'0':\n- [plate, [1, 2, 3, 4]]\n", 2, "confidence"},
      {"null class", "'0':\n- [~, [1, 2, 3, 4], 0.5]\n", 2, "class name"},
      {"two documents", "'0': []\n---\n'1': []\n", 2, "second YAML document"},
  };
  for (const auto& c : cases) {
    std::istringstream in(c.yaml);
    try {
      ReadTsdDetections(in, "bad.yolodetections.yaml");
      ADD_FAILURE() << c.name << ": no error";
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), "bad.yolodetections.yaml") << c.name;
      EXPECT_EQ(msg.rfind("bad.yolodetections.yaml", 0), 0u) << c.name << ": " << msg;
      if (c.line > 0) {
        EXPECT_EQ(e.line(), c.line) << c.name << ": " << msg;
      } else if (c.line < 0) {
        EXPECT_GT(e.line(), 0) << c.name << ": " << msg;
      }
      EXPECT_NE(msg.find(c.fragment), std::string::npos) << c.name << ": " << msg;
    }
  }
}

TEST(TsdDetections, MissingFileIsFileError) {
  EXPECT_THROW(ReadTsdDetections(std::filesystem::path("/nonexistent/cam.yolodetections.yaml")), FileError);
}

}  // namespace
}  // namespace mvtrack
