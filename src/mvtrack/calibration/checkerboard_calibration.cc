#include "mvtrack/calibration/checkerboard_calibration.h"

#include <algorithm>
#include <cmath>
#include <regex>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {
namespace {

const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"};
constexpr int kSubpixelMaxIterations = 50;
constexpr double kSubpixelEpsilon = 1e-3;

bool IsImage(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(kImageExtensions.begin(), kImageExtensions.end(), ext) != kImageExtensions.end();
}

CheckerboardView Detect(const cv::Mat& bgr_or_gray, std::string name, const CheckerboardBoard& board,
                        const CheckerboardOptions& options) {
  cv::Mat gray;
  if (bgr_or_gray.channels() == 1) gray = bgr_or_gray;
  else cv::cvtColor(bgr_or_gray, gray, cv::COLOR_BGR2GRAY);
  const cv::Size pattern(board.cols, board.rows);
  std::vector<cv::Point2f> corners;
  CheckerboardView view;
  view.name = std::move(name);
  if (options.sector_based) {
    view.found = cv::findChessboardCornersSB(gray, pattern, corners, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY);
  } else {
    view.found = cv::findChessboardCorners(gray, pattern, corners,
                                           cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (view.found)
      cv::cornerSubPix(gray, corners, cv::Size(options.subpixel_window_px, options.subpixel_window_px),
                       cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, kSubpixelMaxIterations,
                                        kSubpixelEpsilon));
  }
  if (view.found)
    for (const cv::Point2f& c : corners) view.corners_px.emplace_back(c.x, c.y);
  return view;
}

// Frames sampled evenly over a video, read sequentially (seeking is unreliable in some codecs).
void DetectInVideo(const std::filesystem::path& video, const CheckerboardBoard& board,
                   const CheckerboardOptions& options, CheckerboardDetections* out) {
  cv::VideoCapture capture(video.string());
  if (!capture.isOpened()) throw FileError(fmt::format("{}: cannot open the video", video.string()));
  const int num_frames = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_COUNT));
  if (num_frames <= 0) throw FileError(fmt::format("{}: the video reports no frames", video.string()));
  const int wanted = std::min(options.video_frames, num_frames);
  std::vector<int> picks;
  for (int k = 0; k < wanted; ++k) picks.push_back(static_cast<int>((k + 0.5) * num_frames / wanted));
  ProgressReporter progress("checkerboard detection", wanted);
  cv::Mat frame;
  size_t next = 0;
  for (int f = 0; next < picks.size() && capture.read(frame); ++f) {
    if (f != picks[next]) continue;
    out->width_px = frame.cols;
    out->height_px = frame.rows;
    out->views.push_back(Detect(frame, fmt::format("frame {}", f), board, options));
    if (out->views.back().found && out->first_found_frame < 0) out->first_found_frame = f;
    progress.Update(static_cast<int64_t>(++next));
  }
  progress.Finish();
}

}  // namespace

void CheckerboardBoard::Check() const {
  MVTRACK_CHECK_OPTION(cols >= 2 && rows >= 2, "the board needs at least 2x2 inner corners, got {}x{}", cols, rows);
  MVTRACK_CHECK_OPTION(cols != rows,
                       "a board with as many inner corners across as down ({}x{}) has an ambiguous orientation", cols,
                       rows);
  MVTRACK_CHECK_OPTION(square_mm > 0 && std::isfinite(square_mm), "--square-mm must be > 0, got {}", square_mm);
}

CheckerboardBoard ParseBoardSize(const std::string& cols_x_rows, double square_mm) {
  static const std::regex pattern(R"((\d+)[xX](\d+))");
  std::smatch m;
  if (!std::regex_match(cols_x_rows, m, pattern))
    throw OptionError(fmt::format("--board: expected COLSxROWS inner corners such as 9x6, got '{}'", cols_x_rows));
  CheckerboardBoard board;
  board.cols = std::stoi(m[1]);
  board.rows = std::stoi(m[2]);
  board.square_mm = square_mm;
  board.Check();
  return board;
}

int CheckerboardDetections::NumFound() const {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [](const auto& v) { return v.found; }));
}

CheckerboardDetections DetectCheckerboards(const std::filesystem::path& images_or_video, const CheckerboardBoard& board,
                                           const CheckerboardOptions& options) {
  board.Check();
  options.Check();
  CheckerboardDetections out;
  if (!std::filesystem::is_directory(images_or_video)) {
    if (!std::filesystem::exists(images_or_video))
      throw FileError(fmt::format("{}: no such image folder or video", images_or_video.string()));
    DetectInVideo(images_or_video, board, options, &out);
    return out;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(images_or_video))
    if (entry.is_regular_file() && IsImage(entry.path())) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw FileError(fmt::format("{}: no images (png, jpg, bmp, tif) in the folder", images_or_video.string()));
  ProgressReporter progress("checkerboard detection", static_cast<int64_t>(files.size()), "images");
  for (const auto& file : files) {
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw FileError(fmt::format("{}: cannot read the image", file.string()));
    if (out.width_px == 0) {
      out.width_px = image.cols;
      out.height_px = image.rows;
    } else if (image.cols != out.width_px || image.rows != out.height_px) {
      throw FileError(fmt::format("{}: {}x{} pixels, but the first image has {}x{}", file.string(), image.cols,
                                  image.rows, out.width_px, out.height_px));
    }
    out.views.push_back(Detect(image, file.filename().string(), board, options));
    if (out.views.back().found && out.first_found.empty()) out.first_found = file;
    progress.Update(static_cast<int64_t>(out.views.size()));
  }
  progress.Finish();
  return out;
}

CheckerboardCalibration CalibrateFromCheckerboards(CheckerboardDetections* detections, const CheckerboardBoard& board,
                                                   const CheckerboardOptions& options) {
  options.Check();
  CheckerboardCalibration result;
  const int found = detections->NumFound();
  if (found < options.min_views)
    throw DataError(fmt::format("the {}x{} board was found in {} of {} views; calibration needs at least {} "
                                "(calibration.checkerboard.min_views), tilted in different directions",
                                board.cols, board.rows, found, detections->views.size(), options.min_views));
  std::vector<cv::Point3f> object;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      object.emplace_back(static_cast<float>(c * board.square_mm / 1000.0), static_cast<float>(r * board.square_mm / 1000.0), 0.0f);
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<CheckerboardView*> used;
  for (CheckerboardView& v : detections->views) {
    if (!v.found) continue;
    object_points.push_back(object);
    image_points.emplace_back();
    for (const auto& c : v.corners_px) image_points.back().emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
    used.push_back(&v);
  }
  int flags = 0;
  if (!options.tangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (!options.k3) flags |= cv::CALIB_FIX_K3;
  cv::Mat camera_matrix = cv::Mat::eye(3, 3, CV_64F), dist = cv::Mat::zeros(5, 1, CV_64F);
  cv::Mat std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  result.rms_px = cv::calibrateCamera(object_points, image_points, cv::Size(detections->width_px, detections->height_px),
                                      camera_matrix, dist, rvecs, tvecs, std_intrinsics, std_extrinsics, per_view, flags);
  Intrinsics& k = result.intrinsics;
  k.fx = camera_matrix.at<double>(0, 0);
  k.fy = camera_matrix.at<double>(1, 1);
  k.cx = camera_matrix.at<double>(0, 2);
  k.cy = camera_matrix.at<double>(1, 2);
  k.k1 = dist.at<double>(0);
  k.k2 = dist.at<double>(1);
  k.p1 = dist.at<double>(2);
  k.p2 = dist.at<double>(3);
  k.k3 = dist.at<double>(4);
  k.width_px = detections->width_px;
  k.height_px = detections->height_px;
  // OpenCV's order: fx, fy, cx, cy, k1, k2, p1, p2, k3, … — the same as Intrinsics::Params().
  for (int i = 0; i < Intrinsics::kNumParams && i < std_intrinsics.rows; ++i)
    result.sigma[i] = std_intrinsics.at<double>(i);
  result.num_views = static_cast<int>(used.size());
  for (size_t i = 0; i < used.size(); ++i) {
    used[i]->rms_px = per_view.at<double>(static_cast<int>(i));
    if (used[i]->rms_px > options.view_warning_px)
      result.warnings.push_back(fmt::format("{}: RMS {:.2f} px (warning above {} px): blurred or mis-detected board?",
                                            used[i]->name, used[i]->rms_px, options.view_warning_px));
  }
  MVTRACK_LOG_INFO("calibrate-intrinsics: {} views, RMS {:.3f} px, f = {:.1f}, {:.1f} px", result.num_views,
                   result.rms_px, k.fx, k.fy);
  return result;
}

std::string FormatCheckerboardReport(const CheckerboardDetections& detections, const CheckerboardCalibration& result) {
  static const char* names[Intrinsics::kNumParams] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
  std::string s = fmt::format("Checkerboard calibration: board found in {} of {} views ({}x{} px), RMS {:.3f} px\n\n",
                              detections.NumFound(), detections.views.size(), detections.width_px,
                              detections.height_px, result.rms_px);
  const auto params = result.intrinsics.Params();
  for (int i = 0; i < Intrinsics::kNumParams; ++i) {
    const int decimals = i < 4 ? 2 : 5;
    if (result.sigma[i] == 0.0 && params[i] == 0.0)
      s += fmt::format("  {:<3} {:>11.{}f}  (held at 0)\n", names[i], params[i], decimals);
    else
      s += fmt::format("  {:<3} {:>11.{}f} ± {:.{}f}\n", names[i], params[i], decimals, result.sigma[i], decimals);
  }
  s += "\n  Per view (RMS px):\n";
  for (const CheckerboardView& v : detections.views)
    s += v.found ? fmt::format("    {:<24} {:6.3f}\n", v.name, v.rms_px)
                 : fmt::format("    {:<24} board not found\n", v.name);
  if (!result.warnings.empty()) s += "\n  Warnings:\n";
  for (const std::string& w : result.warnings) s += "    - " + w + "\n";
  return s;
}

void WriteCheckerboardPicture(const std::filesystem::path& png, const std::filesystem::path& images_or_video,
                              const CheckerboardDetections& detections, const CheckerboardCalibration& result,
                              const CheckerboardBoard& board) {
  cv::Mat canvas;
  if (!detections.first_found.empty()) {
    canvas = cv::imread(detections.first_found.string(), cv::IMREAD_COLOR);
  } else if (detections.first_found_frame >= 0) {
    cv::VideoCapture capture(images_or_video.string());
    capture.set(cv::CAP_PROP_POS_FRAMES, detections.first_found_frame);
    capture.read(canvas);
  }
  if (canvas.empty()) canvas = cv::Mat(detections.height_px, detections.width_px, CV_8UC3, cv::Scalar(64, 64, 64));
  // Dim the background so the corners stand out.
  canvas = canvas * 0.5;
  int index = 0;
  for (const CheckerboardView& v : detections.views) {
    if (!v.found) continue;
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((index++ * 37) % 180, 255, 255)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Scalar colour(bgr.at<cv::Vec3b>(0)[0], bgr.at<cv::Vec3b>(0)[1], bgr.at<cv::Vec3b>(0)[2]);
    auto at = [&](int r, int c) {
      const Eigen::Vector2d& p = v.corners_px[static_cast<size_t>(r * board.cols + c)];
      return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
    };
    const std::vector<cv::Point> outline = {at(0, 0), at(0, board.cols - 1), at(board.rows - 1, board.cols - 1),
                                            at(board.rows - 1, 0)};
    cv::polylines(canvas, outline, true, colour, 1, cv::LINE_AA);
    for (const auto& p : v.corners_px)
      cv::circle(canvas, cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))), 3,
                 colour, cv::FILLED, cv::LINE_AA);
  }
  const std::string label = fmt::format("{} views, RMS {:.3f} px, f = {:.1f} px, k1 = {:.4f}, k2 = {:.4f}",
                                        result.num_views, result.rms_px, result.intrinsics.fx, result.intrinsics.k1,
                                        result.intrinsics.k2);
  cv::putText(canvas, label, cv::Point(12, 28), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 2,
              cv::LINE_AA);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", canvas, bytes)) throw FileError("PNG encoding failed");
  WriteFileAtomically(png, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace mvtrack
