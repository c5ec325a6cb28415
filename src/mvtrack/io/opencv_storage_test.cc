// Our FileStorage parser against OpenCV's own: files written by cv::FileStorage (the honest
// reference, in each flavour) must read as the tree OpenCV reads from them; malformed files
// must give ParseErrors naming the file and line.

#include "mvtrack/io/opencv_storage.h"

#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "mvtrack/io/opencv_matrix.h"
#include "mvtrack/io/wildtrack_xml_test_data.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using Kind = StorageNode::Kind;

// A file with every kind of node a calibration uses, as OpenCV writes it.
std::string WrittenByOpenCv(int format) {
  cv::FileStorage fs(".txt", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | format);
  fs << "image_width" << 1920 << "scale" << 1.0 / 3.0 << "tiny" << -2.5e-300;
  fs << "not_a_number" << std::numeric_limits<double>::quiet_NaN();
  fs << "camera_name" << "cam 1" << "digits" << "123" << "plain" << "CVLab1";
  fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 1743.4478759765625, 0, 934.52020263671875, 0, 1735.15661621,
                            444.39877319335938, 0, 0, 1);
  fs << "distortion_coefficients" << (cv::Mat_<float>(1, 5) << 0.1f, -0.25f, 1e-3f, 0, 3.3f);
  fs << "ids" << (cv::Mat_<int>(2, 2) << 1, -2, 300, 4);
  fs << "one" << (cv::Mat_<double>(1, 1) << 2.5);
  fs << "list" << "[" << 1 << 2.5 << "a b" << "]";
  fs << "cameras" << "[" << "{" << "camera_name" << "a" << "rvec" << "[" << 0.1 << 0.2 << 0.3 << "]" << "}";
  fs << "{" << "camera_name" << "b" << "}" << "]";
  fs << "nested" << "{" << "x" << 1 << "rows" << "[" << "[" << 1 << 2 << "]" << "[" << 3 << 4 << "]" << "]" << "}";
  return fs.releaseAndGetString();
}

// Fails the test where `ours` differs from OpenCV's node `theirs`.
const std::string kXmlHeadForScalars = "<?xml version=\"1.0\"?>\n<opencv_storage>\n";

void ExpectSameTree(const cv::FileNode& theirs, const StorageNode& ours, const std::string& path) {
  SCOPED_TRACE(path);
  if (theirs.isMap()) {
    ASSERT_EQ(ours.kind, Kind::kMap);
    std::vector<std::string> keys;
    for (const std::string& key : theirs.keys())
      if (key != "type_id") keys.push_back(key);  // OpenCV's JSON keeps a matrix's type as a key
    ASSERT_EQ(ours.keys, keys);
    for (size_t i = 0; i < keys.size(); ++i) ExpectSameTree(theirs[keys[i]], ours.items[i], path + "." + keys[i]);
  } else if (theirs.isSeq()) {
    ASSERT_EQ(ours.kind, Kind::kSeq);
    ASSERT_EQ(ours.items.size(), theirs.size());
    for (size_t i = 0; i < theirs.size(); ++i)
      ExpectSameTree(theirs[static_cast<int>(i)], ours.items[i], path + "[" + std::to_string(i) + "]");
  } else if (theirs.isInt()) {
    ASSERT_EQ(ours.kind, Kind::kInt);
    EXPECT_EQ(ours.integer, static_cast<int>(theirs));
  } else if (theirs.isReal()) {
    ASSERT_EQ(ours.kind, Kind::kReal);
    const double expected = static_cast<double>(theirs);
    if (std::isnan(expected)) {
      EXPECT_TRUE(std::isnan(ours.real));
    } else {
      EXPECT_EQ(ours.real, expected);
    }
  } else if (theirs.isString()) {
    ASSERT_EQ(ours.kind, Kind::kString);
    EXPECT_EQ(ours.text, static_cast<std::string>(theirs));
  } else {
    FAIL() << "OpenCV node of type " << theirs.type();
  }
}

TEST(OpenCvStorage, ReadsWhatCvFileStorageWritesAsOpenCvReadsIt) {
  for (const int format : {cv::FileStorage::FORMAT_YAML, cv::FileStorage::FORMAT_XML, cv::FileStorage::FORMAT_JSON}) {
    const std::string text = WrittenByOpenCv(format);
    SCOPED_TRACE(text);
    const cv::FileStorage theirs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    const StorageNode ours = ParseOpenCvStorage(text, "calib");
    ExpectSameTree(theirs.root(), ours, "root");
    for (const char* key : {"camera_matrix", "distortion_coefficients", "ids", "one"}) {
      ASSERT_NE(ours.Find(key), nullptr) << key;
      EXPECT_EQ(ours.Find(key)->type_id, "opencv-matrix") << key;
    }
    EXPECT_EQ(ours.Find("camera_name")->text, "cam 1");
    EXPECT_EQ(ours.Find("digits")->kind, Kind::kString);
  }
}

TEST(OpenCvStorage, ScalarsAreNumbersOrStringsAsOpenCvReadsThem) {
  for (const std::string& text : std::vector<std::string>{"%YAML:1.0\n---\na: +1\nb: -0.\nc: .Inf\nd: -.Inf\ne: 1e5\nf: \"12\"\ng: abc\n"
                                 "h: [ 1, 2.5e-3, x, -7 ]\n",
                                 kXmlHeadForScalars + "<a>+1</a><b>-0.</b><c>.Inf</c><d>-.Inf</d><e>1e5</e><f>\"12\"</f>"
                                                      "<g>abc</g><h>1 2.5e-3 x -7</h></opencv_storage>\n"}) {
    SCOPED_TRACE(text);
    const cv::FileStorage theirs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    ExpectSameTree(theirs.root(), ParseOpenCvStorage(text, "s"), "root");
  }
}

TEST(OpenCvStorage, ReadsWildtrackXmlLayout) {
  const StorageNode root = ParseOpenCvStorage(test::kWildtrackIntrinsicsXml, "intr_CVLab1.xml");
  const StorageMatrix k = ReadStorageMatrix(*root.Find("camera_matrix"), "intr_CVLab1.xml", "camera_matrix");
  EXPECT_EQ(root.Find("camera_matrix")->line, 3);
  EXPECT_EQ(k.rows, 3);
  EXPECT_EQ(k.values[0], 1743.4478759765625);
  EXPECT_EQ(k.values[5], 444.3987731933594);
  const StorageMatrix dist =
      ReadStorageMatrix(*root.Find("distortion_coefficients"), "intr_CVLab1.xml", "distortion_coefficients");
  EXPECT_EQ(dist.rows, 5);
  EXPECT_EQ(dist.values, std::vector<double>(5, 0.0));

  const StorageNode pose = ParseOpenCvStorage(test::kWildtrackExtrinsicsXml, "extr_CVLab1.xml");
  const StorageMatrix tvec = ReadStorageMatrix(*pose.Find("tvec"), "extr_CVLab1.xml", "tvec");
  EXPECT_EQ(tvec.rows, 1);
  EXPECT_EQ(tvec.values, (std::vector<double>{-525.8941650390625, 45.40763473510742, 986.7235107421875}));
}

struct Malformed {
  std::string text;
  int line;
  std::string fragment;
};

void ExpectParseError(const std::function<void()>& read, const Malformed& c, const std::string& source) {
  try {
    read();
    ADD_FAILURE() << "no error for:\n" << c.text;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), source) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos)
        << "expected '" << c.fragment << "' in: " << e.what();
  }
}

const std::string kXmlHead = "<?xml version=\"1.0\"?>\n<opencv_storage>\n";

TEST(OpenCvStorage, MalformedFilesGiveParseErrorsWithFileAndLine) {
  const std::vector<Malformed> cases = {
      {"", 0, "empty file"},
      {"%YAML:1.0\n---\na: [1, 2\n", 4, "not a valid OpenCV FileStorage file: invalid YAML"},
      // The file that made OpenCV 4.6's parser throw std::length_error; yaml-cpp reads ":dt d"
      // on as a plain scalar into the next line, whose ':' it refuses.
      {"%YAML:1.0\n---\nm: !!opencv-matrix\n   rows: 3\n   :dt d\n   data: [1]\n", 6, "invalid YAML: illegal map value"},
      {"%YAML:1.0\n---\na: 1\nb: 2\na: 3\n", 5, "key 'a' listed twice (first at line 3)"},
      {"a: &x [1, 2]\nb: *x\n", 2, "YAML aliases (*name) are not supported"},
      {"- 1\n- 2\n", 1, "expected a map of keys at the top level"},
      {"? [1, 2]\n: 3\n", 1, "expected a key, got a list or map"},
      {"a: " + std::string(40, '[') + std::string(40, ']') + "\n", 1, "nested deeper than 32 levels"},
      {"a: [" + [] { std::string s; for (int i = 0; i < 100001; ++i) s += "0,"; return s; }() + "0]\n", 1,
       "more than 100000 values"},
      {kXmlHead + "<a>1</b>\n</opencv_storage>\n", 3, "invalid XML: XML_ERROR_MISMATCHED_ELEMENT"},
      {"<?xml version=\"1.0\"?>\n<storage><a>1</a></storage>\n", 2, "expected the root element <opencv_storage>"},
      {kXmlHead + "<a>1</a>\n<b>2</b>\n<a>3</a>\n</opencv_storage>\n", 5, "key 'a' listed twice (first at line 3)"},
      {kXmlHead + "<m>\n<_>1</_>\n<x>2</x>\n</m>\n</opencv_storage>\n", 3, "<m> mixes list items <_> with keys"},
      {kXmlHead + "<m>1 2<x>2</x></m>\n</opencv_storage>\n", 3, "<m> mixes text with elements"},
      {kXmlHead + "<camera_name>\"cam 1</camera_name>\n</opencv_storage>\n", 3, "a string opened with \" is not closed"},
      {kXmlHead + [] { std::string s; for (int i = 0; i < 40; ++i) s += "<_>"; for (int i = 0; i < 40; ++i) s += "</_>"; return "<a>" + s + "</a>\n"; }() +
           "</opencv_storage>\n",
       3, "nested deeper than 32 levels"},
  };
  for (const Malformed& c : cases) ExpectParseError([&] { ParseOpenCvStorage(c.text, "calib.yml"); }, c, "calib.yml");
}

}  // namespace
}  // namespace mvtrack
