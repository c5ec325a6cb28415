#pragma once
// What `mvtrack view` shows, computed once at start-up from a trial folder: per frame, every
// camera's detections, every track's position with its pixel and uncertainty ellipse in each
// camera, and the ground truth's (simulated trials), each frame as a compact JSON string so
// the server answers a range of frames by concatenation; and a summary (cameras, classes with
// colours, tracks with time range, cameras and top-down path, landmarks) for the page.
//
// Per-frame JSON (camera lists follow the summary's camera order; null where a point does not
// project into that camera's image):
//   {"f": 12,
//    "det": [[[class, x, y, w, h, conf], …] per camera],               // class: summary index
//    "trk": [[id, x, y, z, num_cameras, [[u, v, a, b, angle] | null per camera]], …],
//    "gt":  [[object_id, x, y, z, [[u, v] | null per camera]], …],
//    "mov": [{"c": camera index, "centre": [x, y, z], "corners": [[dx, dy, dz] × 4],
//             "landmarks": [[[u, v], …] per outline piece]}, …]}   // moving cameras posed this frame
// A camera's "corners" (summary and "mov") are the rays through its image corners (top left,
// top right, bottom right, bottom left) in the world frame, scaled to unit depth.
// Pixels are in the camera's full image (intrinsics' size), metres in the world frame; a, b are
// the ellipse's semi-axes (px), angle its major axis from +x towards +y (rad).

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/reference_trajectories.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/ui/frame_source.h"
#include "mvtrack/ui/web_server.h"

namespace mvtrack {

// Rig config section `viewer:`.
struct ViewerOptions {
  static constexpr const char* kSection = "viewer";  // rig config section
  // Uncertainty ellipses are drawn at this many standard deviations.
  double ellipse_sigma = 2.0;
  // Points of a projected track are kept while within this fraction of the image size
  // outside the image (its ellipse may still reach in).
  double image_margin = 0.1;
  // The top-down paths of the summary keep every this many frames.
  int map_path_step_frames = 3;
  // Most frames one /api/frames request may ask for.
  int max_range_frames = 900;
  FrameSourceOptions frames;
  WebServerOptions server;

  template <typename V>
  void VisitFields(V& v) {
    v("ellipse_sigma", ellipse_sigma, "uncertainty ellipses at this many standard deviations");
    v("image_margin", image_margin, "projected track points kept this fraction of the image size outside it");
    v("map_path_step_frames", map_path_step_frames,
      "top-down summary paths keep every this many frames [frames]");
    v("max_range_frames", max_range_frames, "most frames one /api/frames request may ask for [frames]");
    v("frames", frames, "decoded video frames");
    v("server", server, "the local web server");
  }
  // Throws OptionError for a non-positive sigma, step or range, a negative margin.
  void Check() const;
};

// The inputs, read from a trial folder (LoadViewerInputs) or made by a test.
struct ViewerInputs {
  std::string name;  // trial prefix
  double fps = 30.0;
  std::vector<Camera> cameras;
  std::string poses_source;                // file name or "config initial_pose"
  std::vector<CameraDetections> detections;  // aligned with cameras (empty: none)
  // A moving camera's pose at every frame (nullopt: none that frame), aligned with cameras;
  // empty for a stationary camera (or no entry at all when no camera moves). A moving camera's
  // Camera holds its first posed frame's pose.
  std::vector<std::vector<std::optional<Rigid3d>>> camera_paths;
  std::vector<std::string> camera_path_sources;  // file names, aligned with camera_paths
  std::vector<Tracklet> tracklets;
  std::string trajectories_source;         // file name, or "" when the trial has none
  std::vector<GroundTruthRow> truth;       // empty when the trial has none
  std::vector<ReferenceBody> reference;    // `sSSStTT.mocap.motive.csv` (mvtrack compare), else empty
  std::string reference_source;
  std::vector<LandmarkGroup> landmarks_in_world;  // with the poses' group offsets applied
  int num_video_frames = 0;  // longest video (0: none); the timeline covers it too
};

// Reads the trial: cameras from `*.cameraposes.yaml`, else the simulated truth
// `*.cameraposes.groundtruth.yaml`, else the config's initial poses (a warning); each moving
// camera's per-frame poses from `P.<camera>.poses.csv` (mvtrack track), else the simulated
// truth `P.<camera>.poses.groundtruth.csv` (a warning), else it is left out (a warning); detections of
// every camera that has them; trajectories from the CSV (ids, camera counts), else the YAML;
// `groundtruth.csv` when present. Throws FileError/ParseError for unreadable files and
// DataError when no camera has a pose.
ViewerInputs LoadViewerInputs(const RigConfig& config, const TrialFiles& trial);

struct ViewerTrackSummary {
  int id = 0;
  std::string class_name;
  int first_frame = 0;
  int last_frame = 0;
  // Cameras whose image shows the track near a detection of its class (its projected centre
  // inside a box of that class) and on how many frames, in camera order; cameras with none
  // are left out.
  std::vector<std::pair<std::string, int>> camera_frames;
};

class ViewerData {
 public:
  ViewerData(const SceneConfig& scene, ViewerInputs inputs, const ViewerOptions& options);

  int num_frames() const { return static_cast<int>(frames_.size()); }
  const std::vector<Camera>& cameras() const { return inputs_.cameras; }
  const std::vector<ViewerTrackSummary>& tracks() const { return tracks_; }
  // Summary for /api/trial (see the file comment); `camera_images` adds per camera whether
  // frames come from a video.
  const Json& summary() const { return summary_; }
  Json& mutable_summary() { return summary_; }
  const std::string& FrameJson(int frame) const { return frames_.at(static_cast<size_t>(frame)); }
  // "[frame from, …, frame to]" (inclusive). Throws InputError (HTTP 400) when from > to or
  // the range is longer than max_range_frames; frames beyond the trial are left out.
  std::string FramesJson(int from, int to) const;

 private:
  void BuildFrames(const SceneConfig& scene);
  void BuildSummary();
  int ClassIndex(const std::string& name) const;
  bool IsMoving(size_t camera) const;  // has a per-frame path

  ViewerInputs inputs_;
  ViewerOptions options_;
  std::vector<std::string> class_names_;  // summary order
  std::map<std::string, int> class_index_;  // name → index in class_names_
  std::vector<std::string> frames_;
  std::vector<ViewerTrackSummary> tracks_;
  Json summary_;
};

}  // namespace mvtrack
