#include "mvtrack/calibration/observations.h"

#include <cmath>

#include <Eigen/SVD>
#include <fmt/format.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {


std::string KnownCameras(const SceneConfig& scene) {
  std::string list;
  for (const auto& c : scene.cameras) list += (list.empty() ? "" : ", ") + c.name;
  return list;
}

}  // namespace

std::vector<CameraObservations> CollectObservations(const SceneConfig& scene,
                                                    const ImageAnnotations& annotations,
                                                    std::vector<std::string>* warnings) {
  std::vector<CameraObservations> by_camera(scene.cameras.size());
  std::vector<bool> seen(scene.cameras.size(), false);
  for (const CameraAnnotations& cam : annotations.cameras) {
    const CameraConfig* config = scene.FindCamera(cam.camera);
    if (config == nullptr)
      ThrowDataError(annotations.source, cam.points.empty() ? 0 : cam.points.front().line,
                     fmt::format("annotations name camera '{}' which the rig config '{}' does not have "
                                 "(known cameras: {})",
                                 cam.camera, scene.name, KnownCameras(scene)));
    const int index = static_cast<int>(config - scene.cameras.data());
    if (seen[index])
      ThrowDataError(annotations.source, cam.points.empty() ? 0 : cam.points.front().line,
                     fmt::format("annotations list camera '{}' twice", cam.camera));
    seen[index] = true;
    CameraObservations& out = by_camera[index];
    out.camera_index = index;
    out.camera = cam.camera;
    for (const PointAnnotation& p : cam.points) {
      // A moving camera's clicks name their video frame; the mount calibration uses them.
      if (p.frame >= 0) {
        if (!config->moving)
          ThrowDataError(annotations.source, p.line,
                         fmt::format("annotations of camera '{}' name video frame {}, but the rig config does not make "
                                     "it moving (cameras[].moving); a stationary camera's clicks have no frame",
                                     cam.camera, p.frame));
        continue;
      }
      const LandmarkGroup* group = scene.FindLandmarkGroup(p.group);
      if (group == nullptr)
        ThrowDataError(annotations.source, p.line,
                       fmt::format("annotations of camera '{}': unknown landmark group '{}'", cam.camera, p.group));
      const LandmarkPoint* point = group->Find(p.point);
      if (point == nullptr)
        ThrowDataError(annotations.source, p.line,
                       fmt::format("annotations of camera '{}': landmark group '{}' has no point '{}'", cam.camera,
                                   p.group, p.point));
      if (!p.pixel) continue;
      const Eigen::Vector2d& px = *p.pixel;
      if (!std::isfinite(px.x()) || !std::isfinite(px.y()))
        ThrowDataError(annotations.source, p.line,
                       fmt::format("annotations of camera '{}': {}.{} has a non-finite pixel ({}, {})", cam.camera,
                                   p.group, p.point, px.x(), px.y()));
      if (!config->intrinsics.InImage(px.x(), px.y())) {
        warnings->push_back(fmt::format(
            "camera '{}'{}: {}.{} at ({}, {}) lies outside the {}x{} image; point ignored", cam.camera,
            p.line > 0 ? fmt::format(" (line {})", p.line) : std::string(), p.group, p.point, px.x(), px.y(), config->intrinsics.width_px,
            config->intrinsics.height_px));
        continue;
      }
      LandmarkObservation obs;
      obs.group_index = static_cast<int>(group - scene.landmarks.data());
      obs.movable = group->movable;
      obs.group = p.group;
      obs.point = p.point;
      obs.line = p.line;
      obs.nominal_point_in_world = point->position_in_world;
      obs.pixel = px;
      out.points.push_back(obs);
    }
  }
  std::vector<CameraObservations> result;
  for (size_t i = 0; i < by_camera.size(); ++i)
    if (seen[i]) result.push_back(std::move(by_camera[i]));
  return result;
}

std::string DegeneracyReason(const std::vector<LandmarkObservation>& points, const CalibrationOptions& options) {
  const int n = static_cast<int>(points.size());
  if (n < options.min_points_per_camera)
    return fmt::format("{} annotated point{}, need at least {}", n, n == 1 ? "" : "s",
                       options.min_points_per_camera);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.nominal_point_in_world;
  mean /= n;
  Eigen::MatrixXd centred(n, 3);
  for (int i = 0; i < n; ++i) centred.row(i) = (points[i].nominal_point_in_world - mean).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  // Second singular value / sqrt(n): RMS distance of the points from their best line.
  if (svd.singularValues()(1) / std::sqrt(static_cast<double>(n)) < options.collinear_tolerance_m)
    return "annotated points are collinear (pose not determined)";
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (points[i].group == points[j].group && points[i].point == points[j].point)
        return fmt::format("point {}.{} annotated twice", points[i].group, points[i].point);
  return "";
}

}  // namespace mvtrack
