#pragma once
// The state behind `mvtrack annotate`: for every camera of the scene, every landmark point
// of the config as "todo", "placed" (with a pixel) or "invisible", a "review" flag for points
// carried from another trial, and whether the camera is skipped. Every change is saved at
// once, atomically: the TSD `*.imageannotations.yaml` (placed pixels; invisible and todo
// points as null; skipped cameras and cameras without a placed point left out) plus a small
// side file `*.imageannotations.annotate.json` with the states and flags the TSD format cannot
// hold. So nothing is lost when the browser is closed or the server stopped.
//
// Thread-safe: every public function takes the session's lock (the web server calls them
// from several threads).

#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/ui/annotate_transfer.h"
#include "mvtrack/ui/trial_images.h"
#include "mvtrack/ui/web_server.h"

namespace mvtrack {

enum class PointState { kTodo, kPlaced, kInvisible };

struct SessionPoint {
  std::string group;
  std::string point;
  PointState state = PointState::kTodo;
  std::optional<Eigen::Vector2d> pixel;  // set iff placed
  bool review = false;                   // carried from another trial by an image transform
};

// One picture to click in: a stationary camera's background, or one video frame of a moving
// camera (name "<camera>@<frame>", clicks saved under the camera with their frame).
struct SessionCamera {
  std::string name;
  std::string camera;  // the rig config's camera
  int frame = -1;      // a moving camera's video frame; -1: a stationary camera
  int width_px = 0;
  int height_px = 0;
  bool skipped = false;
  std::vector<SessionPoint> points;  // config order: groups, then their points
  std::optional<CameraTransfer> transfer;  // what --from did for this camera
};

struct AnnotateSessionOptions {
  CalibrationOptions calibration;  // the solve, and background_frames of the images
  ImageTransferOptions transfer;   // --from
  // A moving camera with a video offers this many frames, evenly spread, besides those
  // already clicked (AnnotateOptions::moving_camera_frames).
  int moving_camera_frames = 6;
};

class AnnotateSession {
 public:
  // Loads the trial's annotations (and side file) when present. With `from_trial`, cameras
  // that have no placed point get the other trial's clicks through TransferCameraAnnotations
  // (nothing is saved until the first change). Throws FileError/ParseError for unreadable
  // files, FileError when `from_trial` has no annotations, and NotFoundError when a video of
  // `trial` is not a regular file inside its folder (a link out of it, TrialFileGuard).
  AnnotateSession(RigConfig config, TrialFiles trial, const AnnotateSessionOptions& options,
                  const std::optional<TrialFiles>& from_trial = std::nullopt);

  // {trial, annotations_path, cameras: [...], landmarks: [...], transfer: [...] | null}.
  Json StateJson() const;
  // PNG of a camera's picture (cached). Throws NotFoundError for an unknown camera.
  std::string ImagePng(const std::string& camera);

  // Body {camera, group, point, state: "todo"|"placed"|"invisible", pixel: [u, v] (placed
  // only, inside the image), review?: bool (default false)}, see annotate_requests.h. Saves.
  // Returns {camera: the camera's JSON, saved: Save()'s answer}.
  Json SetPoint(const Json& body);
  // Body {camera, skipped: bool}. Saves. Returns as SetPoint.
  Json SetCameraSkipped(const Json& body);
  // Saves both files; returns {annotations_path, cameras_written, points_written}.
  Json Save();
  // Calibrates from the current clicks (nothing is written) and returns per camera the RMS,
  // each point's residual, and every landmark reprojected. Throws DataError (400) when no
  // camera can be solved.
  Json Solve() const;

  // The annotations as they would be written (for tests and the CLI's exit summary).
  ImageAnnotations CurrentAnnotations() const;
  std::filesystem::path SideFilePath() const;

 private:
  SessionCamera& FindCamera(const std::string& name);
  const SessionCamera& FindCamera(const std::string& name) const;
  const TrialImage& Image(const std::string& camera);  // lock held
  ImageAnnotations AnnotationsLocked() const;
  Json SaveLocked();
  // `existing`: the trial's annotations file as read at construction (none: nothing to load).
  void AddMovingCameraFrames(const std::optional<ImageAnnotations>& existing);
  void LoadExisting(const std::optional<ImageAnnotations>& existing);
  void TransferFrom(const TrialFiles& from_trial);

  RigConfig config_;
  TrialFiles trial_;
  AnnotateSessionOptions options_;
  CanvasPoses canvas_poses_;
  std::vector<SessionCamera> cameras_;  // config order
  std::map<std::string, TrialImage> images_;
  mutable std::mutex mutex_;
};

const char* PointStateName(PointState state);  // "todo", "placed", "invisible"

}  // namespace mvtrack
