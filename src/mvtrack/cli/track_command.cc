// `mvtrack track <trial-dir> [--config rig.yaml] [--paper-mode]`: reads the trial's camera
// poses and every camera's detections, runs the 3D tracker and writes the trajectories
// (`*.3dtrajetories.yaml`, conventions.md §7), the CSV and the two top-down plots.

#include <iostream>
#include <string>

#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/trial_commands.h"

namespace mvtrack {
namespace {

struct TrackCommandOptions {
  std::string trial_dir;
  bool paper_mode = false;
};

void RunTrackCommand(const TrackCommandOptions& options) {
  const RigConfig config = options.paper_mode ? WithPresetApplied(LoadConfigOption(), "paper") : LoadConfigOption();
  const TrackerOptions tracker_options = config.Read<TrackerOptions>();
  const TrackTrialReport report = TrackTrial(config, options.trial_dir, tracker_options);

  const TrackerReport& r = report.result.report;
  std::cout << fmt::format("{} frames, {} cameras{}: {} detections, {} used, rejected {} low-confidence, {} invalid, "
                           "{} unknown class, {} duplicate boxes\n",
                           r.num_frames, r.num_cameras, options.paper_mode ? " (paper mode)" : "",
                           r.detections.total, r.detections_used, r.detections.low_confidence, r.detections.invalid,
                           r.detections.unknown_class, r.detections.duplicate);
  for (const std::string& line : r.adapted_to_rig) std::cout << "adapted to this rig: " << line << "\n";
  for (const std::string& line : r.moving_cameras) std::cout << line << "\n";
  if (r.detections.without_camera_pose > 0)
    std::cout << r.detections.without_camera_pose << " detections of moving cameras unused: no camera pose in their frame\n";
  if (r.hypotheses > 1)
    std::cout << fmt::format("{} hypotheses kept, {} branches ({} dropped as the same as a likelier one): the chosen "
                             "history's cost {:.1f}, deciding each camera's assignment at once {:.1f} (twice the "
                             "negative log-likelihood ratio)\n",
                             r.hypotheses, r.hypothesis_branches, r.hypotheses_merged, r.hypothesis_cost,
                             r.greedy_cost);
  if (r.cut_boxes_used > 0)
    std::cout << fmt::format("{} updates read a box as cut at the bottom (its top measured)\n", r.cut_boxes_used);
  if (r.box_heights_used > 0)
    std::cout << fmt::format("{} boxes' heights updated their track's depth and height\n", r.box_heights_used);
  const std::string longer =
      (r.tracklets_linked_longer_gaps > 0 ? fmt::format(", {} of them over longer gaps", r.tracklets_linked_longer_gaps)
                                          : "") +
      (r.tracklet_gaps_filled > 0
           ? fmt::format(", {} written through a gap at one place (num_cameras 0)", r.tracklet_gaps_filled)
           : "");
  std::cout << fmt::format("{} tracklets ({} started, {} duplicates deleted, {} too short, {} linked onto an earlier "
                           "one{}) in {:.2f} s ({:.0f} frames/s)\n",
                           report.result.tracklets.size(), r.tracks_started, r.tracks_deleted_as_duplicates,
                           r.tracks_too_short, r.tracklets_linked, longer, r.seconds_total,
                           r.num_frames / std::max(1e-9, r.seconds_total));
  std::cout << fmt::format("ended early: {} missed, {} single camera, {} left the volume, {} uncertain, {} behind a "
                           "camera, {} merged into a duplicate; {} unused detections' rays missed the volume\n",
                           r.tracks_ended_missed, r.tracks_ended_single_camera, r.tracks_ended_outside_volume,
                           r.tracks_ended_uncertain, r.tracks_ended_behind_camera, r.tracks_merged,
                           r.detections_outside_volume);
  if (!r.noise.configured_px_to_scale.empty()) {
    std::string levels;
    for (const auto& [configured_px, scale] : r.noise.configured_px_to_scale)
      levels += fmt::format("{}{:.3g} px x {:.2f}", levels.empty() ? "" : ", ", configured_px, scale);
    std::cout << fmt::format("pixel noise estimated from {} innovations: configured noise from {} (other levels: x {:.2f})\n",
                             r.noise.samples, levels, r.noise.pooled_scale);
  } else if (r.noise.pooled_estimated) {
    std::cout << fmt::format("pixel noise estimated from {} innovations: configured noise x {:.2f} (too few per level "
                             "for levels of their own)\n",
                             r.noise.samples, r.noise.pooled_scale);
  } else if (r.noise_estimated) {
    std::cout << fmt::format("pixel noise as configured: {} innovations of established tracks that the noise "
                             "dominates, fewer than tracking.measurement.noise_estimate_samples\n",
                             r.noise.samples);
  }
  const TrackerOptions& o = tracker_options;
  const PersistentErrorEstimate& pe = r.persistent_error;
  if (o.uncertainty.persistent_error && pe.estimated) {
    std::cout << fmt::format("persistent pixel error of the cameras (what does not average away over frames: pose, "
                             "detector bias) {:.2f} px (95 %: {:.2f}-{:.2f}) from {} stretches of tracks, added to the "
                             "written covariances (tracking.uncertainty)\n",
                             pe.bias_px, pe.bias_px_low, pe.bias_px_high, pe.num_stretches);
  } else if (o.uncertainty.persistent_error) {
    std::cout << (o.motion.model != MotionKind::kRandomWalk
                      ? "persistent pixel error not estimated: no established track rested or was followed for "
                        "tracking.uncertainty.stretch_s in view of two cameras"
                      : "persistent pixel error not estimated with the random_walk model (it needs tracking.motion.model "
                        "rest_move or constant_velocity)")
              << " (the written covariances hold the detections' noise only)\n";
  }
  for (const std::string& line : FormatEstimates(r.estimates, o.hypotheses.detection_probability,
                                                 o.hypotheses.clutter_per_image, o.measurement.box_height_log_sigma))
    std::cout << line << "\n";
  if (r.hypotheses_from_sequence)
    std::cout << fmt::format("histories scored with detection probability {:.3f} and {:.2f} false boxes per image and "
                             "class, measured by a first pass that decided at once (tracking.hypotheses.from_sequence)\n",
                             r.hypotheses_detection_probability, r.hypotheses_clutter_per_image);
  if (r.acceleration_measured)
    std::cout << fmt::format("accelerations the sequence's own tracks show: {:.2f} m/s² horizontally (95 %: {:.2f}-{:.2f}, "
                             "{} tracks, {} passes); {} (tracking.motion.acceleration_from_sequence)\n",
                             r.acceleration.sigma_m_per_s2, r.acceleration.sigma_low_m_per_s2,
                             r.acceleration.sigma_high_m_per_s2, r.acceleration.tracks, r.acceleration_passes,
                             r.acceleration_from_sequence
                                 ? fmt::format("tracked with {:.2f} instead of the configured {:.2f}",
                                               r.acceleration_noise_m_per_s2, o.motion.move_acceleration_noise_m_per_s2)
                                 : fmt::format("tracked with the configured {:.2f}", r.acceleration_noise_m_per_s2));
  for (const auto& [name, count] : r.tracklets_per_class) std::cout << fmt::format("  {}: {}\n", name, count);
  std::cout << "wrote " << report.trial.TrajectoriesPath().string() << "\n      "
            << report.trial.TrajectoriesCsvPath().string() << "\n";
  for (const auto& path : report.plots) std::cout << "      " << path.string() << "\n";
}

}  // namespace

void SetupTrackCommand(CLI::App& app) {
  auto options = std::make_shared<TrackCommandOptions>();
  CLI::App* cmd = app.add_subcommand("track", "3D trajectories from a trial's camera poses and detections");
  cmd->add_option("trial-dir", options->trial_dir, "Trial folder (sSSStTT.* files)")->required();
  AddConfigOption(cmd);
  cmd->add_flag("--paper-mode", options->paper_mode,
                "Track with the paper's configuration (the built-in preset 'paper' applied over the config: random "
                "walk, greedy nearest ray, no smoothing, no distortion)");
  cmd->callback([options] { RunTrackCommand(*options); });
}

}  // namespace mvtrack
