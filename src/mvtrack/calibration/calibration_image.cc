#include "mvtrack/calibration/calibration_image.h"

#include <cstring>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "mvtrack/camera/camera.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

const cv::Scalar kClickColour(60, 220, 60);
const cv::Scalar kReprojectionColour(40, 40, 255);
const cv::Scalar kOutlineColour(0, 220, 255);
const cv::Scalar kTextColour(255, 255, 255);
const cv::Scalar kBlankColour(40, 40, 40);
constexpr int kSamplesPerEdge = 40;

cv::Point ToPoint(const Eigen::Vector2d& p) { return cv::Point(cvRound(p.x()), cvRound(p.y())); }

void DrawText(cv::Mat& canvas, const std::string& text, cv::Point at, double scale = 0.6) {
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, kTextColour, 1, cv::LINE_AA);
}

void DrawOutlines(cv::Mat& canvas, const SceneConfig& scene, const CalibrationResult& result, const Camera& camera) {
  for (const LandmarkGroup& group : scene.landmarks) {
    if (group.outline.size() < 2) continue;
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    for (const auto& o : result.offsets)
      if (o.group == group.name) offset = o.offset_m;
    for (size_t i = 0; i < group.outline.size(); ++i) {
      const LandmarkPoint* a = group.Find(group.outline[i]);
      const LandmarkPoint* b = group.Find(group.outline[(i + 1) % group.outline.size()]);
      if (a == nullptr || b == nullptr) continue;
      std::optional<Eigen::Vector2d> previous;
      for (int s = 0; s <= kSamplesPerEdge; ++s) {
        const double t = static_cast<double>(s) / kSamplesPerEdge;
        Eigen::Vector3d x = (1 - t) * a->position_in_world + t * b->position_in_world;
        x.head<2>() += offset;
        const auto pixel = camera.ProjectWorld(x);
        if (pixel && previous) cv::line(canvas, ToPoint(*previous), ToPoint(*pixel), kOutlineColour, 2, cv::LINE_AA);
        previous = pixel;
      }
    }
  }
}

}  // namespace

ImageBgr8 DrawCalibrationImage(const SceneConfig& scene, const CalibrationResult& result, const std::string& camera,
                               const CameraAnnotations* annotations, const ImageBgr8* background) {
  const CameraConfig* config = scene.FindCamera(camera);
  MVTRACK_CHECK(config != nullptr);
  const int width = config->intrinsics.width_px;
  const int height = config->intrinsics.height_px;
  cv::Mat canvas(height, width, CV_8UC3, kBlankColour);
  if (background != nullptr && !background->empty()) {
    const cv::Mat bg(background->height, background->width, CV_8UC3, const_cast<std::uint8_t*>(background->bgr.data()));
    if (bg.cols == width && bg.rows == height) bg.copyTo(canvas);
    else cv::resize(bg, canvas, canvas.size());
  }
  const CameraCalibration* calib = result.Find(camera);
  if (calib != nullptr && calib->solved) {
    const Camera cam(camera, config->intrinsics, calib->world_from_cam);
    DrawOutlines(canvas, scene, result, cam);
    for (const PointResidual& r : calib->points) {
      cv::circle(canvas, ToPoint(r.observed_px), 7, kClickColour, 2, cv::LINE_AA);
      if (r.reprojected_px) {
        cv::line(canvas, ToPoint(r.observed_px), ToPoint(*r.reprojected_px), kReprojectionColour, 1, cv::LINE_AA);
        cv::drawMarker(canvas, ToPoint(*r.reprojected_px), kReprojectionColour, cv::MARKER_CROSS, 14, 2, cv::LINE_AA);
      }
      DrawText(canvas, fmt::format("{}.{} {:.1f}px", r.group, r.point, r.residual_px),
               ToPoint(r.observed_px) + cv::Point(10, -10), 0.5);
    }
    DrawText(canvas, fmt::format("{}: {} points, RMS {:.2f} px, max {:.2f} px", camera, calib->num_points,
                                 calib->rms_px, calib->max_px),
             cv::Point(10, 30));
  } else {
    if (annotations != nullptr)
      for (const PointAnnotation& p : annotations->points)
        if (p.pixel) cv::circle(canvas, ToPoint(*p.pixel), 7, kClickColour, 2, cv::LINE_AA);
    DrawText(canvas, fmt::format("{}: left out ({})", camera, calib ? calib->left_out_reason : "not calibrated"),
             cv::Point(10, 30));
  }
  DrawText(canvas, "o click   x reprojection   - landmark outline", cv::Point(10, height - 15), 0.5);
  ImageBgr8 out;
  out.width = width;
  out.height = height;
  out.bgr.resize(static_cast<size_t>(width) * height * 3);
  for (int r = 0; r < height; ++r) std::memcpy(out.bgr.data() + static_cast<size_t>(r) * width * 3, canvas.ptr(r), width * 3);
  return out;
}

}  // namespace mvtrack
