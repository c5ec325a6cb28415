// `mvtrack simulate <out-dir> [--config rig.yaml] [--preset paper] [--duration 180]
//  [--objects 20] [--seed 1] [--session 900 --trial 1] [--render-videos]`: writes a simulated
// TSD trial folder with its ground truth (see simulation/simulator.h) and prints a summary;
// with --render-videos also a synthetic video per camera (simulation/video_renderer.h).

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include "mvtrack/cli/command.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/plotting/palette.h"
#include "mvtrack/simulation/mocap_reference.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/simulation/video_renderer.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct SimulateCommandOptions {
  std::string out_dir;
  std::string config_path;
  std::string preset;
  std::optional<double> duration_s;
  std::optional<int> num_objects;
  std::optional<int> seed;
  int session = 900;
  int trial = 1;
  bool render_videos = false;
  std::vector<std::string> reference_objects;
};

// Share of white mixed into the plots' class colours for the video's objects, so the
// viewer's overlays (drawn in the pure colours) stand out on them.
constexpr double kVideoColourWhite = 0.35;

ClassColourBgr LightPaletteColours(const SceneConfig& scene) {
  return [scene](const std::string& class_name) {
    const Rgb c = StyleColour(std::max(0, scene.TrackedClassIndex(class_name)));
    auto byte = [](double v) {
      return static_cast<std::uint8_t>(std::lround(255.0 * ((1.0 - kVideoColourWhite) * v + kVideoColourWhite)));
    };
    return std::array<std::uint8_t, 3>{byte(c.b), byte(c.g), byte(c.r)};
  };
}

void RunSimulateCommand(const SimulateCommandOptions& cli) {
  const RigConfig config = LoadRigConfigOrDefault(
      cli.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(cli.config_path));
  SimulationOptions options = ReadSimulationOptions(config, cli.preset);
  if (cli.duration_s) options.duration_s = *cli.duration_s;
  if (cli.num_objects) options.num_objects = *cli.num_objects;
  if (cli.seed) options.seed = *cli.seed;
  if (!cli.reference_objects.empty()) options.reference.objects = cli.reference_objects;
  options.Check();
  const SimulatedTrial trial = SimulateTrial(config, options);
  TrialFiles layout;
  layout.dir = cli.out_dir;
  layout.prefix = TrialPrefix(cli.session, cli.trial);
  WriteSimulatedTrial(trial, layout);
  std::cout << FormatSimulationSummary(trial) << "wrote " << layout.dir.string() << " (prefix " << layout.prefix
            << "; true poses: " << TrueCameraPosesPath(layout).filename().string() << ", truth: "
            << layout.GroundTruthPath().filename().string() << ")\n" << WriteMocapReference(trial, layout);
  if (cli.render_videos) {
    const VideoRenderReport r = RenderSimulatedVideos(trial, LightPaletteColours(config.scene), layout, options.video);
    std::cout << fmt::format("rendered {} videos of {} frames ({}x{}, {}) in {:.1f} s\n", r.videos.size(),
                             r.num_frames, r.width, r.height, options.video.fourcc, r.seconds);
  }
}

}  // namespace

void SetupSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateCommandOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Write a simulated TSD trial with ground truth");
  cmd->add_option("out-dir", options->out_dir, "Trial folder to write (created when missing)")->required();
  cmd->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  cmd->add_option("--preset", options->preset, "Detection model: easy, paper or hard (default: the config's)")
      ->check(CLI::IsMember(DetectionModelPresetNames()));
  cmd->add_option("--duration", options->duration_s, "Trial length in seconds (default 180)");
  cmd->add_option("--objects", options->num_objects, "Number of objects (default 20)");
  cmd->add_option("--seed", options->seed, "Random seed (same seed, same files)");
  cmd->add_option("--session", options->session, "Session number for the file prefix")->check(CLI::Range(0, 999));
  cmd->add_option("--trial", options->trial, "Trial number for the file prefix")->check(CLI::Range(0, 99));
  cmd->add_flag("--render-videos", options->render_videos,
                "Also write a synthetic video.<camera>.data.mp4 per camera (config simulation.video)");
  cmd->add_option("--reference", options->reference_objects,
                  "Also write a Motive-layout mocap reference for these classes (config simulation.reference)")
      ->delimiter(',');
  cmd->callback([options] { RunSimulateCommand(*options); });
}

}  // namespace mvtrack
