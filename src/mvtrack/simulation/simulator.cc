#include "mvtrack/simulation/simulator.h"

#include <cmath>

#include <fmt/format.h>

#include "mvtrack/simulation/random.h"
#include "mvtrack/simulation/simulated_clicks.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

ImageAnnotations SimulateAnnotations(const SimulatedScene& scene, const SimulationOptions& options) {
  ImageAnnotations annotations;
  for (const Camera& camera : scene.cameras) {
    Rng rng(static_cast<uint64_t>(options.seed), "annotations/" + camera.name());
    CameraAnnotations ca;
    ca.camera = camera.name();
    AppendSimulatedClicks(camera, scene.landmarks_in_world, options.annotation_click_noise_px, /*frame=*/-1, &rng, &ca);
    annotations.cameras.push_back(ca);
  }
  return annotations;
}

SimulatedTrial SimulateTrial(const RigConfig& config, const SimulationOptions& options) {
  options.Check();
  config.scene.Check();
  Timer timer;
  SimulatedTrial trial;
  trial.options = options;
  trial.fps = config.scene.fps;
  trial.num_frames = static_cast<int>(std::lround(options.duration_s * config.scene.fps));
  trial.scene = BuildScene(config.scene, options);
  trial.cameras = trial.scene.cameras;
  trial.true_poses = trial.scene.true_poses;
  trial.annotations = SimulateAnnotations(trial.scene, options);
  trial.motion = PlanMotion(trial.scene, options, trial.num_frames, trial.fps);

  // The moving cameras join the scene's camera list at their first pose, for the detector.
  SimulatedScene with_moving = trial.scene;
  for (const CameraConfig& cc : config.scene.cameras) {
    if (!cc.moving) continue;
    trial.pov.push_back(SimulatePovPath(cc, trial.scene, trial.motion, options));
    CameraAnnotations clicks = SimulatePovClicks(cc, trial.pov.back(), trial.scene, options, trial.fps);
    if (!clicks.points.empty()) trial.annotations.cameras.push_back(std::move(clicks));
    with_moving.cameras.emplace_back(cc.name, cc.intrinsics, trial.pov.back().world_from_cam.front());
  }
  trial.cameras = with_moving.cameras;
  const size_t num_stationary = trial.scene.cameras.size();
  std::vector<uint8_t> visible_count(trial.motion.object_positions.size(), 0);
  std::vector<uint8_t> seen(visible_count.size(), 0);
  std::vector<std::string> seen_by(trial.pov.empty() ? 0 : visible_count.size());
  ProgressReporter progress("simulate", static_cast<int64_t>(trial.cameras.size()), "cameras");
  for (size_t c = 0; c < trial.cameras.size(); ++c) {
    CameraSimulationStats stats;
    std::fill(seen.begin(), seen.end(), 0);
    const std::vector<Rigid3d>* poses = c < num_stationary ? nullptr : &trial.pov[c - num_stationary].world_from_cam;
    CameraDetections dets = SimulateCameraDetections(config.scene, with_moving, trial.motion, static_cast<int>(c),
                                                     options, &seen, &stats, poses);
    for (size_t i = 0; i < seen.size(); ++i) {
      visible_count[i] = static_cast<uint8_t>(visible_count[i] + seen[i]);
      if (seen[i] && !seen_by.empty()) seen_by[i] += (seen_by[i].empty() ? "" : ";") + trial.cameras[c].name();
    }
    trial.detections.emplace_back(trial.cameras[c].name(), std::move(dets));
    trial.stats.push_back(stats);
    progress.Update(static_cast<int64_t>(c + 1));
  }
  progress.Finish();

  const auto n = static_cast<size_t>(trial.motion.num_objects);
  trial.ground_truth.reserve(static_cast<size_t>(trial.num_frames) * n);
  for (int f = 0; f < trial.num_frames; ++f)
    for (size_t i = 0; i < n; ++i) {
      GroundTruthRow row;
      row.frame = f;
      row.object_id = trial.scene.objects[i].id;
      row.class_name = trial.scene.objects[i].class_name;
      row.position_in_world = trial.motion.ObjectPosition(f, static_cast<int>(i));
      row.num_cameras = visible_count[static_cast<size_t>(f) * n + i];
      if (!seen_by.empty()) row.seen_by = seen_by[static_cast<size_t>(f) * n + i];
      trial.ground_truth.push_back(std::move(row));
    }
  trial.simulation_seconds = timer.ElapsedSeconds();
  return trial;
}

std::string FormatSimulationSummary(const SimulatedTrial& trial) {
  int carried = 0, stacked = 0;
  for (const Carry& c : trial.motion.carries) {
    ++carried;
    stacked += c.stacked ? 1 : 0;
  }
  std::string s = fmt::format(
      "simulated {} frames ({:.1f} s at {:g} fps), {} cameras, {} objects ({} carried to '{}', {} stacked), "
      "preset '{}', seed {}, in {:.2f} s\n",
      trial.num_frames, trial.num_frames / trial.fps, trial.fps, trial.cameras.size(), trial.scene.objects.size(),
      carried, trial.scene.end_surface.name, stacked, trial.options.preset, trial.options.seed,
      trial.simulation_seconds);
  s += fmt::format("{:<14} {:>10} {:>10} {:>9} {:>9} {:>8} {:>9} {:>9}\n", "camera", "detections", "visible",
                   "missed", "occluded", "confused", "duplicate", "false-pos");
  int64_t total = 0;
  for (size_t c = 0; c < trial.stats.size(); ++c) {
    const CameraSimulationStats& st = trial.stats[c];
    const size_t num = trial.detections[c].second.NumDetections();
    total += static_cast<int64_t>(num);
    s += fmt::format("{:<14} {:>10} {:>10} {:>9} {:>9} {:>8} {:>9} {:>9}\n", st.camera, num, st.visible, st.missed,
                     st.occluded, st.confused, st.duplicates, st.false_positives);
  }
  s += fmt::format("total detections: {}\n", total);
  return s;
}

}  // namespace mvtrack
