// Throughput of the TSD detection reader and writer on a real-size camera file: 5,400 frames
// (a 3-minute trial at 30 fps), ~176k detections, the TSD class names (docs/conventions.md §7, §9).
//
//   io_benchmark --benchmark_filter=Detections
//
// Two layouts are read: the one WriteTsdDetections writes (one flow list per detection) and
// PyYAML's default block layout, which published TSD files use.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "mvtrack/io/detections.h"
#include "mvtrack/io/trajectories.h"

namespace mvtrack {
namespace {

constexpr int kFrames = 5400;
constexpr double kMeanDetectionsPerFrame = 32.6;  // 176k / 5,400
constexpr unsigned kSeed = 20260101;

const std::vector<std::string>& TsdClassNames() {
  static const std::vector<std::string> kNames = {
      "bowl--salad", "bowl--cooker", "plate--pasta", "bread", "butter", "jam", "nutella", "salt",
      "shaker--pepper", "sugar", "cereal", "milk", "coffee", "wine--bottle", "water", "knife-bread",
      "utensil, pasta", "ladle", "utensil-spoon, salad", "utensil-fork, salad", "bowl--cereal", "plate",
      "teaspoon", "tablespoon", "fork", "knife", "glass-water", "glass--wine", "cup-coffee"};
  return kNames;
}

// Rounded like the published files, whose size (14.7 MB for 176k detections, docs/conventions.md §7) means
// about 7 characters per number.
double Round(double v, double step) { return std::round(v / step) * step; }
double Px(double v) { return Round(v, 1e-3); }

CameraDetections MakeDetections() {
  std::mt19937 rng(kSeed);
  std::poisson_distribution<int> count(kMeanDetectionsPerFrame);
  std::uniform_int_distribution<int> cls(0, static_cast<int>(TsdClassNames().size()) - 1);
  std::uniform_real_distribution<double> u(0.0, 1280.0), v(0.0, 720.0), size(8.0, 260.0), conf(0.25, 1.0);
  CameraDetections d;
  for (const auto& name : TsdClassNames()) d.InternClass(name);
  d.frames.resize(kFrames);
  for (auto& frame : d.frames) {
    const int n = count(rng);
    for (int i = 0; i < n; ++i)
      frame.push_back(Detection{cls(rng), Px(u(rng)), Px(v(rng)), Px(size(rng)), Px(size(rng)), Round(conf(rng), 1e-4)});
  }
  return d;
}

std::string QuotedName(const std::string& name) {
  return name.find(',') != std::string::npos ? "'" + name + "'" : name;
}

// PyYAML's yaml.dump layout (block lists, keys sorted as strings).
void WriteBlockLayout(const std::filesystem::path& path, const CameraDetections& d) {
  std::vector<std::string> keys;
  for (size_t f = 0; f < d.frames.size(); ++f) keys.push_back(std::to_string(f));
  std::sort(keys.begin(), keys.end());
  fmt::memory_buffer buf;
  auto it = std::back_inserter(buf);
  for (const auto& key : keys) {
    const auto& frame = d.frames[std::stoul(key)];
    fmt::format_to(it, "'{}':{}", key, frame.empty() ? " []\n" : "\n");
    for (const Detection& x : frame)
      fmt::format_to(it, "- - {}\n  - - {}\n    - {}\n    - {}\n    - {}\n  - {}\n",
                     QuotedName(d.class_names[x.class_id]), x.x_centre_px, x.y_centre_px, x.width_px,
                     x.height_px, x.confidence);
  }
  std::ofstream(path, std::ios::binary).write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

struct Files {
  CameraDetections detections;
  std::filesystem::path dir;
  std::filesystem::path flow;
  std::filesystem::path block;
  ~Files() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

const Files& GetFiles() {
  static const Files kFiles = [] {
    Files f;
    f.detections = MakeDetections();
    f.dir = std::filesystem::temp_directory_path() / fmt::format("mvtrack_io_benchmark_{}", ::getpid());
    std::filesystem::create_directories(f.dir);
    f.flow = f.dir / "flow.yolodetections.yaml";
    f.block = f.dir / "block.yolodetections.yaml";
    WriteTsdDetections(f.flow, f.detections);
    WriteBlockLayout(f.block, f.detections);
    return f;
  }();
  return kFiles;
}

void ReadDetections(benchmark::State& state, const std::filesystem::path& path) {
  const auto bytes = static_cast<int64_t>(std::filesystem::file_size(path));
  size_t n = 0;
  for (auto _ : state) {
    const CameraDetections d = ReadTsdDetections(path);
    n = d.NumDetections();
    benchmark::DoNotOptimize(n);
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["detections"] = static_cast<double>(n);
}

void BM_ReadTsdDetections(benchmark::State& state) { ReadDetections(state, GetFiles().flow); }
void BM_ReadTsdDetectionsPyYamlLayout(benchmark::State& state) { ReadDetections(state, GetFiles().block); }

void BM_WriteTsdDetections(benchmark::State& state) {
  const Files& f = GetFiles();
  const auto out = f.flow.parent_path() / "written.yolodetections.yaml";
  for (auto _ : state) WriteTsdDetections(out, f.detections);
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(std::filesystem::file_size(out)));
}

// A trial's trajectories: 20 objects over 5,400 frames (108k points with covariance).
std::vector<Tracklet> MakeTracklets() {
  constexpr int kObjects = 20;
  std::mt19937 rng(kSeed);
  std::normal_distribution<double> step(0.0, 0.002);
  std::vector<Tracklet> tracklets(kObjects);
  for (int i = 0; i < kObjects; ++i) {
    tracklets[i].id = i;
    tracklets[i].class_name = TsdClassNames()[i];
    Eigen::Vector3d x(0.5, -0.8, 0.75);
    for (int f = 0; f < kFrames; ++f) {
      x += Eigen::Vector3d(step(rng), step(rng), step(rng));
      TrajectoryPoint p;
      p.frame = f;
      p.position_in_world = x;
      p.covariance_m2 = Eigen::Vector3d(1e-4, 1.2e-4, 2e-4).asDiagonal();
      p.covariance_m2(0, 1) = p.covariance_m2(1, 0) = 1e-6 * step(rng);
      p.num_cameras = f % 5;
      tracklets[i].points.push_back(p);
    }
  }
  return tracklets;
}

void BM_WriteReadTsdTrajectories(benchmark::State& state) {
  const std::vector<Tracklet> tracklets = MakeTracklets();
  const auto path = GetFiles().dir / "t.3dtrajetories.yaml";
  for (auto _ : state) {
    WriteTsdTrajectories(path, tracklets);
    benchmark::DoNotOptimize(ReadTsdTrajectories(path).size());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(std::filesystem::file_size(path)));
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  state.counters["points"] = static_cast<double>(20 * kFrames);
}

BENCHMARK(BM_ReadTsdDetections)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadTsdDetectionsPyYamlLayout)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteTsdDetections)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteReadTsdTrajectories)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mvtrack

BENCHMARK_MAIN();
