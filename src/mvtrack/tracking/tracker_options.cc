#include "mvtrack/tracking/tracker_options.h"

#include <yaml-cpp/yaml.h>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr RenamedKey kRenamed[] = {
    {"min_confidence", "input.min_confidence"},
    {"duplicate_box_iou", "input.duplicate_box_iou"},
    {"max_outside_fraction", "input.max_outside_fraction"},
    {"measured_point", "measurement.point"},
    {"sigma_px", "measurement.sigma_px"},
    {"box_sigma_fraction", "measurement.box_sigma_fraction"},
    {"confidence_exponent", "measurement.confidence_exponent"},
    {"confidence_widens_gate", "measurement.confidence_widens_gate"},
    {"robust_dof", "measurement.robust_dof"},
    {"estimate_noise", "measurement.estimate_noise"},
    {"noise_estimate_samples", "measurement.noise_estimate_samples"},
    {"box_height_log_sigma", "measurement.box_height_log_sigma"},
    {"box_from_floor", "measurement.box_from_floor"},
    {"cut_box_probability", "measurement.cut_box_probability"},
    {"hold_depth_with_one_camera", "measurement.single_camera_depth", "true is 'hold', false 'free'"},
    {"height_prior_sigma_m", "measurement.height_prior_sigma_m",
     "a height prior is now chosen with measurement.single_camera_depth: height_prior"},
    {"rest_model", "motion.model", "true is 'rest_move', false 'constant_velocity'"},
    {"rest_position_noise_m_per_sqrt_s", "motion.rest_position_noise_m_per_sqrt_s"},
    {"move_acceleration_noise_m_per_s2", "motion.move_acceleration_noise_m_per_s2"},
    {"move_vertical_acceleration_noise_m_per_s2", "motion.move_vertical_acceleration_noise_m_per_s2"},
    {"rest_to_move_rate_per_s", "motion.rest_to_move_rate_per_s"},
    {"move_to_rest_rate_per_s", "motion.move_to_rest_rate_per_s"},
    {"initial_velocity_sigma_m_per_s", "motion.initial_velocity_sigma_m_per_s"},
    {"initial_move_probability", "motion.initial_move_probability"},
    {"initial_position_sigma_m", "initiation.position_sigma_m"},
    {"gate_chi2", "association.gate_chi2"},
    {"association", "association.mode", "association is a section now: write association: {mode: ...}"},
    {"multi_view_gate_chi2", "association.multi_view_gate_chi2"},
    {"hypotheses", "hypotheses.count", "hypotheses is a section now: write hypotheses: {count: N}"},
    {"hypothesis_margin", "hypotheses.margin"},
    {"hypothesis_merge_chi2", "hypotheses.merge_chi2"},
    {"detection_probability", "hypotheses.detection_probability"},
    {"occluded_detection_probability", "hypotheses.occluded_detection_probability"},
    {"new_track_cost", "hypotheses.new_track_cost"},
    {"clutter_per_image", "hypotheses.clutter_per_image"},
    {"exclusion_distance_m", "hypotheses.exclusion_distance_m"},
    {"exclusion_cost", "hypotheses.exclusion_cost"},
    {"max_single_camera_s", "ending.max_single_camera_s"},
    {"max_position_sigma_m", "ending.max_position_sigma_m"},
    {"max_missed_s", "ending.max_missed_s"},
    {"min_measured_s", "ending.min_measured_s"},
    {"init_ray_distance_m", "initiation.ray_distance_m"},
    {"parallel_angle_rad", "initiation.parallel_angle_rad"},
    {"unique_class_min_cameras", "initiation.unique_class_min_cameras"},
    {"multi_class_min_cameras", "initiation.multi_class_min_cameras"},
    {"init_max_reprojection_px", "initiation.max_reprojection_px"},
    {"init_refine_iterations", "initiation.refine_iterations"},
    {"new_track_min_distance_m", "initiation.min_distance_m"},
    {"new_track_relaxed_distance_m", "initiation.relaxed_distance_m"},
    {"relax_every_s", "initiation.relax_every_s"},
    {"young_track_s", "duplicates.young_track_s"},
    {"merge_distance_m", "duplicates.merge_distance_m"},
    {"unique_merge_distance_m", "duplicates.unique_merge_distance_m"},
    {"merge_after_s", "duplicates.merge_after_s"},
    {"link", "linking.enabled"},
    {"link_max_gap_s", "linking.max_gap_s"},
    {"link_max_overlap_s", "linking.max_overlap_s"},
    {"link_distance_m", "linking.distance_m"},
    {"link_speed_m_per_s", "linking.speed_m_per_s"},
    {"smooth", "smoothing.enabled"},
    {"paper_mode", "preset: paper", "the paper's configuration is the 'paper' preset (or `mvtrack track --paper-mode`)"},
    {"paper_position_variance_m2", "motion.random_walk_variance_m2_per_s", "now per second (0.1 m² per frame at 30 fps is 3.0)"},
    {"paper_association_distance_m", "association.nearest_ray_distance_m"},
};

}  // namespace

std::span<const RenamedKey> TrackerOptions::RenamedKeys() { return kRenamed; }

void TrackerOptions::Check() const {
  input.Check();
  measurement.Check();
  motion.Check();
  association.Check();
  hypotheses.Check();
  initiation.Check();
  duplicates.Check();
  ending.Check();
  volume.Check();
  linking.Check();
  uncertainty.Check();
}

TrackerOptions WithPreset(const TrackerOptions& base, const std::string& preset) {
  RigConfig config = BuiltinTsdConfig();
  YAML::Emitter out;
  WriteOptions(out, base);
  config.sections[TrackerOptions::kSection] = YAML::Load(out.c_str());
  return WithPresetApplied(config, preset).Read<TrackerOptions>();
}

std::vector<std::string> AdaptToRig(int num_cameras,
                                    const std::function<std::optional<std::string>(const std::string&)>& where_set,
                                    TrackerOptions* options, int num_moving) {
  MVTRACK_CHECK(options != nullptr && num_moving >= 0);
  std::vector<std::string> adapted;
  const TrackerOptions defaults;
  const int total = num_cameras + num_moving;
  // What the rig gives everywhere: its stationary cameras, or two views with a moving one.
  const int everywhere = num_moving == 0 ? num_cameras : std::min(total, std::max(2, num_cameras));
  auto fit = [&](const char* key, int* value, int default_value, const char* what) {
    const std::optional<std::string> where = where_set ? where_set(key) : std::nullopt;
    // A file that repeats the default (a `mvtrack config show` dump) asked for nothing else.
    const bool user_set = where && *value != default_value;
    if (user_set && *value <= total) return;
    if (!user_set && *value <= everywhere) return;
    if (user_set)
      throw OptionError(fmt::format("{}: tracking.{}: {} cameras can never be met by this trial's {} cameras ({} "
                                    "would never start a track); set it to {} or less, or leave it out (the default "
                                    "follows the rig)",
                                    *where, key, *value, total, what, total));
    const std::string rig = num_moving == 0
                                ? fmt::format("a rig of {} cameras cannot give more views", num_cameras)
                                : fmt::format("a rig of {} stationary cameras cannot give more views everywhere (the "
                                              "{} moving one(s) see only where their wearer looks)",
                                              num_cameras, num_moving);
    adapted.push_back(fmt::format("tracking.{} {} -> {}: {}{}", key, *value, everywhere, rig,
                                  where ? fmt::format(" ({} sets the default)", *where) : std::string()));
    *value = everywhere;
  };
  fit("initiation.unique_class_min_cameras", &options->initiation.unique_class_min_cameras,
      defaults.initiation.unique_class_min_cameras, "an object of a unique class");
  fit("initiation.multi_class_min_cameras", &options->initiation.multi_class_min_cameras,
      defaults.initiation.multi_class_min_cameras, "an object of a class with several instances");
  return adapted;
}

}  // namespace mvtrack
