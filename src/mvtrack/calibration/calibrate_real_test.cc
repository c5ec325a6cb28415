// Calibration on the real annotations of TSD trial s028t01 (the paper's solver reached 3.7 px
// RMS on them; the least-squares optimum is below 2 px) and on bad input.

#include <filesystem>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/calibration/report.h"
#include "mvtrack/camera/camera.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

const std::filesystem::path kAnnotations = std::filesystem::path(MVTRACK_SHARED_DIR) / "data" / "tsd-s028t01" /
                                           "s028t01.mocap.objecttracking.imageannotations.yaml";

ImageAnnotations RealAnnotations() { return ReadImageAnnotations(kAnnotations); }

TEST(CalibrateReal, AllSixCamerasBelowTwoPixelsWithoutGuess) {
  const SceneConfig scene = BuiltinTsdConfig().scene;
  CalibrationOptions options;
  const CalibrationResult result = CalibrateTrial(scene, RealAnnotations(), options);
  std::printf("%s", FormatCalibrationReport(result, "s028t01").c_str());
  EXPECT_EQ(result.NumSolved(), 6);
  EXPECT_EQ(result.num_points, 40);
  EXPECT_LE(result.rms_px, 2.0);
  EXPECT_TRUE(result.accepted);
  for (const CameraCalibration& c : result.cameras) {
    EXPECT_TRUE(c.solved) << c.camera;
    EXPECT_TRUE(c.centre_sigma_m.has_value()) << c.camera;
    EXPECT_TRUE(c.rotation_sigma_deg.has_value()) << c.camera;
    EXPECT_THAT(c.start, ::testing::StartsWith("pnp")) << c.camera;
  }
  // The paper's guess reaches the same optimum.
  EXPECT_TRUE(result.comparison.done);
  EXPECT_TRUE(result.comparison.other_converged);
  EXPECT_TRUE(result.comparison.same_optimum) << result.comparison.max_centre_difference_m << " m, "
                                              << result.comparison.max_rotation_difference_deg << " deg";
  EXPECT_NEAR(result.comparison.other_rms_px, result.rms_px, 1e-6);
  ASSERT_EQ(result.offsets.size(), 2u);
  for (const auto& o : result.offsets) EXPECT_LT(o.offset_m.norm(), 0.15) << o.group;
}

TEST(CalibrateReal, FromGuessGivesTheSameResult) {
  const SceneConfig scene = BuiltinTsdConfig().scene;
  CalibrationOptions pnp_options;
  pnp_options.compare_starts = false;
  CalibrationOptions guess_options = pnp_options;
  guess_options.use_config_guess = true;
  const CalibrationResult pnp = CalibrateTrial(scene, RealAnnotations(), pnp_options);
  const CalibrationResult guess = CalibrateTrial(scene, RealAnnotations(), guess_options);
  EXPECT_NEAR(pnp.rms_px, guess.rms_px, 1e-6);
  for (size_t i = 0; i < pnp.cameras.size(); ++i) {
    EXPECT_EQ(guess.cameras[i].start, "guess");
    EXPECT_LT((pnp.cameras[i].world_from_cam.translation - guess.cameras[i].world_from_cam.translation).norm(), 1e-4);
    EXPECT_LT(pnp.cameras[i].world_from_cam.rotation.angularDistance(guess.cameras[i].world_from_cam.rotation), 1e-5);
  }
}

TEST(CalibrateReal, ReportYamlHasEveryCameraAndPoint) {
  const CalibrationResult result = CalibrateTrial(BuiltinTsdConfig().scene, RealAnnotations(), {});
  std::ostringstream out;
  WriteCalibrationReportYaml(out, result);
  const YAML::Node yaml = YAML::Load(out.str());
  EXPECT_TRUE(yaml["accepted"].as<bool>());
  EXPECT_EQ(yaml["cameras"].size(), 6u);
  EXPECT_EQ(yaml["cameras"]["ceiling"]["points"].size(), 9u);
  EXPECT_NEAR(yaml["rms_px"].as<double>(), result.rms_px, 1e-6);
}

// A clicked point moved by 60 px: flagged as an outlier, and with the default threshold the
// trial is still solved; with a strict threshold it is rejected with a message.
TEST(CalibrateReal, BadClickIsFlaggedAndStrictThresholdRejects) {
  ImageAnnotations annotations = RealAnnotations();
  CameraAnnotations* ceiling = annotations.Find("ceiling");
  ASSERT_NE(ceiling, nullptr);
  for (auto& p : ceiling->points)
    if (p.group == "table" && p.point == "ul") *p.pixel += Eigen::Vector2d(60, 0);
  const CalibrationResult result = CalibrateTrial(BuiltinTsdConfig().scene, annotations, {});
  const CameraCalibration* c = result.Find("ceiling");
  bool flagged = false;
  for (const auto& r : c->points) flagged = flagged || (r.outlier && r.group == "table" && r.point == "ul");
  EXPECT_TRUE(flagged);
  CalibrationOptions strict;
  strict.max_rms_px = 2.0;
  const CalibrationResult rejected = CalibrateTrial(BuiltinTsdConfig().scene, annotations, strict);
  EXPECT_FALSE(rejected.accepted);
  EXPECT_THAT(rejected.rejection, ::testing::HasSubstr("exceeds calibration.max_rms_px"));
}

TEST(CalibrateBadInput, CameraWithThreePointsIsLeftOut) {
  ImageAnnotations annotations = RealAnnotations();
  CameraAnnotations* front = annotations.Find("front");
  int kept = 0;
  for (auto& p : front->points)
    if (p.pixel && ++kept > 3) p.pixel.reset();
  const CalibrationResult result = CalibrateTrial(BuiltinTsdConfig().scene, annotations, {});
  EXPECT_EQ(result.NumSolved(), 5);
  EXPECT_FALSE(result.Find("front")->solved);
  EXPECT_THAT(result.Find("front")->left_out_reason, ::testing::HasSubstr("3 annotated points, need at least 4"));
  EXPECT_EQ(result.ToCameraPoses().Find("front"), nullptr);
  EXPECT_LE(result.rms_px, 2.0);
}

TEST(CalibrateBadInput, CollinearPointsAreLeftOut) {
  SceneConfig scene = BuiltinTsdConfig().scene;
  LandmarkGroup ruler;
  ruler.name = "ruler";
  for (int i = 0; i < 4; ++i) ruler.points.push_back({fmt::format("p{}", i), Eigen::Vector3d(0.2 * i, 0.5, 0.0)});
  scene.landmarks.push_back(ruler);
  ImageAnnotations annotations = RealAnnotations();
  CameraAnnotations* ceiling = annotations.Find("ceiling");
  ceiling->points.clear();
  const Camera camera("ceiling", scene.FindCamera("ceiling")->intrinsics,
                      WorldFromCamFromTsd(*scene.FindCamera("ceiling")->initial_pose));
  for (const auto& p : ruler.points) ceiling->points.push_back({"ruler", p.name, camera.ProjectWorld(p.position_in_world), 0});
  const CalibrationResult result = CalibrateTrial(scene, annotations, {});
  EXPECT_FALSE(result.Find("ceiling")->solved);
  EXPECT_THAT(result.Find("ceiling")->left_out_reason, ::testing::HasSubstr("collinear"));
  EXPECT_EQ(result.NumSolved(), 5);
}

TEST(CalibrateBadInput, UnknownCameraIsAClearError) {
  ImageAnnotations annotations = RealAnnotations();
  annotations.cameras[0].camera = "kitchen";
  try {
    CalibrateTrial(BuiltinTsdConfig().scene, annotations, {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {  // annotations read from a file: a ParseError naming it and the line
    EXPECT_THAT(e.what(), ::testing::HasSubstr(".imageannotations.yaml:"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("camera 'kitchen'"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("known cameras: table-side"));
  }
}

TEST(CalibrateBadInput, NanPixelIsAClearError) {
  ImageAnnotations annotations = RealAnnotations();
  annotations.cameras[1].points[4].pixel = Eigen::Vector2d(std::nan(""), 3.0);
  EXPECT_THROW(
      {
        try {
          CalibrateTrial(BuiltinTsdConfig().scene, annotations, {});
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), ::testing::HasSubstr("non-finite pixel"));
          throw;
        }
      },
      InputError);
  // The reader already rejects NaN in a file, naming the file, line and point.
  std::istringstream in("ceiling:\n  origin:\n    ul: [.nan, 3]\n");
  try {
    ReadImageAnnotations(in, "bad.yaml");
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("bad.yaml:3"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("ul"));
  }
}

TEST(CalibrateBadInput, PointOutsideTheImageIsDroppedWithAWarning) {
  ImageAnnotations annotations = RealAnnotations();
  for (auto& p : annotations.Find("ceiling")->points)
    if (p.group == "origin") p.pixel = Eigen::Vector2d(374, 1666);  // u, v swapped and off
  const CalibrationResult result = CalibrateTrial(BuiltinTsdConfig().scene, annotations, {});
  EXPECT_EQ(result.Find("ceiling")->num_points, 8);
  bool warned = false;
  for (const auto& w : result.warnings) warned = warned || w.find("outside the 1280x720 image") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(result.NumSolved(), 6);
}

TEST(CalibrateBadInput, EmptyAnnotationsAreAClearError) {
  try {
    CalibrateTrial(BuiltinTsdConfig().scene, ImageAnnotations{}, {});
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("hold no camera"));
  }
  std::istringstream empty("");
  try {
    ReadImageAnnotations(empty, "empty.yaml");
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("empty.yaml"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("empty file"));
  }
}

TEST(CalibrateBadInput, NoUsableCameraIsAClearError) {
  ImageAnnotations annotations = RealAnnotations();
  for (auto& cam : annotations.cameras)
    for (auto& p : cam.points) p.pixel.reset();
  try {
    CalibrateTrial(BuiltinTsdConfig().scene, annotations, {});
    FAIL();
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no camera can be calibrated"));
  }
}

}  // namespace
}  // namespace mvtrack
