#include "mvtrack/tracking/tracker_options.h"

#include <cmath>

#include "mvtrack/util/error.h"

namespace mvtrack {

void TrackerOptions::Check() const {
  MVTRACK_CHECK_OPTION(min_confidence >= 0.0 && min_confidence <= 1.0, "tracking.min_confidence must be in [0, 1], got {}", min_confidence);
  MVTRACK_CHECK_OPTION(max_outside_fraction >= 0.0, "tracking.max_outside_fraction must be >= 0, got {}", max_outside_fraction);
  MVTRACK_CHECK_OPTION(measured_point == "centre" || measured_point == "bottom",
                       "tracking.measured_point must be 'centre' or 'bottom', got '{}'", measured_point);
  MVTRACK_CHECK_OPTION(sigma_px > 0.0, "tracking.sigma_px must be > 0, got {}", sigma_px);
  MVTRACK_CHECK_OPTION(box_sigma_fraction >= 0.0, "tracking.box_sigma_fraction must be >= 0, got {}", box_sigma_fraction);
  MVTRACK_CHECK_OPTION(confidence_exponent >= 0.0, "tracking.confidence_exponent must be >= 0, got {}", confidence_exponent);
  MVTRACK_CHECK_OPTION(duplicate_box_iou > 0.0 && duplicate_box_iou <= 1.0,
                       "tracking.duplicate_box_iou must be in (0, 1] (1: off), got {}", duplicate_box_iou);
  MVTRACK_CHECK_OPTION(noise_estimate_samples >= 20, "tracking.noise_estimate_samples must be >= 20, got {}",
                       noise_estimate_samples);
  MVTRACK_CHECK_OPTION(robust_dof >= 0.0, "tracking.robust_dof must be >= 0 (0: Gaussian), got {}", robust_dof);
  MVTRACK_CHECK_OPTION(rest_position_noise_m_per_sqrt_s > 0.0, "tracking.rest_position_noise_m_per_sqrt_s must be > 0");
  MVTRACK_CHECK_OPTION(move_acceleration_noise_m_per_s2 > 0.0, "tracking.move_acceleration_noise_m_per_s2 must be > 0");
  MVTRACK_CHECK_OPTION(move_vertical_acceleration_noise_m_per_s2 >= 0.0,
                       "tracking.move_vertical_acceleration_noise_m_per_s2 must be >= 0 (0: as the horizontal), got {}",
                       move_vertical_acceleration_noise_m_per_s2);
  MVTRACK_CHECK_OPTION(rest_to_move_rate_per_s > 0.0, "tracking.rest_to_move_rate_per_s must be > 0, got {}", rest_to_move_rate_per_s);
  MVTRACK_CHECK_OPTION(move_to_rest_rate_per_s > 0.0, "tracking.move_to_rest_rate_per_s must be > 0, got {}", move_to_rest_rate_per_s);
  MVTRACK_CHECK_OPTION(initial_position_sigma_m > 0.0 && initial_velocity_sigma_m_per_s > 0.0, "tracking initial sigmas must be > 0");
  MVTRACK_CHECK_OPTION(initial_move_probability > 0.0 && initial_move_probability < 1.0, "tracking.initial_move_probability must be in (0, 1)");
  MVTRACK_CHECK_OPTION(box_height_log_sigma >= 0.0, "tracking.box_height_log_sigma must be >= 0 (0: off), got {}",
                       box_height_log_sigma);
  MVTRACK_CHECK_OPTION(cut_box_probability >= 0.0 && cut_box_probability < 1.0,
                       "tracking.cut_box_probability must be in [0, 1) (0: off), got {}", cut_box_probability);
  // A box is read as cut by comparing its height with the predicted one.
  MVTRACK_CHECK_OPTION(cut_box_probability == 0.0 || box_height_log_sigma > 0.0,
                       "tracking.cut_box_probability {} needs tracking.box_height_log_sigma > 0 (0: off)",
                       cut_box_probability);
  MVTRACK_CHECK_OPTION(!BoxFromFloor() || box_height_log_sigma > 0.0,
                       "tracking.box_from_floor (true in the people preset) needs box_height_log_sigma > 0: set "
                       "box_from_floor: false to track without box heights");
  MVTRACK_CHECK_OPTION(gate_chi2 > 0.0, "tracking.gate_chi2 must be > 0, got {}", gate_chi2);
  MVTRACK_CHECK_OPTION(association == "per_camera" || association == "multi_view",
                       "tracking.association must be 'per_camera' or 'multi_view', got '{}'", association);
  link.Check();
  MVTRACK_CHECK_OPTION(hypotheses >= 1 && hypotheses <= 1000, "tracking.hypotheses must be in [1, 1000], got {}",
                       hypotheses);
  MVTRACK_CHECK_OPTION(detection_probability > 0.0 && detection_probability < 1.0,
                       "tracking.detection_probability must be in (0, 1), got {}", detection_probability);
  MVTRACK_CHECK_OPTION(occluded_detection_probability > 0.0 && occluded_detection_probability < 1.0,
                       "tracking.occluded_detection_probability must be in (0, 1), got {}",
                       occluded_detection_probability);
  MVTRACK_CHECK_OPTION(clutter_per_image > 0.0, "tracking.clutter_per_image must be > 0, got {}", clutter_per_image);
  MVTRACK_CHECK_OPTION(new_track_cost >= 0.0, "tracking.new_track_cost must be >= 0, got {}", new_track_cost);
  MVTRACK_CHECK_OPTION(exclusion_distance_m >= 0.0 && std::isfinite(exclusion_distance_m),
                       "tracking.exclusion_distance_m must be >= 0, got {}", exclusion_distance_m);
  MVTRACK_CHECK_OPTION(exclusion_cost >= 0.0 && std::isfinite(exclusion_cost),
                       "tracking.exclusion_cost must be >= 0, got {}", exclusion_cost);
  MVTRACK_CHECK_OPTION(hypothesis_margin > 0.0, "tracking.hypothesis_margin must be > 0, got {}", hypothesis_margin);
  MVTRACK_CHECK_OPTION(hypothesis_merge_chi2 >= 0.0 && std::isfinite(hypothesis_merge_chi2),
                       "tracking.hypothesis_merge_chi2 must be >= 0, got {}", hypothesis_merge_chi2);
  MVTRACK_CHECK_OPTION(height_prior_sigma_m >= 0.0, "tracking.height_prior_sigma_m must be >= 0, got {}",
                       height_prior_sigma_m);
  MVTRACK_CHECK_OPTION(multi_view_gate_chi2 > 0.0, "tracking.multi_view_gate_chi2 must be > 0, got {}",
                       multi_view_gate_chi2);
  MVTRACK_CHECK_OPTION(max_single_camera_s > 0.0, "tracking.max_single_camera_s must be > 0, got {}", max_single_camera_s);
  MVTRACK_CHECK_OPTION(max_position_sigma_m > 0.0, "tracking.max_position_sigma_m must be > 0, got {}", max_position_sigma_m);
  volume.Check();
  MVTRACK_CHECK_OPTION(init_ray_distance_m > 0.0, "tracking.init_ray_distance_m must be > 0");
  MVTRACK_CHECK_OPTION(parallel_angle_rad >= 0.0 && parallel_angle_rad < 1.5707963267948966, "tracking.parallel_angle_rad must be in [0, pi/2)");
  MVTRACK_CHECK_OPTION(unique_class_min_cameras >= 2 && multi_class_min_cameras >= 2, "tracking: initiation needs at least 2 cameras");
  MVTRACK_CHECK_OPTION(init_max_reprojection_px > 0.0, "tracking.init_max_reprojection_px must be > 0");
  MVTRACK_CHECK_OPTION(init_refine_iterations >= 0, "tracking.init_refine_iterations must be >= 0");
  MVTRACK_CHECK_OPTION(new_track_min_distance_m >= 0.0 && new_track_relaxed_distance_m >= 0.0, "tracking new-track distances must be >= 0");
  MVTRACK_CHECK_OPTION(relax_every_s > 0.0, "tracking.relax_every_s must be > 0, got {}", relax_every_s);
  MVTRACK_CHECK_OPTION(young_track_s >= 0.0 && merge_distance_m >= 0.0 && unique_merge_distance_m >= 0.0 && merge_after_s >= 0.0,
                       "tracking merge options must be >= 0");
  MVTRACK_CHECK_OPTION(max_missed_s > 0.0, "tracking.max_missed_s must be > 0, got {}", max_missed_s);
  MVTRACK_CHECK_OPTION(min_measured_s >= 0.0, "tracking.min_measured_s must be >= 0, got {}", min_measured_s);
  MVTRACK_CHECK_OPTION(paper_position_variance_m2 > 0.0 && paper_association_distance_m > 0.0, "tracking paper-mode options must be > 0");
}

}  // namespace mvtrack
