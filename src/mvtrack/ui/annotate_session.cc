#include "mvtrack/ui/annotate_session.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/camera/camera.h"
#include "mvtrack/ui/annotate_requests.h"
#include "mvtrack/ui/frame_source.h"
#include "mvtrack/ui/json_util.h"
#include "mvtrack/ui/trial_file_guard.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

constexpr int kSideFileVersion = 1;

std::string PointKey(const std::string& group, const std::string& point) { return group + "/" + point; }

Json CameraJson(const SessionCamera& camera) {
  Json points = Json::array();
  for (const SessionPoint& p : camera.points)
    points.push_back({{"group", p.group}, {"point", p.point}, {"state", PointStateName(p.state)},
                      {"pixel", PixelToJson(p.pixel)}, {"review", p.review}});
  Json json = {{"name", camera.name}, {"camera", camera.camera}, {"frame", camera.frame},
               {"width", camera.width_px}, {"height", camera.height_px},
               {"skipped", camera.skipped}, {"points", points}, {"transfer", nullptr}};
  if (camera.transfer)
    json["transfer"] = {{"outcome", TransferOutcomeName(camera.transfer->outcome)},
                        {"detail", camera.transfer->detail},
                        {"max_shift_px", camera.transfer->max_shift_px}};
  return json;
}

}  // namespace

const char* PointStateName(PointState state) {
  switch (state) {
    case PointState::kTodo: return "todo";
    case PointState::kPlaced: return "placed";
    case PointState::kInvisible: return "invisible";
  }
  return "?";
}

AnnotateSession::AnnotateSession(RigConfig config, TrialFiles trial, const AnnotateSessionOptions& options,
                                 const std::optional<TrialFiles>& from_trial)
    : config_(std::move(config)), trial_(std::move(trial)), options_(options) {
  options_.calibration.Check();
  options_.transfer.Check();
  // The served pictures come from the trial's own videos only: one that is a link out of the
  // folder is refused here, before any request (as `mvtrack view` does).
  const TrialFileGuard guard(trial_.dir);
  for (auto& [camera, video] : trial_.videos) video = guard.Resolve(video.filename().string());
  canvas_poses_ = FindCanvasPoses(trial_);
  cameras_ = NewSessionCameras(config_.scene);
  std::optional<ImageAnnotations> existing;
  if (trial_.annotations) existing = ReadImageAnnotations(*trial_.annotations);
  AddMovingCameraFrames(existing);
  LoadExisting(existing);
  if (from_trial) TransferFrom(*from_trial);
}

std::filesystem::path AnnotateSession::SideFilePath() const {
  return trial_.ObjectTrackingPath("imageannotations.annotate.json");
}

void AnnotateSession::AddMovingCameraFrames(const std::optional<ImageAnnotations>& existing) {
  for (const CameraConfig& camera : config_.scene.cameras) {
    if (!camera.moving) continue;
    std::set<int> frames;
    if (existing)
      if (const CameraAnnotations* clicked = existing->Find(camera.name))
        for (const PointAnnotation& p : clicked->points)
          if (p.frame >= 0) frames.insert(p.frame);
    const auto video = trial_.videos.find(camera.name);
    if (video != trial_.videos.end() && options_.moving_camera_frames > 0) {
      const int num_frames = FrameSource(video->second, FrameSourceOptions{}).num_frames();
      const int n = options_.moving_camera_frames;
      for (int k = 1; k <= n && num_frames > 0; ++k)
        frames.insert(static_cast<int>(static_cast<int64_t>(num_frames) * k / (n + 1)));
    } else if (frames.empty()) {
      MVTRACK_LOG_WARN("annotate: moving camera {} has no video ({}): none of its frames to click in", camera.name,
                       trial_.VideoPath(camera.name).filename().string());
    }
    for (const int frame : frames) cameras_.push_back(NewSessionCamera(config_.scene, camera, frame));
  }
}

void AnnotateSession::LoadExisting(const std::optional<ImageAnnotations>& existing) {
  if (!existing) return;
  for (const CameraAnnotations& camera_annotations : existing->cameras) {
    if (!config_.scene.FindCamera(camera_annotations.camera))
      throw DataError(fmt::format("{}: camera '{}' is not in the rig config", trial_.annotations->string(),
                                  camera_annotations.camera));
    int unplaced = 0;
    for (const PointAnnotation& annotation : camera_annotations.points) {
      const auto it = std::find_if(cameras_.begin(), cameras_.end(), [&](const SessionCamera& c) {
        return c.camera == camera_annotations.camera && c.frame == annotation.frame;
      });
      if (it == cameras_.end()) {
        unplaced += annotation.pixel.has_value();
        continue;
      }
      for (SessionPoint& point : it->points)
        if (point.group == annotation.group && point.point == annotation.point) {
          point.pixel = annotation.pixel;
          point.state = annotation.pixel ? PointState::kPlaced : PointState::kInvisible;
        }
    }
    // A stationary camera's clicks with frames, or a moving camera's without: neither can be used.
    if (unplaced > 0)
      MVTRACK_LOG_WARN("annotate: {}: {} clicks of camera '{}' {}; they are not shown and the next save drops them",
                       trial_.annotations->string(), unplaced, camera_annotations.camera,
                       config_.scene.FindCamera(camera_annotations.camera)->moving
                           ? "have no video frame (a moving camera's clicks need one)"
                           : "name video frames (the camera is not moving)");
  }
  // The side file refines what the TSD file cannot say (todo vs invisible, review, skipped).
  const auto side = SideFilePath();
  if (!std::filesystem::exists(side)) return;
  Json json;
  try {
    json = Json::parse(ReadFileToString(side));
  } catch (const Json::parse_error& e) {
    throw ParseError(side.string(), 0, std::string("not valid JSON: ") + e.what());
  }
  if (!json.is_object() || json.value("version", 0) != kSideFileVersion || !json.contains("cameras")) {
    MVTRACK_LOG_WARN("{}: unknown format, ignored", side.string());
    return;
  }
  for (SessionCamera& camera : cameras_) {
    if (!json["cameras"].contains(camera.name)) continue;
    const Json& entry = json["cameras"][camera.name];
    camera.skipped = entry.value("skipped", false);
    if (!entry.contains("points")) continue;
    for (SessionPoint& point : camera.points) {
      const std::string key = PointKey(point.group, point.point);
      if (!entry["points"].contains(key)) continue;
      const Json& flags = entry["points"][key];
      point.review = flags.value("review", false) && point.pixel.has_value();
      if (!point.pixel && flags.value("state", "") == "todo") point.state = PointState::kTodo;
    }
  }
}

void AnnotateSession::TransferFrom(const TrialFiles& from_trial) {
  if (!from_trial.annotations)
    throw FileError(from_trial.dir.string() + ": no image annotations to start from (" +
                    from_trial.AnnotationsPath().filename().string() + ")");
  const ImageAnnotations source = ReadImageAnnotations(*from_trial.annotations);
  const CanvasPoses from_canvas = FindCanvasPoses(from_trial);
  for (SessionCamera& camera : cameras_) {
    // A moving camera's frames show other views in another trial: nothing to carry over.
    if (camera.frame >= 0) continue;
    const CameraAnnotations* source_camera = source.Find(camera.name);
    if (source_camera == nullptr) continue;
    const bool has_own = std::any_of(camera.points.begin(), camera.points.end(),
                                     [](const SessionPoint& p) { return p.state == PointState::kPlaced; });
    if (has_own) {
      CameraTransfer kept;
      kept.camera = camera.name;
      kept.detail = "already annotated in this trial: kept";
      camera.transfer = kept;
      continue;
    }
    const CameraConfig& camera_config = *config_.scene.FindCamera(camera.camera);
    const TrialImage source_image = LoadTrialImage(from_trial, config_.scene, camera_config, from_canvas,
                                                   options_.calibration.background_frames);
    CameraTransfer transfer =
        TransferCameraAnnotations(*source_camera, source_image.image, Image(camera.name).image, options_.transfer);
    if (transfer.outcome != TransferOutcome::kNotTransferred)
      for (const PointAnnotation& annotation : transfer.points.points)
        for (SessionPoint& point : camera.points)
          if (point.group == annotation.group && point.point == annotation.point) {
            point.pixel = annotation.pixel;
            point.state = annotation.pixel ? PointState::kPlaced : PointState::kInvisible;
            point.review = annotation.pixel && transfer.outcome == TransferOutcome::kCarried;
          }
    MVTRACK_LOG_INFO("annotate --from: {}: {}", camera.name, transfer.detail);
    transfer.points = {};
    camera.transfer = std::move(transfer);
  }
}

SessionCamera& AnnotateSession::FindCamera(const std::string& name) { return FindSessionCamera(cameras_, name); }

const SessionCamera& AnnotateSession::FindCamera(const std::string& name) const {
  return const_cast<AnnotateSession*>(this)->FindCamera(name);
}

const TrialImage& AnnotateSession::Image(const std::string& camera) {
  const auto it = images_.find(camera);
  if (it != images_.end()) return it->second;
  const SessionCamera& session_camera = FindCamera(camera);  // NotFoundError for an unknown one
  const CameraConfig* camera_config = config_.scene.FindCamera(session_camera.camera);
  MVTRACK_CHECK(camera_config != nullptr);
  TrialImage image = LoadTrialImage(trial_, config_.scene, *camera_config, canvas_poses_,
                                    options_.calibration.background_frames, session_camera.frame);
  return images_.emplace(camera, std::move(image)).first->second;
}

Json AnnotateSession::StateJson() const {
  std::lock_guard lock(mutex_);
  Json cameras = Json::array();
  for (const SessionCamera& camera : cameras_) {
    Json json = CameraJson(camera);
    const auto image = images_.find(camera.name);
    json["image_source"] = image != images_.end() ? Json(image->second.source) : Json(nullptr);
    cameras.push_back(json);
  }
  Json landmarks = Json::array();
  for (const LandmarkGroup& group : config_.scene.landmarks) {
    Json points = Json::array();
    for (const LandmarkPoint& p : group.points)
      points.push_back({{"name", p.name}, {"position", {p.position_in_world.x(), p.position_in_world.y(), p.position_in_world.z()}}});
    landmarks.push_back({{"group", group.name}, {"movable", group.movable}, {"points", points}, {"outline", group.outline}});
  }
  return {{"trial", trial_.prefix}, {"dir", trial_.dir.string()},
          {"annotations_path", trial_.AnnotationsPath().string()}, {"cameras", cameras}, {"landmarks", landmarks}};
}

std::string AnnotateSession::ImagePng(const std::string& camera) {
  std::lock_guard lock(mutex_);
  return EncodePngString(Image(camera).image);
}

Json AnnotateSession::SetPoint(const Json& body) {
  const PointEdit edit = ParsePointEdit(body);
  std::lock_guard lock(mutex_);
  Json result = {{"camera", CameraJson(ApplyPointEdit(cameras_, edit))}};
  result["saved"] = SaveLocked();
  return result;
}

Json AnnotateSession::SetCameraSkipped(const Json& body) {
  const CameraSkip skip = ParseCameraSkip(body);
  std::lock_guard lock(mutex_);
  Json result = {{"camera", CameraJson(ApplyCameraSkip(cameras_, skip))}};
  result["saved"] = SaveLocked();
  return result;
}

ImageAnnotations AnnotateSession::AnnotationsLocked() const {
  ImageAnnotations annotations;
  for (const SessionCamera& camera : cameras_) {
    if (camera.skipped) continue;
    if (std::none_of(camera.points.begin(), camera.points.end(), [](const SessionPoint& p) { return p.pixel.has_value(); }))
      continue;
    // A moving camera's frames are one camera of the file, each click with its frame.
    CameraAnnotations* out = annotations.Find(camera.camera);
    if (out == nullptr) {
      annotations.cameras.push_back(CameraAnnotations{camera.camera, {}});
      out = &annotations.cameras.back();
    }
    for (const SessionPoint& p : camera.points) out->points.push_back({p.group, p.point, p.pixel, 0, camera.frame});
  }
  return annotations;
}

ImageAnnotations AnnotateSession::CurrentAnnotations() const {
  std::lock_guard lock(mutex_);
  return AnnotationsLocked();
}

Json AnnotateSession::SaveLocked() {
  const ImageAnnotations annotations = AnnotationsLocked();
  Json side = {{"version", kSideFileVersion}, {"cameras", Json::object()}};
  int points_written = 0;
  for (const SessionCamera& camera : cameras_) {
    Json points = Json::object();
    for (const SessionPoint& p : camera.points) {
      points[PointKey(p.group, p.point)] = {{"state", PointStateName(p.state)}, {"review", p.review}};
      if (!camera.skipped && p.pixel) ++points_written;
    }
    side["cameras"][camera.name] = {{"skipped", camera.skipped}, {"points", points}};
  }
  const auto path = trial_.AnnotationsPath();
  WriteImageAnnotations(path, annotations);
  WriteFileAtomically(SideFilePath(), [&](std::ostream& out) { out << side.dump(2) << "\n"; });
  trial_.annotations = path;
  return {{"annotations_path", path.string()}, {"cameras_written", annotations.cameras.size()},
          {"points_written", points_written}};
}

Json AnnotateSession::Save() {
  std::lock_guard lock(mutex_);
  return SaveLocked();
}

Json AnnotateSession::Solve() const {
  std::lock_guard lock(mutex_);
  const ImageAnnotations annotations = AnnotationsLocked();
  if (annotations.cameras.empty()) throw DataError("nothing to solve: no camera has a placed point");
  CalibrationOptions options = options_.calibration;
  options.compare_starts = false;  // interactive: one joint solve is enough
  const CalibrationResult result = CalibrateTrial(config_.scene, annotations, options);

  std::map<std::string, Eigen::Vector3d> offsets;
  Json offsets_json = Json::array();
  for (const GroupOffsetResult& offset : result.offsets) {
    offsets[offset.group] = Eigen::Vector3d(offset.offset_m.x(), offset.offset_m.y(), 0.0);
    offsets_json.push_back({{"group", offset.group}, {"dx_m", offset.offset_m.x()}, {"dy_m", offset.offset_m.y()}});
  }
  Json cameras = Json::array();
  for (const CameraCalibration& calibration : result.cameras) {
    Json camera = {{"camera", calibration.camera}, {"solved", calibration.solved},
                   {"reason", calibration.left_out_reason}, {"num_points", calibration.num_points},
                   {"rms_px", calibration.rms_px}, {"max_px", calibration.max_px}};
    Json points = Json::array();
    for (const PointResidual& p : calibration.points)
      points.push_back({{"group", p.group}, {"point", p.point}, {"observed", PixelToJson(p.observed_px)},
                        {"reprojected", PixelToJson(p.reprojected_px)},
                        {"residual_px", std::isfinite(p.residual_px) ? Json(p.residual_px) : Json(nullptr)},
                        {"outlier", p.outlier}});
    camera["points"] = points;
    Json landmarks = Json::array();
    if (calibration.solved) {
      const Camera model(calibration.camera, config_.scene.FindCamera(calibration.camera)->intrinsics,
                         calibration.world_from_cam);
      for (const LandmarkGroup& group : config_.scene.landmarks)
        for (const LandmarkPoint& point : group.points) {
          const auto offset = offsets.find(group.name);
          const Eigen::Vector3d world =
              point.position_in_world + (offset != offsets.end() ? offset->second : Eigen::Vector3d::Zero());
          landmarks.push_back({{"group", group.name}, {"point", point.name}, {"pixel", PixelToJson(model.ProjectWorld(world))}});
        }
    }
    camera["landmarks"] = landmarks;
    cameras.push_back(camera);
  }
  return {{"accepted", result.accepted}, {"rejection", result.rejection}, {"rms_px", result.rms_px},
          {"max_px", result.max_px}, {"num_points", result.num_points}, {"warnings", result.warnings},
          {"offsets", offsets_json}, {"cameras", cameras}};
}

}  // namespace mvtrack
