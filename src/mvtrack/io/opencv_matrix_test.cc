// Matrices read from our tree against cv::Mat read by OpenCV from the same text.

#include "mvtrack/io/opencv_matrix.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

void ExpectSameMatrix(const cv::FileNode& theirs, const StorageNode& ours, const std::string& key) {
  cv::Mat m;
  theirs >> m;
  m.convertTo(m, CV_64F);
  const StorageMatrix read = ReadStorageMatrix(ours, "file", key);
  ASSERT_EQ(read.rows, m.rows) << key;
  ASSERT_EQ(read.cols, m.cols) << key;
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) EXPECT_EQ(read.values[r * m.cols + c], m.at<double>(r, c)) << key;
}

TEST(OpenCvMatrix, ReadsTheMatricesCvFileStorageWritesAsOpenCvReadsThem) {
  for (const int format : {cv::FileStorage::FORMAT_YAML, cv::FileStorage::FORMAT_XML, cv::FileStorage::FORMAT_JSON}) {
    cv::FileStorage out(".txt", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | format);
    out << "camera_matrix"
        << (cv::Mat_<double>(3, 3) << 1743.4478759765625, 0, 934.52020263671875, 0, 1735.15661621, 1.0 / 3.0, 0, 0, 1);
    out << "distortion_coefficients" << (cv::Mat_<float>(1, 5) << 0.1f, -0.25f, 1e-3f, 0, 3.3f);
    out << "ids" << (cv::Mat_<int>(2, 2) << 1, -2, 300, 4) << "one" << (cv::Mat_<double>(1, 1) << 2.5);
    out << "rows" << "[" << "[" << 1 << 2 << "]" << "[" << 3 << 4.5 << "]" << "]";
    const std::string text = out.releaseAndGetString();
    SCOPED_TRACE(text);
    const cv::FileStorage theirs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    const StorageNode ours = ParseOpenCvStorage(text, "calib");
    for (const char* key : {"camera_matrix", "distortion_coefficients", "ids", "one"})
      ExpectSameMatrix(theirs[key], *ours.Find(key), key);
    const StorageMatrix list = ReadStorageMatrix(*ours.Find("rows"), "calib", "rows");
    EXPECT_EQ(list.rows, 2);
    EXPECT_EQ(list.cols, 2);
    EXPECT_EQ(list.values, (std::vector<double>{1, 2, 3, 4.5}));
  }
}

TEST(OpenCvMatrix, MatrixElementsAreStoredAsTheirTypeAsOpenCvDoes) {
  // Rounded (ties to even) and saturated into u, rounded to float for f: OpenCV's own read.
  const std::string text =
      "%YAML:1.0\n---\n"
      "u: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: u\n  data: [300, -5, 3.5, 2.5, 7]\n"
      "f: !!opencv-matrix\n  rows: 2\n  cols: 1\n  dt: f\n  data: [0.1, 1.0000000001]\n"
      "s: !!opencv-matrix\n  rows: 1\n  cols: 2\n  dt: s\n  data: [-40000, 1.4]\n"
      "i: !!opencv-matrix\n  rows: 1\n  cols: 1\n  dt: \"1i\"\n  data: [ -7 ]\n";
  const cv::FileStorage theirs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  const StorageNode ours = ParseOpenCvStorage(text, "m.yml");
  for (const char* key : {"u", "f", "s", "i"}) ExpectSameMatrix(theirs[key], *ours.Find(key), key);
}

struct Malformed {
  std::string text;
  int line;
  std::string fragment;
};

TEST(OpenCvMatrix, MalformedMatricesNameTheKeyAndLine) {
  const std::string head = "%YAML:1.0\n---\nm: !!opencv-matrix\n  rows: 3\n";
  const std::vector<Malformed> cases = {
      {head + "  cols: 1\n  dt: d\n  data: [1, 2]\n", 3, "m: rows 3 x cols 1 does not match 2 data values (at most 64"},
      {head + "  cols: 1000000\n  dt: d\n  data: [1, 2, 3]\n", 3, "m: rows 3 x cols 1000000 does not match"},
      {head + "  cols: q\n  dt: d\n  data: [1, 2, 3]\n", 3, "m: expected an opencv-matrix (rows, cols, dt, data)"},
      {head + "  cols: 1\n  data: [1, 2, 3]\n", 3, "m: expected an opencv-matrix (rows, cols, dt, data)"},
      {head + "  cols: 1\n  dt: 3d\n  data: [1, 2, 3]\n", 6, "m: expected a single-channel matrix, got dt '3d'"},
      {head + "  cols: 1\n  dt: x\n  data: [1, 2, 3]\n", 6, "m: dt: expected an OpenCV element type"},
      {head + "  cols: 1\n  dt: d\n  data: [1, two, 3]\n", 7, "m: data: expected numbers, got 'two'"},
      {head + "  cols: 1\n  dt: d\n  data: [1, .Nan, 3]\n", 3, "m: element 1: expected a finite number, got nan"},
      {head + "  cols: 1\n  dt: d\n  data: [1, 1e999, 3]\n", 3, "m: element 1: expected a finite number, got inf"},
      {"m: [[1, 2], [3]]\n", 1, "m: rows of unequal length"},
      {"m: [[1, 2], 3]\n", 1, "m: expected numbers"},
      {"m: hello\n", 1, "m: expected a matrix"},
      {"m: [+-1, 2]\n", 1, "m: expected numbers"},
      {"<?xml version=\"1.0\"?>\n<opencv_storage>\n<m type_id=\"opencv-matrix\"><rows>3</rows><cols>1</cols>"
       "<dt>d</dt>\n<data>\n1\ntwo\n3</data></m>\n</opencv_storage>\n",
       6, "m: data: expected numbers, got 'two'"},
  };
  for (const Malformed& c : cases) {
    try {
      ReadStorageMatrix(*ParseOpenCvStorage(c.text, "m.yml").Find("m"), "m.yml", "m");
      ADD_FAILURE() << "no error for:\n" << c.text;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), "m.yml") << e.what();
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mvtrack
