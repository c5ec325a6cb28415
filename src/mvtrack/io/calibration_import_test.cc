#include "mvtrack/io/calibration_import.h"

#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "mvtrack/camera/camera.h"
#include "mvtrack/camera/pose_conversions.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// The table-side and ceiling poses of the foundation issue's known values.
const TsdPose kTableSide{2.117528853584487, -0.7398618646873091, 1.690495559991424,
                         -1.6568928834078864, -0.45895759920252227, 0.01891162193798448};
const TsdPose kCeiling{0.06082829201501025, -0.28003894352519576, 4.8802643780959265,
                       0.09679689287110299, -1.4804966488079672, 1.4792875838270683};

std::vector<ImportedCamera> TsdCameras() {
  Intrinsics other = Intrinsics::Tsd();
  other.fx = 1492.5;
  other.fy = 1490.25;
  other.cx = 959.5;
  other.cy = 539.25;
  other.p1 = 1e-4;
  other.p2 = -2e-4;
  other.k3 = 0.01;
  other.width_px = 1920;
  other.height_px = 1080;
  return {{"table-side", Intrinsics::Tsd(), true, WorldFromCamFromTsd(kTableSide)},
          {"ceiling", other, true, WorldFromCamFromTsd(kCeiling)}};
}

void ExpectSameCamera(const ImportedCamera& a, const ImportedCamera& b, double tol) {
  EXPECT_EQ(a.name, b.name);
  const auto pa = a.intrinsics.Params();
  const auto pb = b.intrinsics.Params();
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_NEAR(pa[i], pb[i], tol * std::max(1.0, std::abs(pa[i]))) << i;
  EXPECT_EQ(a.intrinsics.width_px, b.intrinsics.width_px);
  EXPECT_EQ(a.intrinsics.height_px, b.intrinsics.height_px);
  EXPECT_NEAR(a.world_from_cam.rotation.angularDistance(b.world_from_cam.rotation), 0.0, tol);
  EXPECT_NEAR((a.world_from_cam.translation - b.world_from_cam.translation).norm(), 0.0, tol);
}

TEST(OpenCvCalibration, TsdPoseRoundTripsThroughYamlXmlAndJson) {
  const std::vector<ImportedCamera> cameras = TsdCameras();
  for (const std::string ext : {".yml", ".xml", ".json"}) {
    for (size_t n : {size_t{1}, size_t{2}}) {
      const std::vector<ImportedCamera> subset(cameras.begin(), cameras.begin() + static_cast<long>(n));
      const std::string text = FormatOpenCvCalibration(subset, 1.0, ext);
      const std::vector<ImportedCamera> back = ReadOpenCvCalibration(text, "calib" + ext, {});
      ASSERT_EQ(back.size(), n) << ext;
      for (size_t i = 0; i < n; ++i) ExpectSameCamera(subset[i], back[i], 1e-12);
      const TsdPose pose = TsdFromWorldFromCam(back[0].world_from_cam);
      EXPECT_NEAR(pose.x, kTableSide.x, 1e-9);
      EXPECT_NEAR(pose.pan, kTableSide.pan, 1e-9);
      EXPECT_NEAR(pose.tilt, kTableSide.tilt, 1e-9);
      EXPECT_NEAR(pose.roll, kTableSide.roll, 1e-9);
    }
  }
}

TEST(OpenCvCalibration, ProjectsLikeCvProjectPoints) {
  // A file as OpenCV's calibration sample writes it, read with our reader; the pixel of a
  // landmark through our camera model equals cv::projectPoints on the same numbers.
  const std::string text =
      "%YAML:1.0\n"
      "---\n"
      "image_width: 1280\n"
      "image_height: 720\n"
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
      "   data: [ 751.2, 0., 641.5, 0., 749.8, 358.25, 0., 0., 1. ]\n"
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
      "   data: [ 0.0903886121, -0.189294119, 0.0012, -0.0007, 0.02 ]\n"
      "rvec: [ 1.9, -0.45, 0.31 ]\n"
      "tvec: [ 0.12, 0.35, 2.7 ]\n";
  const std::vector<ImportedCamera> cams = ReadOpenCvCalibration(text, "front.yml", {});
  ASSERT_EQ(cams.size(), 1u);
  EXPECT_EQ(cams[0].name, "front");  // the file stem
  const Camera camera(cams[0].name, cams[0].intrinsics, cams[0].world_from_cam);
  const cv::Mat k = (cv::Mat_<double>(3, 3) << 751.2, 0, 641.5, 0, 749.8, 358.25, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << 0.0903886121, -0.189294119, 0.0012, -0.0007, 0.02);
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << 1.9, -0.45, 0.31);
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << 0.12, 0.35, 2.7);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.38, -1.6, 0.73), Eigen::Vector3d(0, 0, 0),
                                   Eigen::Vector3d(1.18, 0, 0.73)}) {
    std::vector<cv::Point2d> expected;
    cv::projectPoints(std::vector<cv::Point3d>{{x.x(), x.y(), x.z()}}, rvec, tvec, k, dist, expected);
    const auto pixel = camera.ProjectWorld(x);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_NEAR(pixel->x(), expected[0].x, 1e-6);
    EXPECT_NEAR(pixel->y(), expected[0].y, 1e-6);
  }
}

const char* kAniposeToml = R"(
[cam_1]
name = "B"
size = [ 1280, 720,]
matrix = [ [ 752.3, 0.0, 639.1,], [ 0.0, 752.3, 361.7,], [ 0.0, 0.0, 1.0,],]
distortions = [ 0.09, -0.19, 0.0, 0.0, 0.0,]
rotation = [ -1.2091995761561452, 1.2091995761561452, -1.2091995761561452,]
translation = [ 100.0, -50.0, 250.0,]

[cam_0]
name = "A"
size = [ 1920.0, 1080.0,]
matrix = [ [ 1492.5, 0.0, 959.5,], [ 0.0, 1490.25, 539.5,], [ 0.0, 0.0, 1.0,],]
distortions = [ -0.3, 0.12,]
rotation = [ 0.1, -0.2, 0.3,]
translation = [ 12.5, -30.0, 410.0,]
fisheye = false

[metadata]
adjusted = false
error = 0.41
)";

TEST(TomlCalibration, AniposeFileToCamerasAndBackWithCentimetres) {
  CalibrationReadOptions cm;
  cm.metres_per_unit = MetresPerUnit("cm");
  const std::vector<ImportedCamera> cams = ReadTomlCalibration(kAniposeToml, "calibration.toml", cm);
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[0].name, "A");  // sorted by cam index, not file order
  EXPECT_EQ(cams[0].intrinsics.width_px, 1920);
  EXPECT_DOUBLE_EQ(cams[0].intrinsics.fy, 1490.25);
  EXPECT_DOUBLE_EQ(cams[0].intrinsics.k1, -0.3);
  EXPECT_DOUBLE_EQ(cams[0].intrinsics.k2, 0.12);
  EXPECT_DOUBLE_EQ(cams[0].intrinsics.k3, 0.0);
  // Camera B: rotation of 2π/3 about (-1, 1, -1)/√3, t = (1, -0.5, 2.5) m: centre = -Rᵀ t.
  const Eigen::Vector3d rvec_b(-1.2091995761561452, 1.2091995761561452, -1.2091995761561452);
  const Eigen::Matrix3d r_b = Eigen::AngleAxisd(rvec_b.norm(), rvec_b.normalized()).toRotationMatrix();
  const Eigen::Vector3d centre_b = -r_b.transpose() * Eigen::Vector3d(1.0, -0.5, 2.5);
  EXPECT_NEAR((cams[1].world_from_cam.translation - centre_b).norm(), 0.0, 1e-12);
  // The world origin is at camera coordinates t (in metres).
  EXPECT_NEAR((cams[1].world_from_cam.Inverse() * Eigen::Vector3d::Zero() - Eigen::Vector3d(1.0, -0.5, 2.5)).norm(),
              0.0, 1e-12);

  // cameras → TOML (in cm) → cameras
  const std::string text = FormatTomlCalibration(cams, cm.metres_per_unit);
  const std::vector<ImportedCamera> back = ReadTomlCalibration(text, "back.toml", cm);
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) ExpectSameCamera(cams[i], back[i], 1e-12);
  // The same file read as metres puts the cameras 100x farther away.
  const std::vector<ImportedCamera> metres = ReadTomlCalibration(text, "back.toml", {});
  EXPECT_NEAR(metres[1].world_from_cam.translation.norm(), 100.0 * cams[1].world_from_cam.translation.norm(), 1e-9);
}

TEST(ProjectionMatrix, KnownCameraDecomposesBack) {
  Intrinsics k;  // no distortion: a projection matrix cannot hold it
  k.fx = 750.0;
  k.fy = 748.5;
  k.cx = 640.0;
  k.cy = 360.0;
  const Rigid3d world_from_cam = WorldFromCamFromTsd(kTableSide);
  const Eigen::Matrix<double, 3, 4> p = ProjectionMatrix(k, world_from_cam);
  std::ostringstream text;
  text << "# two cameras, the second scaled by -2.5 (any multiple of P is the same camera)\n";
  text << "table-side\n";
  for (int r = 0; r < 3; ++r) text << fmt::format("{} {} {} {}\n", p(r, 0), p(r, 1), p(r, 2), p(r, 3));
  text << "\nceiling\n";
  const Eigen::Matrix<double, 3, 4> p2 = -2.5 * ProjectionMatrix(k, WorldFromCamFromTsd(kCeiling));
  for (int i = 0; i < 12; ++i) text << fmt::format("{} ", p2(i / 4, i % 4));
  text << "\n";
  std::istringstream in(text.str());
  const std::vector<ImportedCamera> cams = ReadProjectionMatrices(in, "cams.txt", {});
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[0].name, "table-side");
  EXPECT_EQ(cams[1].name, "ceiling");
  EXPECT_FALSE(cams[0].image_size_known);
  EXPECT_NEAR(cams[0].intrinsics.fx, 750.0, 1e-9);
  EXPECT_NEAR(cams[0].intrinsics.fy, 748.5, 1e-9);
  EXPECT_NEAR(cams[0].intrinsics.cx, 640.0, 1e-9);
  EXPECT_NEAR(cams[0].intrinsics.cy, 360.0, 1e-9);
  EXPECT_NEAR((cams[0].world_from_cam.translation - world_from_cam.translation).norm(), 0.0, 1e-9);
  EXPECT_NEAR(cams[0].world_from_cam.rotation.angularDistance(world_from_cam.rotation), 0.0, 1e-12);
  const TsdPose pose = TsdFromWorldFromCam(cams[1].world_from_cam);
  EXPECT_NEAR(pose.z, kCeiling.z, 1e-9);
  EXPECT_NEAR(pose.tilt, kCeiling.tilt, 1e-9);
  EXPECT_NEAR(pose.roll, kCeiling.roll, 1e-9);

  // Writer → reader, in millimetres, without names → names from the options.
  std::vector<ImportedCamera> original = {{"a", k, false, world_from_cam}};
  std::ostringstream mm;
  WriteProjectionMatrices(mm, original, MetresPerUnit("mm"));
  std::istringstream mm_in(mm.str());
  CalibrationReadOptions mm_options;
  mm_options.metres_per_unit = 0.001;
  const std::vector<ImportedCamera> back = ReadProjectionMatrices(mm_in, "mm.txt", mm_options);
  ASSERT_EQ(back.size(), 1u);
  ExpectSameCamera(original[0], back[0], 1e-9);
}

TEST(CalibrationConversions, CameraPosesAndRigUpdate) {
  const std::vector<ImportedCamera> cams = TsdCameras();
  const CameraPoses poses = ToCameraPoses(cams);
  ASSERT_EQ(poses.cameras.size(), 2u);
  EXPECT_EQ(poses.cameras[0].camera, "table-side");
  EXPECT_NEAR(poses.cameras[0].pose.pan, kTableSide.pan, 1e-12);
  EXPECT_NEAR(poses.cameras[1].pose.roll, kCeiling.roll, 1e-9);

  RigConfig rig = BuiltinTsdConfig();
  const std::vector<ImportedCamera> from_poses = FromCameraPoses(poses, rig);
  ExpectSameCamera(cams[0], from_poses[0], 1e-12);
  CameraPoses unknown;
  unknown.cameras.push_back({"kitchen", kCeiling});
  EXPECT_THROW(FromCameraPoses(unknown, rig), DataError);

  std::vector<ImportedCamera> update = cams;
  update[1].image_size_known = false;
  update.push_back({"kitchen", Intrinsics::Tsd(), true, WorldFromCamFromTsd(kCeiling)});
  const size_t before = rig.scene.cameras.size();
  UpdateRigCameras(update, &rig);
  EXPECT_EQ(rig.scene.cameras.size(), before + 1);
  const CameraConfig* ceiling = rig.scene.FindCamera("ceiling");
  ASSERT_NE(ceiling, nullptr);
  EXPECT_DOUBLE_EQ(ceiling->intrinsics.fx, 1492.5);
  EXPECT_EQ(ceiling->intrinsics.width_px, 1280);  // unknown size: the rig's is kept
  ASSERT_TRUE(ceiling->initial_pose.has_value());
  EXPECT_NEAR(ceiling->initial_pose->tilt, kCeiling.tilt, 1e-9);
  EXPECT_NE(rig.scene.FindCamera("kitchen"), nullptr);
}

TEST(CalibrationFormats, NamesExtensionsAndUnits) {
  EXPECT_EQ(GuessCalibrationFormat("s028t01.mocap.objecttracking.cameraposes.yaml"), CalibrationFormat::kTsd);
  EXPECT_EQ(GuessCalibrationFormat("calibration.toml"), CalibrationFormat::kToml);
  EXPECT_EQ(GuessCalibrationFormat("cam.XML"), CalibrationFormat::kOpenCv);
  EXPECT_EQ(GuessCalibrationFormat("intrinsics.yml"), CalibrationFormat::kOpenCv);
  EXPECT_EQ(GuessCalibrationFormat("P.txt"), CalibrationFormat::kProjectionMatrix);
  EXPECT_THROW(GuessCalibrationFormat("calib.bin"), OptionError);
  EXPECT_EQ(ParseCalibrationFormat("anipose"), CalibrationFormat::kToml);
  EXPECT_THROW(ParseCalibrationFormat("colmap"), OptionError);
  EXPECT_DOUBLE_EQ(MetresPerUnit("mm"), 0.001);
  EXPECT_THROW(MetresPerUnit("inch"), OptionError);
}

}  // namespace
}  // namespace mvtrack
