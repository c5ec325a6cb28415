#include "mvtrack/ui/trial_images.h"

#include <cmath>
#include <filesystem>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "mvtrack/camera/camera.h"
#include "mvtrack/ui/frame_source.h"
#include "mvtrack/ui/web_server.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

// Canvas look: dark grey floor with a 100 px grid, landmarks in a faint blue-grey.
const cv::Scalar kCanvasColour(58, 56, 54);
const cv::Scalar kGridColour(66, 64, 62);
const cv::Scalar kLandmarkColour(120, 110, 100);
constexpr int kGridStepPx = 100;

std::optional<CameraPoses> TryReadPoses(const std::filesystem::path& path) {
  try {
    return ReadCameraPoses(path);
  } catch (const InputError& e) {
    MVTRACK_LOG_WARN("{}: not used for the canvas: {}", path.string(), e.what());
    return std::nullopt;
  }
}

void DrawLandmarks(cv::Mat& canvas, const SceneConfig& scene, const Camera& camera, const CameraPoses* poses) {
  for (const LandmarkGroup& group : scene.landmarks) {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (poses != nullptr)
      if (const GroupOffset* o = poses->FindOffset(group.name)) offset = Eigen::Vector3d(o->dx_m, o->dy_m, 0.0);
    std::vector<cv::Point> outline;
    for (const std::string& name : group.outline)
      if (const LandmarkPoint* point = group.Find(name))
        if (const auto pixel = camera.ProjectWorld(point->position_in_world + offset))
          outline.emplace_back(cvRound(pixel->x()), cvRound(pixel->y()));
    if (outline.size() >= 3) {
      cv::Mat fill = canvas.clone();
      cv::fillPoly(fill, std::vector<std::vector<cv::Point>>{outline}, kLandmarkColour * 0.7, cv::LINE_AA);
      cv::addWeighted(fill, 0.35, canvas, 0.65, 0.0, canvas);
      cv::polylines(canvas, outline, true, kLandmarkColour, 2, cv::LINE_AA);
    }
    for (const LandmarkPoint& point : group.points)
      if (const auto pixel = camera.ProjectWorld(point.position_in_world + offset))
        cv::circle(canvas, cv::Point(cvRound(pixel->x()), cvRound(pixel->y())), 6, kLandmarkColour, 2, cv::LINE_AA);
  }
}

ImageBgr8 FromMat(const cv::Mat& mat) {
  ImageBgr8 image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.bgr.assign(mat.data, mat.data + mat.total() * mat.elemSize());
  return image;
}

}  // namespace

CanvasPoses FindCanvasPoses(const TrialFiles& trial) {
  const auto truth = trial.TrueCameraPosesPath();
  if (std::filesystem::exists(truth))
    if (auto poses = TryReadPoses(truth)) return {std::move(poses), truth.filename().string()};
  if (trial.camera_poses)
    if (auto poses = TryReadPoses(*trial.camera_poses)) return {std::move(poses), trial.camera_poses->filename().string()};
  return {std::nullopt, ""};
}

TrialImage LoadTrialImage(const TrialFiles& trial, const SceneConfig& scene, const CameraConfig& camera,
                          const CanvasPoses& canvas_poses, int background_frames, int frame) {
  const Intrinsics& intrinsics = camera.intrinsics;
  const auto video = trial.videos.find(camera.name);
  if (frame >= 0 && video == trial.videos.end())
    throw NotFoundError(fmt::format("camera '{}' has no video to show frame {} of", camera.name, frame));
  if (video != trial.videos.end()) {
    ImageBgr8 background;
    std::string source;
    if (frame >= 0) {
      background = FrameSource(video->second, FrameSourceOptions{}).Decode(frame);
      source = fmt::format("video frame {}", frame);
    } else {
      background = MedianBackground(video->second, background_frames);
      source = fmt::format("video background (median of {} frames)", background_frames);
    }
    if (background.width != intrinsics.width_px || background.height != intrinsics.height_px) {
      // A video recorded (or rendered) at a lower resolution: shown in the camera's pixels so
      // clicks are in the calibration's coordinates. Another aspect ratio is not that camera.
      if (std::abs(background.width * intrinsics.height_px - background.height * intrinsics.width_px) >
          std::max(intrinsics.width_px, intrinsics.height_px))
        throw DataError(fmt::format("{}: video is {}x{}, camera '{}' is {}x{} (another aspect ratio)",
                                    video->second.string(), background.width, background.height, camera.name,
                                    intrinsics.width_px, intrinsics.height_px));
      source += fmt::format(", scaled from {}x{}", background.width, background.height);
      cv::Mat small(background.height, background.width, CV_8UC3, background.bgr.data());
      cv::Mat scaled;
      cv::resize(small, scaled, cv::Size(intrinsics.width_px, intrinsics.height_px), 0, 0, cv::INTER_LINEAR);
      background = FromMat(scaled);
    }
    return {std::move(background), source};
  }

  cv::Mat canvas(intrinsics.height_px, intrinsics.width_px, CV_8UC3, kCanvasColour);
  for (int x = kGridStepPx; x < canvas.cols; x += kGridStepPx)
    cv::line(canvas, {x, 0}, {x, canvas.rows - 1}, kGridColour, 1);
  for (int y = kGridStepPx; y < canvas.rows; y += kGridStepPx)
    cv::line(canvas, {0, y}, {canvas.cols - 1, y}, kGridColour, 1);

  const TsdPose* pose = canvas_poses.poses ? canvas_poses.poses->Find(camera.name) : nullptr;
  std::string pose_source = canvas_poses.source;
  if (pose == nullptr && camera.initial_pose) {
    pose = &*camera.initial_pose;
    pose_source = "config initial_pose";
  }
  if (pose == nullptr) return {FromMat(canvas), "canvas (no video, no pose to draw landmarks from)"};
  const Camera model(camera.name, intrinsics, WorldFromCamFromTsd(*pose));
  DrawLandmarks(canvas, scene, model, canvas_poses.poses && canvas_poses.poses->Find(camera.name) ? &*canvas_poses.poses : nullptr);
  return {FromMat(canvas), "canvas (no video): landmarks drawn faintly from " + pose_source};
}

std::string EncodePngString(const ImageBgr8& image) {
  const std::vector<std::uint8_t> bytes = EncodePng(image);
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace mvtrack
