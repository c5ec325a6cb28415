// `mvtrack simulate <out-dir> [--config rig.yaml] [--preset paper] [--duration 180]
//  [--objects 20] [--seed 1] [--session 900 --trial 1] [--render-videos]`: writes a simulated
// TSD trial folder with its ground truth (see simulation/simulator.h) and prints a summary;
// with --render-videos also a synthetic video per camera (simulation/video_renderer.h).

#include <iostream>
#include <optional>

#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/trial_commands.h"

namespace mvtrack {
namespace {

struct SimulateCommandOptions {
  std::string out_dir;
  std::string preset;
  std::optional<double> duration_s;
  std::optional<int> num_objects;
  std::optional<int> seed;
  int session = 900;
  int trial = 1;
  bool render_videos = false;
  std::vector<std::string> reference_objects;
};

void RunSimulateCommand(const SimulateCommandOptions& cli) {
  const RigConfig config = LoadConfigOption();
  SimulationOptions options = ReadSimulationOptions(config, cli.preset);
  if (cli.duration_s) options.duration_s = *cli.duration_s;
  if (cli.num_objects) options.num_objects = *cli.num_objects;
  if (cli.seed) options.seed = *cli.seed;
  if (!cli.reference_objects.empty()) options.reference.objects = cli.reference_objects;
  const SimulateTrialReport report =
      SimulateTrialFolder(config, cli.out_dir, options, {cli.session, cli.trial, cli.render_videos});
  std::cout << report.summary << "wrote " << report.layout.dir.string() << " (prefix " << report.layout.prefix
            << "; true poses: " << report.true_poses_path.filename().string() << ", truth: "
            << report.layout.GroundTruthPath().filename().string() << ")\n" << report.reference_summary;
  if (report.videos) {
    const VideoRenderReport& r = *report.videos;
    std::cout << fmt::format("rendered {} videos of {} frames ({}x{}, {}) in {:.1f} s\n", r.videos.size(),
                             r.num_frames, r.width, r.height, options.video.fourcc, r.seconds);
  }
}

}  // namespace

void SetupSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateCommandOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Write a simulated TSD trial with ground truth");
  cmd->add_option("out-dir", options->out_dir, "Trial folder to write (created when missing)")->required();
  AddConfigOption(cmd);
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
