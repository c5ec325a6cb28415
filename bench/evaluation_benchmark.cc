// Evaluation of a trial-sized result: 5,400 frames (3 minutes at 30 fps), 20 objects, tracks
// with 1 cm noise, gaps and a few spurious tracklets (~108,000 truth and ~110,000 track points).

#include <random>

#include <benchmark/benchmark.h>

#include "mvtrack/evaluation/evaluate.h"

namespace {

struct Trial {
  std::vector<mvtrack::GroundTruthRow> truth;
  std::vector<mvtrack::Tracklet> tracks;
};

Trial MakeTrial(int num_frames, int num_objects) {
  Trial trial;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  const char* classes[] = {"cup", "plate", "bowl", "fork"};
  int next_track_id = 0;
  for (int o = 0; o < num_objects; ++o) {
    const std::string cls = classes[o % 4];
    const Eigen::Vector3d start(0.3 * o, 0.0, 0.9), end(0.3 * o, 2.0, 0.75);
    const int carry_start = (o * 250) % (num_frames - 100), carry_frames = 60;
    mvtrack::Tracklet track{next_track_id++, cls, {}};
    for (int f = 0; f < num_frames; ++f) {
      const double s = std::clamp((f - carry_start) / static_cast<double>(carry_frames), 0.0, 1.0);
      const Eigen::Vector3d p = start + s * (end - start);
      trial.truth.push_back({f, o, cls, p, 3, ""});
      if (f % 500 == 0 && f > 0) {  // the track breaks: a new identity continues
        trial.tracks.push_back(track);
        track = {next_track_id++, cls, {}};
      }
      if ((f / 37) % 11 == 3) continue;  // periodic misses
      track.points.push_back({f, p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)),
                              Eigen::Matrix3d::Identity() * 1e-4, 2});
    }
    trial.tracks.push_back(track);
  }
  for (int k = 0; k < 30; ++k) {  // spurious short tracklets
    mvtrack::Tracklet t{next_track_id++, classes[k % 4], {}};
    for (int f = k * 150; f < k * 150 + 40 && f < num_frames; ++f)
      t.points.push_back({f, Eigen::Vector3d(0.1 * k, 1.0, 0.8), Eigen::Matrix3d::Identity() * 1e-4, 1});
    trial.tracks.push_back(t);
  }
  return trial;
}

void BM_EvaluateTrial(benchmark::State& state) {
  const Trial trial = MakeTrial(5400, 20);
  mvtrack::EvaluationOptions options;
  options.per_class = state.range(0) != 0;
  for (auto _ : state) {
    mvtrack::EvaluationReport report = mvtrack::EvaluateTrajectories(
        trial.truth, trial.tracks, [](const std::string& c) { return c; }, 30.0, options);
    benchmark::DoNotOptimize(report);
  }
  state.counters["truth_points"] = static_cast<double>(trial.truth.size());
}
BENCHMARK(BM_EvaluateTrial)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
