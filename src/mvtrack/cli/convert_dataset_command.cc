// `mvtrack convert cmc|wildtrack <dataset files> <trial-dir>`: a public multi-camera dataset
// as a trial folder mvtrack tracks and evaluates unchanged (detections per camera, camera
// poses, ground truth, a rig config with the `people` preset):
//
//   mvtrack convert cmc --detections .../CMC1 --cameras camera_matrices_P_3x4.txt
//       --truth .../GT_J_1_1_WORLD_CENTROID.txt cmc1/
//   mvtrack convert wildtrack --annotations .../annotations_positions
//       --calibrations .../calibrations wildtrack/
//   mvtrack track cmc1 --config cmc1/rig.yaml && mvtrack evaluate cmc1 --config cmc1/rig.yaml

#include <iostream>
#include <map>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "mvtrack/cli/command.h"
#include "mvtrack/io/cmc_import.h"
#include "mvtrack/io/imported_trial.h"
#include "mvtrack/io/wildtrack_import.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

struct ConvertDatasetOptions {
  std::string output_dir;
  std::string prefix = "s001t01";
  std::string name;
  // CMC
  std::string detections_dir;
  std::string cameras_path;
  std::string truth_path;
  std::vector<std::string> coco_classes = {"1=person"};
  double min_score = 0.3;
  // WILDTRACK
  std::string annotations_dir;
  std::string calibrations_dir;
  std::string intrinsics_folder = "intrinsic_zero";
  int max_frames = 0;
};

// "1=person" → (1, "person").
std::map<int, std::string> ParseCocoClasses(const std::vector<std::string>& items) {
  std::map<int, std::string> out;
  for (const std::string& item : items) {
    const size_t eq = item.find('=');
    int id = -1;
    try {
      size_t used = 0;
      id = eq == std::string::npos ? -1 : std::stoi(item.substr(0, eq), &used);
      if (used != eq) id = -1;
    } catch (const std::exception&) {
      id = -1;
    }
    if (id < 0 || eq + 1 >= item.size())
      throw OptionError(fmt::format("--coco-class: expected ID=NAME such as 1=person, got '{}'", item));
    out[id] = item.substr(eq + 1);
  }
  return out;
}

void Report(const ImportedTrial& trial, const std::vector<std::filesystem::path>& written) {
  size_t num_detections = 0, num_frames = 0;
  for (const auto& [camera, d] : trial.detections) {
    num_frames = std::max(num_frames, d.frames.size());
    for (const auto& f : d.frames) num_detections += f.size();
  }
  std::cout << fmt::format("{} cameras, {} frames at {} fps, {} detections, {} ground-truth rows\n",
                           trial.cameras.size(), num_frames, trial.rig.scene.fps, num_detections, trial.truth.size());
  for (const auto& path : written) std::cout << "wrote " << path.string() << "\n";
}

void RunConvertCmc(const ConvertDatasetOptions& o) {
  CmcImportOptions cmc;
  cmc.detections_dir = o.detections_dir;
  cmc.projection_matrices = o.cameras_path;
  cmc.truth = o.truth_path;
  cmc.classes = ParseCocoClasses(o.coco_classes);
  cmc.min_score = o.min_score;
  cmc.name = o.name.empty() ? std::filesystem::path(o.detections_dir).filename().string() : o.name;
  const ImportedTrial trial = ImportCmcTrial(cmc);
  Report(trial, WriteImportedTrial(o.output_dir, o.prefix, trial));
}

void RunConvertWildtrack(const ConvertDatasetOptions& o) {
  WildtrackImportOptions w;
  w.annotations_dir = o.annotations_dir;
  w.calibrations_dir = o.calibrations_dir;
  w.intrinsics_folder = o.intrinsics_folder;
  w.max_frames = o.max_frames;
  if (!o.name.empty()) w.name = o.name;
  const ImportedTrial trial = ImportWildtrackTrial(w);
  Report(trial, WriteImportedTrial(o.output_dir, o.prefix, trial));
}

void AddCommon(CLI::App* app, ConvertDatasetOptions* o) {
  app->add_option("trial-dir", o->output_dir, "Trial folder to write (created when missing)")->required();
  app->add_option("--prefix", o->prefix, "Trial prefix of the written files (sSSStTT)")->capture_default_str();
  app->add_option("--name", o->name, "Scene name in the written rig.yaml");
}

}  // namespace

void SetupConvertDatasetCommands(CLI::App* convert) {
  auto o = std::make_shared<ConvertDatasetOptions>();
  CLI::App* cmc = convert->add_subcommand(
      "cmc", "CMC people dataset (per-frame normalised-box CSVs + 3x4 projection matrices + GT_J_*) -> trial folder");
  AddCommon(cmc, o.get());
  cmc->add_option("--detections", o->detections_dir, "Folder holding Cam_1 .. Cam_k of NNNNNN.csv files")->required();
  cmc->add_option("--cameras", o->cameras_path, "Projection matrices cam1 .. camk (camera_matrices_P_3x4.txt)")
      ->required();
  cmc->add_option("--truth", o->truth_path, "Ground truth GT_J_*_WORLD_CENTROID.txt (MOT 3D, metres)");
  cmc->add_option("--coco-class", o->coco_classes, "COCO class ids kept, as ID=NAME (repeatable)")
      ->capture_default_str();
  cmc->add_option("--min-score", o->min_score, "Drop detections scoring below (the CMC authors keep >= 0.3)")
      ->capture_default_str();
  cmc->callback([o] { RunConvertCmc(*o); });

  CLI::App* wild = convert->add_subcommand(
      "wildtrack", "WILDTRACK (annotations_positions/*.json + calibrations/) -> trial folder, boxes as detections");
  AddCommon(wild, o.get());
  wild->add_option("--annotations", o->annotations_dir, "Folder of NNNNNNNN.json annotation files")->required();
  wild->add_option("--calibrations", o->calibrations_dir, "Folder with extrinsic/ and the intrinsics folder")
      ->required();
  wild->add_option("--intrinsics-folder", o->intrinsics_folder,
                   "Intrinsics subfolder (intrinsic_zero: the undistorted frames the boxes refer to)")
      ->capture_default_str();
  wild->add_option("--frames", o->max_frames, "Only the first N annotation files (0: all)")->capture_default_str();
  wild->callback([o] { RunConvertWildtrack(*o); });
}

}  // namespace mvtrack
