#include "mvtrack/pipeline/demo.h"

#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/rig_cameras.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

namespace fs = std::filesystem;

void DemoOptions::Check() const {
  MVTRACK_CHECK_OPTION(duration_s > 0 && duration_s <= 3600, "demo: --duration must be in (0, 3600] s, got {}",
                       duration_s);
  MVTRACK_CHECK_OPTION(num_objects >= 1, "demo: --objects must be >= 1, got {}", num_objects);
  MVTRACK_CHECK_OPTION(!out_dir.empty(), "demo: --out must not be empty");
}

namespace {

void CompareWithTruePoses(const SceneConfig& scene, const CameraPoses& solved, const CameraPoses& truth,
                          DemoReport* report) {
  const std::vector<Camera> solved_cams = MakeCameras(scene, solved);
  const std::vector<Camera> true_cams = MakeCameras(scene, truth);
  for (const Camera& s : solved_cams) {
    for (const Camera& t : true_cams) {
      if (s.name() != t.name()) continue;
      report->max_centre_error_m =
          std::max(report->max_centre_error_m, (s.centre_in_world() - t.centre_in_world()).norm());
      report->max_rotation_error_deg =
          std::max(report->max_rotation_error_deg,
                   s.world_from_cam().rotation.angularDistance(t.world_from_cam().rotation) * 180.0 / M_PI);
    }
  }
}

std::string MetricsRow(const std::string& label, const EvaluationReport& r) {
  const MetricSet& m = r.overall;
  return fmt::format("  {:<18} {:>6.3f} {:>6.3f} {:>6.3f} {:>9.2f} {:>9.2f} {:>8.0f}% {:>6.1f}%\n", label,
                     m.clear.mota, m.identity.idf1, m.hota.hota, m.positions.rms_resting_cm,
                     m.positions.rms_moving_cm, 100.0 * m.positions.final_within_share,
                     100.0 * m.positions.within_95_share);
}

}  // namespace

DemoReport RunDemo(const RigConfig& config, const DemoOptions& options) {
  options.Check();
  DemoReport report;
  Timer total;
  Timer timer;

  SimulationOptions sim = ReadSimulationOptions(config, options.preset);
  sim.duration_s = options.duration_s;
  sim.num_objects = options.num_objects;
  sim.seed = options.seed;
  sim.Check();
  const SimulatedTrial simulated = SimulateTrial(config, sim);
  TrialFiles layout;
  layout.dir = options.out_dir;
  layout.prefix = TrialPrefix(900, 1);
  // A previous demo's outputs would be stale next to new inputs.
  std::error_code ec;
  fs::remove_all(layout.dir, ec);
  WriteSimulatedTrial(simulated, layout);
  report.trial_dir = layout.dir;
  report.prefix = layout.prefix;
  report.simulation_summary = FormatSimulationSummary(simulated);
  report.num_frames = simulated.num_frames;
  report.num_cameras = static_cast<int>(simulated.cameras.size());
  for (const auto& [camera, dets] : simulated.detections) report.num_detections += static_cast<int>(dets.NumDetections());
  report.timings.push_back({"simulate", timer.ElapsedSeconds()});
  MVTRACK_LOG_INFO("demo: simulated {} frames, {} cameras, {} detections into {}", report.num_frames,
                   report.num_cameras, report.num_detections, layout.dir.string());

  timer.Restart();
  CalibrationOptions calibration = config.Read<CalibrationOptions>();
  const CalibrationResult calib = CalibrateTrialFolder(config, DiscoverTrial(layout.dir), calibration, true);
  report.calibrated_cameras = calib.NumSolved();
  report.calibration_rms_px = calib.rms_px;
  CompareWithTruePoses(config.scene, calib.ToCameraPoses(), simulated.true_poses, &report);
  report.timings.push_back({"calibrate", timer.ElapsedSeconds()});

  timer.Restart();
  TrackerOptions tracking = config.Read<TrackerOptions>();
  const TrialFiles trial = DiscoverTrial(layout.dir);
  const TrackingInputs inputs = ReadTrackingInputs(config, trial);
  const TrackerResult tracked = TrackTrialFolder(config, trial, inputs, tracking);
  report.tracking = tracked.report;
  report.timings.push_back({"track", timer.ElapsedSeconds()});

  timer.Restart();
  PlotOptions plot = config.Read<PlotOptions>();
  report.plots = PlotTrialFolder(config, DiscoverTrial(layout.dir), tracked.tracklets, plot, /*svg=*/false);
  report.timings.push_back({"plot", timer.ElapsedSeconds()});

  timer.Restart();
  EvaluationOptions evaluation = config.Read<EvaluationOptions>();
  report.evaluation = EvaluateTrialFolder(config, DiscoverTrial(layout.dir), evaluation);
  report.timings.push_back({"evaluate", timer.ElapsedSeconds()});

  if (options.compare_paper_mode) {
    timer.Restart();
    const TrackerOptions paper = WithPresetApplied(config, "paper").Read<TrackerOptions>();
    const TrackerResult paper_tracks = TrackObjects(inputs.cameras, inputs.detections, config.scene, paper);
    const std::vector<GroundTruthRow> truth = ReadGroundTruth(layout.GroundTruthPath());
    report.paper_mode_evaluation = EvaluateTrajectories(truth, paper_tracks.tracklets, config.scene, evaluation);
    report.timings.push_back({"paper-mode track+evaluate", timer.ElapsedSeconds()});
  }
  report.timings.push_back({"total", total.ElapsedSeconds()});
  return report;
}

std::string DemoReport::ToText() const {
  std::string out;
  out += fmt::format("mvtrack demo: simulated TSD trial {} ({} frames, {} cameras, {} detections)\n", prefix, num_frames,
                     num_cameras, num_detections);
  out += fmt::format("calibration: {}/{} cameras, RMS {:.2f} px; vs truth: centres within {:.1f} cm, orientations within {:.2f} deg\n",
                     calibrated_cameras, num_cameras, calibration_rms_px, 100.0 * max_centre_error_m,
                     max_rotation_error_deg);
  int tracklets = 0;
  for (const auto& [cls, n] : tracking.tracklets_per_class) tracklets += n;
  out += fmt::format("tracking: {} tracklets in {:.2f} s ({:.0f} frames/s)\n", tracklets, tracking.seconds_total,
                     tracking.num_frames / std::max(1e-9, tracking.seconds_total));
  out += fmt::format("accuracy against the truth (match threshold {:.2f} m):\n", evaluation.options.match_threshold_m);
  out += fmt::format("  {:<18} {:>6} {:>6} {:>6} {:>9} {:>9} {:>9} {:>7}\n", "", "MOTA", "IDF1", "HOTA", "rest[cm]",
                     "move[cm]", "final<5cm", "in95%");
  out += MetricsRow("mvtrack", evaluation);
  if (paper_mode_evaluation) out += MetricsRow("paper's method", *paper_mode_evaluation);
  out += "timings:";
  for (const auto& t : timings) out += fmt::format(" {} {:.2f} s;", t.stage, t.seconds);
  out += "\nfiles: " + trial_dir.string() + "/\n";
  for (const auto& p : plots) out += "  " + p.string() + "\n";
  return out;
}

}  // namespace mvtrack
