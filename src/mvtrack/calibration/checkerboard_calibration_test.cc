// Checkerboard calibration on rendered images: each pixel is mapped back through the camera
// model (CamFromImg, 2x2 supersampled) onto a board of known pose, so the images carry the
// TSD intrinsics and distortion exactly; the calibration must recover them.

#include "mvtrack/calibration/checkerboard_calibration.h"

#include <cmath>
#include <filesystem>
#include <random>

#include <unistd.h>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr int kSupersample = 2;

// Normalised undistorted coordinates of every sub-pixel sample (NaN where CamFromImg fails).
std::vector<Eigen::Vector2f> SampleRays(const Intrinsics& k) {
  const double max_r2 = k.MaxRadiusSquared();
  std::vector<Eigen::Vector2f> rays;
  rays.reserve(static_cast<size_t>(k.width_px) * k.height_px * kSupersample * kSupersample);
  for (int v = 0; v < k.height_px * kSupersample; ++v)
    for (int u = 0; u < k.width_px * kSupersample; ++u) {
      // Pixel centres at integer coordinates (OpenCV's convention).
      const Eigen::Vector2d px((u + 0.5) / kSupersample - 0.5, (v + 0.5) / kSupersample - 0.5);
      const auto xy = CamFromImg(k, px, max_r2);
      rays.push_back(xy ? xy->cast<float>() : Eigen::Vector2f(NAN, NAN));
    }
  return rays;
}

// The board (cols+1 x rows+1 squares, one square of white margin) seen by a camera at
// cam_from_board; grey outside it.
cv::Mat Render(const Intrinsics& k, const std::vector<Eigen::Vector2f>& rays, const CheckerboardBoard& board,
               const Eigen::Matrix3d& cam_from_board_r, const Eigen::Vector3d& cam_from_board_t, std::mt19937* rng) {
  const double s = board.square_mm / 1000.0;
  const Eigen::Vector3d n = cam_from_board_r.col(2);
  const Eigen::Matrix3d board_from_cam = cam_from_board_r.transpose();
  cv::Mat image(k.height_px, k.width_px, CV_8UC1);
  std::normal_distribution<double> noise(0.0, 1.5);
  for (int v = 0; v < k.height_px; ++v)
    for (int u = 0; u < k.width_px; ++u) {
      double sum = 0.0;
      for (int sv = 0; sv < kSupersample; ++sv)
        for (int su = 0; su < kSupersample; ++su) {
          const Eigen::Vector2f& xy =
              rays[static_cast<size_t>(v * kSupersample + sv) * k.width_px * kSupersample + u * kSupersample + su];
          double value = 128.0;
          if (std::isfinite(xy.x())) {
            const Eigen::Vector3d d(xy.x(), xy.y(), 1.0);
            const double lambda = n.dot(cam_from_board_t) / n.dot(d);
            if (lambda > 0) {
              const Eigen::Vector3d p = board_from_cam * (lambda * d - cam_from_board_t);
              const double i = std::floor(p.x() / s), j = std::floor(p.y() / s);
              if (i >= -2 && i <= board.cols && j >= -2 && j <= board.rows) {
                const bool margin = i < -1 || i > board.cols - 1 || j < -1 || j > board.rows - 1;
                value = margin || (static_cast<int>(i + j) & 1) ? 220.0 : 30.0;
              }
            }
          }
          sum += value;
        }
      image.at<uchar>(v, u) = cv::saturate_cast<uchar>(sum / (kSupersample * kSupersample) + noise(*rng));
    }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 0.6);
  return image;
}

// Board poses: tilted up to ±35° about both axes, spread over the image (corners included).
// `true_corners` receives each view's inner corners projected through the camera model.
std::filesystem::path RenderViews(const Intrinsics& k, const CheckerboardBoard& board, int num_views,
                                  std::vector<std::vector<Eigen::Vector2d>>* true_corners) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / fmt::format("mvtrack_checkerboard_{}", getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::vector<Eigen::Vector2f> rays = SampleRays(k);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> tilt(-35.0, 35.0), spin(-20.0, 20.0), depth(0.65, 0.95);
  const double s = board.square_mm / 1000.0;
  const Eigen::Vector3d centre((board.cols - 1) * s / 2, (board.rows - 1) * s / 2, 0.0);
  for (int i = 0; i < num_views; ++i) {
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt(rng) * M_PI / 180, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(tilt(rng) * M_PI / 180, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(spin(rng) * M_PI / 180, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    // Aim the board centre at a point spread over the image, 3 x 3 grid of directions.
    const double z = depth(rng);
    const Eigen::Vector3d aim((i % 3 - 1) * 0.45 * z, ((i / 3) % 3 - 1) * 0.22 * z, z);
    const Eigen::Vector3d t = aim - r * centre;
    cv::imwrite((dir / fmt::format("view{:02d}.png", i)).string(), Render(k, rays, board, r, t, &rng));
    const auto params = k.Params();
    true_corners->emplace_back();
    for (int row = 0; row < board.rows; ++row)
      for (int col = 0; col < board.cols; ++col) {
        const Eigen::Vector3d p = r * Eigen::Vector3d(col * s, row * s, 0.0) + t;
        Eigen::Vector2d px;
        EXPECT_TRUE(ImgFromCam(params.data(), p.data(), px.data()));
        true_corners->back().push_back(px);
      }
  }
  return dir;
}

// Twelve rendered views of a 9x6 board (40 mm squares), shared by the tests of the suite.
class RenderedBoards : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = RenderViews(Intrinsics::Tsd(), ParseBoardSize("9x6", 40.0), 12, &true_corners_);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  // Largest distance of a detected corner from the nearest true corner (the detectors may
  // start at either end of the board: a 180° turn looks the same).
  static double MaxCornerError(const CheckerboardView& view, const std::vector<Eigen::Vector2d>& truth) {
    double worst = 0.0;
    for (const Eigen::Vector2d& c : view.corners_px) {
      double nearest = 1e9;
      for (const Eigen::Vector2d& t : truth) nearest = std::min(nearest, (c - t).norm());
      worst = std::max(worst, nearest);
    }
    return worst;
  }
  static std::filesystem::path dir_;
  static std::vector<std::vector<Eigen::Vector2d>> true_corners_;
};
std::filesystem::path RenderedBoards::dir_;
std::vector<std::vector<Eigen::Vector2d>> RenderedBoards::true_corners_;

// Measured: RMS 0.137 px; f 750.33 ± 1.39, cx 639.84 ± 0.48, k1 0.0886 ± 0.0018,
// k2 −0.1878 ± 0.0029 (truth 750, 640, 0.0904, −0.1893).
TEST_F(RenderedBoards, RecoversTheTsdIntrinsics) {
  const Intrinsics truth = Intrinsics::Tsd();
  const CheckerboardBoard board = ParseBoardSize("9x6", 40.0);
  CheckerboardOptions options;
  CheckerboardDetections detections = DetectCheckerboards(dir_, board, options);
  EXPECT_EQ(detections.views.size(), 12u);
  EXPECT_GE(detections.NumFound(), 10);
  const CheckerboardCalibration result = CalibrateFromCheckerboards(&detections, board, options);
  std::printf("%s", FormatCheckerboardReport(detections, result).c_str());
  const Intrinsics& k = result.intrinsics;
  EXPECT_LT(result.rms_px, 0.25);
  // Rendering and corner detection have small systematic errors the statistical sigma does
  // not cover; the bars are a few sigma or a fraction of a pixel, whichever is larger.
  EXPECT_NEAR(k.fx, truth.fx, std::max(3 * result.sigma[0], 1.0));
  EXPECT_NEAR(k.fy, truth.fy, std::max(3 * result.sigma[1], 1.0));
  EXPECT_NEAR(k.cx, truth.cx, std::max(3 * result.sigma[2], 1.0));
  EXPECT_NEAR(k.cy, truth.cy, std::max(3 * result.sigma[3], 1.0));
  EXPECT_NEAR(k.k1, truth.k1, std::max(3 * result.sigma[4], 0.005));
  EXPECT_NEAR(k.k2, truth.k2, std::max(3 * result.sigma[5], 0.01));
  EXPECT_EQ(k.p1, 0.0);
  EXPECT_EQ(k.k3, 0.0);
  for (int i = 0; i < 6; ++i) EXPECT_GT(result.sigma[i], 0.0) << i;
  const std::filesystem::path png = dir_ / "corners.png";
  WriteCheckerboardPicture(png, dir_, detections, result, board);
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
  std::filesystem::remove(png);
}

// Both detectors find the true corners (the sector-based one is slower: ~2 s per 1280x720 image).
TEST_F(RenderedBoards, DetectorsFindTheTrueCorners) {
  const CheckerboardBoard board = ParseBoardSize("9x6", 40.0);
  const std::filesystem::path sub = dir_ / "two";
  std::filesystem::create_directories(sub);
  const std::vector<int> picked = {1, 4};
  for (int i : picked) std::filesystem::copy_file(dir_ / fmt::format("view{:02d}.png", i), sub / fmt::format("view{:02d}.png", i));
  CheckerboardOptions classic, sector;
  sector.sector_based = true;
  for (const CheckerboardOptions& options : {classic, sector}) {
    const CheckerboardDetections d = DetectCheckerboards(sub, board, options);
    ASSERT_EQ(d.NumFound(), 2);
    for (size_t v = 0; v < picked.size(); ++v) {
      const double worst = MaxCornerError(d.views[v], true_corners_[picked[v]]);
      std::printf("%s view %d: max corner error %.3f px\n", options.sector_based ? "sector-based" : "classic", picked[v],
                  worst);
      EXPECT_LT(worst, 0.8);
    }
  }
  std::filesystem::remove_all(sub);
}

TEST(CheckerboardCalibration, BadInputIsAClearError) {
  EXPECT_THROW(ParseBoardSize("9-6", 25), OptionError);
  EXPECT_THROW(ParseBoardSize("7x7", 25), OptionError);
  EXPECT_THROW(ParseBoardSize("9x6", 0), OptionError);
  EXPECT_THROW(DetectCheckerboards("/nonexistent/folder", ParseBoardSize("9x6", 25), {}), FileError);
  // A folder whose images show no board: refused with the count.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / fmt::format("mvtrack_noboard_{}", getpid());
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 3; ++i)
    cv::imwrite((dir / fmt::format("empty{}.png", i)).string(), cv::Mat(120, 160, CV_8UC1, cv::Scalar(100)));
  CheckerboardDetections detections = DetectCheckerboards(dir, ParseBoardSize("9x6", 25), {});
  try {
    CalibrateFromCheckerboards(&detections, ParseBoardSize("9x6", 25), {});
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("found in 0 of 3 views"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mvtrack
