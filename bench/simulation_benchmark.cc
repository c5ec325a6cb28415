// Speed of the simulator on a trial-sized run: a 3-minute, 6-camera TSD trial (5,400 frames,
// 20 objects) with the `paper` preset; the bar is under 20 s. Also the motion plan alone.

#include <benchmark/benchmark.h>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

void BM_SimulateTsdTrial(benchmark::State& state) {
  SetLogLevel(LogLevel::kWarning);
  const RigConfig config = BuiltinTsdConfig();
  SimulationOptions options = ReadSimulationOptions(config, "paper");
  options.duration_s = static_cast<double>(state.range(0));
  size_t detections = 0;
  for (auto _ : state) {
    const SimulatedTrial trial = SimulateTrial(config, options);
    detections = 0;
    for (const auto& [camera, dets] : trial.detections) detections += dets.NumDetections();
    benchmark::DoNotOptimize(detections);
  }
  state.counters["detections"] = static_cast<double>(detections);
  state.counters["frames"] = options.duration_s * config.scene.fps;
}
BENCHMARK(BM_SimulateTsdTrial)->Arg(180)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PlanMotion(benchmark::State& state) {
  const RigConfig config = BuiltinTsdConfig();
  SimulationOptions options = ReadSimulationOptions(config, "paper");
  const SimulatedScene scene = BuildScene(config.scene, options);
  for (auto _ : state) {
    const MotionPlan plan = PlanMotion(scene, options, 5400, 30.0);
    benchmark::DoNotOptimize(plan.object_positions.data());
  }
}
BENCHMARK(BM_PlanMotion)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mvtrack

BENCHMARK_MAIN();
