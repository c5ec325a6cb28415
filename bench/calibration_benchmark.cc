// A 6-camera joint calibration of the real TSD trial s028t01 (40 points): PnP candidates,
// joint LM over the best combinations, covariance. Target: < 50 ms.

#include <filesystem>

#include <benchmark/benchmark.h>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/scene_config.h"

namespace {

const std::filesystem::path kAnnotations = std::filesystem::path(MVTRACK_SHARED_DIR) / "data" / "tsd-s028t01" /
                                           "s028t01.mocap.objecttracking.imageannotations.yaml";

void BM_CalibrateTsdTrial(benchmark::State& state) {
  const mvtrack::SceneConfig scene = mvtrack::BuiltinTsdConfig().scene;
  const mvtrack::ImageAnnotations annotations = mvtrack::ReadImageAnnotations(kAnnotations);
  mvtrack::CalibrationOptions options;
  options.compare_starts = state.range(0) != 0;
  for (auto _ : state) {
    const mvtrack::CalibrationResult result = mvtrack::CalibrateTrial(scene, annotations, options);
    benchmark::DoNotOptimize(result.rms_px);
  }
  state.SetLabel(options.compare_starts ? "PnP start + guess start compared" : "PnP start only");
}
BENCHMARK(BM_CalibrateTsdTrial)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
