// Speed and accuracy of the 3D tracker on simulated 3-minute, 6-camera TSD trials (the
// simulator's `paper` preset, 20 objects). The bar is ~1 million detections in under 1 s on
// one core, after the detections are read:
//   BM_TrackTsdTrial/30/0   the standard trial at the TSD's 30 fps (5,400 frames, ~471k
//                           detections), default tracker;
//   BM_TrackTsdTrial/30/1   the same detections in paper mode;
//   BM_TrackTsdTrial/60/0   the same scene recorded at 60 fps (10,800 frames, ~943k
//                           detections): the ~1M-detection trial of the bar. Twice the frame
//                           rate doubles both the detections and the per-frame work (predict,
//                           association, smoothing), so the cost per detection is the one of
//                           a real trial, unlike piling more objects onto the table.
//   BM_TrackTsdTrial/60/2   the same without tracking.uncertainty.persistent_error: what the
//                           cameras' persistent error (its samples and each point's floor) costs.
//   BM_TrackTsdTrialHypotheses/8  the 30 fps trial with tracking.hypotheses.count 8 (the people
//                           preset keeps 32): what deferring the decisions costs per
//                           hypothesis on a long trial.
// Counters: detections, det_per_s, and the accuracy at 0.15 m (MOTA, IDF1, RMS resting/moving
// in cm, share of objects ending within 5 cm).

#include <map>

#include <benchmark/benchmark.h>

#include "mvtrack/evaluation/evaluate.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct Input {
  RigConfig config;
  SimulatedTrial trial;
  std::vector<CameraDetections> detections;  // aligned with trial.cameras
  size_t num_detections = 0;
};

const Input& TrialInput(int fps) {
  static std::map<int, Input> inputs;
  auto it = inputs.find(fps);
  if (it != inputs.end()) return it->second;
  SetLogLevel(LogLevel::kWarning);
  Input& in = inputs[fps];
  in.config = BuiltinTsdConfig();
  in.config.scene.fps = fps;
  SimulationOptions options = ReadSimulationOptions(in.config, "paper");
  options.duration_s = 180.0;
  in.trial = SimulateTrial(in.config, options);
  for (const Camera& cam : in.trial.cameras) {
    for (const auto& [name, dets] : in.trial.detections) {
      if (name != cam.name()) continue;
      in.detections.push_back(dets);
      in.num_detections += dets.NumDetections();
    }
  }
  return in;
}

// The detections' count and rate and the result's accuracy against the trial's truth.
void SetCounters(const Input& in, const TrackerResult& result, benchmark::State* state) {
  const EvaluationReport eval =
      EvaluateTrajectories(in.trial.ground_truth, result.tracklets, in.config.scene, EvaluationOptions());
  state->counters["detections"] = static_cast<double>(in.num_detections);
  state->counters["det_per_s"] =
      benchmark::Counter(static_cast<double>(in.num_detections), benchmark::Counter::kIsIterationInvariantRate);
  state->counters["tracklets"] = static_cast<double>(result.tracklets.size());
  state->counters["MOTA"] = eval.overall.clear.mota;
  state->counters["IDF1"] = eval.overall.identity.idf1;
  state->counters["rms_rest_cm"] = eval.overall.positions.rms_resting_cm;
  state->counters["rms_move_cm"] = eval.overall.positions.rms_moving_cm;
  state->counters["final_5cm"] = eval.overall.positions.final_within_share;
}

void BM_TrackTsdTrial(benchmark::State& state) {
  const Input& in = TrialInput(static_cast<int>(state.range(0)));
  TrackerOptions options;
  in.config.ReadSection("tracking", &options);
  if (state.range(1) == 1) options = WithPreset(options, "paper");
  if (state.range(1) == 2) options.uncertainty.persistent_error = false;
  TrackerResult result;
  for (auto _ : state) {
    result = TrackObjects(in.trial.cameras, in.detections, in.config.scene, options);
    benchmark::DoNotOptimize(result.tracklets.data());
  }
  SetCounters(in, result, &state);
  state.SetLabel(state.range(1) == 1 ? "paper mode" : state.range(1) == 2 ? "no persistent error" : "default");
}

void BM_TrackTsdTrialHypotheses(benchmark::State& state) {
  const Input& in = TrialInput(30);
  TrackerOptions options;
  in.config.ReadSection("tracking", &options);
  options.hypotheses.count = static_cast<int>(state.range(0));
  TrackerResult result;
  for (auto _ : state) {
    result = TrackObjects(in.trial.cameras, in.detections, in.config.scene, options);
    benchmark::DoNotOptimize(result.tracklets.data());
  }
  SetCounters(in, result, &state);
  state.counters["branches"] = static_cast<double>(result.report.hypothesis_branches);
}
BENCHMARK(BM_TrackTsdTrial)
    ->Args({30, 0})
    ->Args({30, 1})
    ->Args({60, 0})
    ->Args({60, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_TrackTsdTrialHypotheses)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace mvtrack

BENCHMARK_MAIN();
