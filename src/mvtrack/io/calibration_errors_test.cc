// A table of broken calibration files: each must give a ParseError that names the file and
// says what was wrong (the key, and the line where the format has lines).

#include <sstream>

#include <gtest/gtest.h>

#include "mvtrack/io/calibration_import.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

struct BrokenCase {
  CalibrationFormat format;
  std::string text;
  std::string fragment;
};

void ReadText(const BrokenCase& c, const std::string& source) {
  std::istringstream in(c.text);
  switch (c.format) {
    case CalibrationFormat::kOpenCv: ReadOpenCvCalibration(c.text, source, {}); return;
    case CalibrationFormat::kToml: ReadTomlCalibration(c.text, source, {}); return;
    case CalibrationFormat::kProjectionMatrix: ReadProjectionMatrices(in, source, {}); return;
    case CalibrationFormat::kTsd:
    case CalibrationFormat::kOpenCvPairs: break;  // file-level formats, tested elsewhere
  }
  FAIL() << "no text reader for this format";
}

const std::string kK = "camera_matrix: [[750, 0, 640], [0, 750, 360], [0, 0, 1]]\n";
const std::string kDist = "distortion_coefficients: [0.09, -0.19, 0, 0, 0]\n";
const std::string kPose = "rvec: [0.1, 0.2, 0.3]\ntvec: [1, 2, 3]\n";
const std::string kHead = "%YAML:1.0\n---\n";

const std::string kTomlCam = R"([cam_0]
name = "A"
size = [1280, 720]
matrix = [[750.0, 0.0, 640.0], [0.0, 750.0, 360.0], [0.0, 0.0, 1.0]]
distortions = [0.09, -0.19, 0.0, 0.0, 0.0]
rotation = [0.1, 0.2, 0.3]
translation = [1.0, 2.0, 3.0]
)";

std::string TomlWith(const std::string& key, const std::string& replacement) {
  std::string out;
  std::istringstream in(kTomlCam);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + " =", 0) == 0) {
      if (!replacement.empty()) out += key + " = " + replacement + "\n";
    } else {
      out += line + "\n";
    }
  }
  return out;
}

const char* kP = "750 0 640 10\n0 750 360 20\n0 0 1 3\n";

std::vector<BrokenCase> Cases() {
  using F = CalibrationFormat;
  return {
      // OpenCV FileStorage
      {F::kOpenCv, kHead + kDist + kPose, "camera_matrix: missing key"},
      {F::kOpenCv, kHead + kK + kPose, "distortion_coefficients: missing key"},
      {F::kOpenCv, kHead + kK + kDist + "tvec: [1, 2, 3]\n", "rvec: missing key"},
      {F::kOpenCv, kHead + "camera_matrix: [[750, 0, 640], [0, 750, 360]]\n" + kDist + kPose,
       "camera_matrix: expected a 3x3 matrix, got 2x3"},
      {F::kOpenCv, kHead + kK + kDist + "rvec: [0.1, 0.2]\ntvec: [1, 2, 3]\n", "rvec: expected a vector of 3 numbers"},
      {F::kOpenCv, kHead + kK + kDist + "rvec: [0.1, .Nan, 0.3]\ntvec: [1, 2, 3]\n", "rvec: element 1: expected a finite"},
      {F::kOpenCv, kHead + kK + kDist + "rvec: [0.1, abc, 0.3]\ntvec: [1, 2, 3]\n", "rvec: expected numbers"},
      {F::kOpenCv, kHead + "camera_matrix: [[750, 0, 640], [0, -750, 360], [0, 0, 1]]\n" + kDist + kPose,
       "expected positive focal lengths"},
      {F::kOpenCv, kHead + kK + "distortion_coefficients: [0.09, -0.19, 0, 0, 0, 0.5, 0, 0]\n" + kPose,
       "only k1, k2, p1, p2, k3 are supported"},
      {F::kOpenCv, kHead + kK + kDist + kPose + "image_width: 1280\n", "expected both or neither"},
      {F::kOpenCv, kHead + "camera_matrix: [[750, 0, 640]\n", "not a valid OpenCV FileStorage file"},
      {F::kOpenCv, kHead + "cameras:\n  - {camera_name: a}\n", "cameras[0]: camera_matrix: missing key"},
      {F::kOpenCv, kHead + "cameras:\n  - {" + "camera_name: a, camera_matrix: [[750, 0, 640], [0, 750, 360], [0, 0, 1]], "
                       "distortion_coefficients: [0, 0, 0, 0], rvec: [0, 0, 0], tvec: [0, 0, 1]}\n"
                       "  - {camera_name: a, camera_matrix: [[750, 0, 640], [0, 750, 360], [0, 0, 1]], "
                       "distortion_coefficients: [0, 0, 0, 0], rvec: [0, 0, 0], tvec: [0, 0, 1]}\n",
       "camera 'a' appears twice"},
      // anipose TOML
      {F::kToml, TomlWith("matrix", ""), "[cam_0] matrix: missing key"},
      {F::kToml, TomlWith("rotation", ""), "[cam_0] rotation: missing key"},
      {F::kToml, TomlWith("matrix", "[[750.0, 0.0, 640.0], [0.0, 750.0, 360.0]]"), "matrix: expected a 3x3 matrix"},
      {F::kToml, TomlWith("matrix", "[[750.0, 0.0, 640.0, 1.0], [0.0, 750.0, 360.0], [0.0, 0.0, 1.0]]"),
       "matrix[0]: expected a list of 3 numbers"},
      {F::kToml, TomlWith("translation", "[1.0, nan, 3.0]"), "translation[1]: expected a finite number"},
      {F::kToml, TomlWith("translation", "[1.0, \"two\", 3.0]"), "translation[1]: expected a number"},
      {F::kToml, TomlWith("size", "[1280]"), "size: expected a list of 2 numbers"},
      {F::kToml, TomlWith("size", "[1280.5, 720]"), "size: expected positive integers"},
      {F::kToml, TomlWith("distortions", "[]"), "distortions: expected a list of 1 to 5 numbers"},
      {F::kToml, TomlWith("name", "3"), "name: expected a string"},
      {F::kToml, TomlWith("matrix", "[[750.0, 0.0, 640.0], [5.0, 750.0, 360.0], [0.0, 0.0, 1.0]]"),
       "expected upper triangular"},
      {F::kToml, kTomlCam + "fisheye = true\n", "fisheye model is not supported"},
      {F::kToml, kTomlCam + "rotation = [0.0, 0.0, 0.0]\n", "invalid TOML"},
      {F::kToml, "[metadata]\nerror = 0.3\n", "expected [cam_0]"},
      // projection-matrix text
      {F::kProjectionMatrix, "cam\n750 0 640 10\n0 750 360 20\n", "the file ends after 8"},
      {F::kProjectionMatrix, "cam\n750 0 640 10\n0 750 360 20\nnext\n0 0 1 3\n", "before the next name, got 8"},
      {F::kProjectionMatrix, std::string("cam\n750 0 640 10\n0 750 x 20\n0 0 1 3\n"),
       "column 3 (projection matrix entry): expected a number, got 'x'"},
      {F::kProjectionMatrix, std::string("cam\n750 0 640 10\n0 750 nan 20\n0 0 1 3\n"), "expected a finite number"},
      {F::kProjectionMatrix, std::string("cam\n1 2 3 4\n2 4 6 8\n0 0 0 1\n"), "singular"},
      {F::kProjectionMatrix, std::string("a\n") + kP + "a\n" + kP, "camera 'a' appears twice"},
      {F::kProjectionMatrix, std::string("a\nb\n") + kP, "has no matrix before the next name"},
      {F::kProjectionMatrix, "# only a comment\n", "expected at least one 3x4 projection matrix"},
      {F::kProjectionMatrix, std::string(kP) + " 5\n", "cam_1"},
  };
}

TEST(CalibrationImport, BrokenInputsGiveTypedErrorsNamingTheFile) {
  for (const BrokenCase& c : Cases()) {
    const std::string source = fmt::format("broken.{}", CalibrationFormatName(c.format));
    try {
      ReadText(c, source);
      ADD_FAILURE() << "no error for:\n" << c.text;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos)
          << "expected '" << c.fragment << "' in: " << e.what();
      EXPECT_EQ(e.file(), source);
    }
  }
}

TEST(CalibrationImport, TomlErrorsCarryLineAndColumn) {
  try {
    ReadTomlCalibration(TomlWith("translation", "[1.0, nan, 3.0]"), "a.toml", {});
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_NE(std::string(e.what()).find("a.toml:7: column"), std::string::npos) << e.what();
  }
}

// Files on which OpenCV 4.6's own FileStorage parser (which this reader used before) read a
// null pointer (SEGV; `mvtrack convert calibration` died with signal 11): NUL bytes in the
// XML declaration, a file cut after an attribute's '=' and a 20-byte unclosed declaration
// (found from no seeds at all). Found by the opencv_calibration fuzzer within seconds of
// every run; reproducers in fuzz/regressions/opencv_calibration/.
// And the first finding, a corrupt matrix size, now invalid YAML before any size is read.
TEST(OpenCvCalibrationRegressions, FilesThatCrashedOpenCvsParserAreParseErrorsWithLine) {
  const std::filesystem::path dir = std::filesystem::path(MVTRACK_SOURCE_DIR) / "fuzz/regressions/opencv_calibration";
  const struct {
    const char* name;
    int line;
    const char* fragment;
  } cases[] = {
      {"xml_nul_in_declaration.xml", 1, "not a valid OpenCV FileStorage file: invalid XML: XML_ERROR_PARSING_DECLARATION"},
      {"xml_cut_in_attribute.xml", 6, "not a valid OpenCV FileStorage file: invalid XML: XML_ERROR_PARSING_ATTRIBUTE"},
      {"xml_declaration_cut_after_equals.xml", 1,
       "not a valid OpenCV FileStorage file: invalid XML: XML_ERROR_PARSING_DECLARATION"},
      {"huge_matrix_size.yml", 61, "not a valid OpenCV FileStorage file: invalid YAML: end of map not found"},
  };
  for (const auto& c : cases) {
    try {
      ReadOpenCvCalibration(ReadFileToString(dir / c.name), c.name, {});
      ADD_FAILURE() << "no error for " << c.name;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), c.name);
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mvtrack
