#pragma once
// Options of the 3D tracker (the rig config's `tracking:` section). Every constant of the
// paper's §4.4–4.5 lives here; `paper_mode` switches to the paper's own configuration
// (position-only random walk, greedy nearest ray, no smoothing, rays without distortion) so
// the improvements of conventions.md §10 can be measured against it on the same detections.

namespace mvtrack {

struct TrackerOptions {
  static constexpr const char* kSection = "tracking";  // rig config section
  // Input filtering.
  double min_confidence = 0.5;
  // A detection centre further than this fraction of the image size outside the image is
  // rejected (boxes of objects cut by the border may lie a little outside).
  double max_outside_fraction = 0.25;

  // Measurement model: sigma' = sigma_px · (2 − conf)^confidence_exponent (paper §4.5).
  double sigma_px = 0.35;
  double confidence_exponent = 10.0;

  // Motion (IMM of a resting and a constant-velocity model), SI units.
  double rest_position_noise_m_per_sqrt_s = 0.002;     // random walk density of a resting object
  double move_acceleration_noise_m_per_s2 = 3.0;       // white acceleration of a carried object
  double rest_to_move_probability = 0.01;              // per frame at 30 fps, scaled with dt
  double move_to_rest_probability = 0.02;
  double initial_position_sigma_m = 0.03;
  double initial_velocity_sigma_m_per_s = 0.3;
  double initial_move_probability = 0.1;

  // Association: chi-square gate on the pixel innovation (2 dof; 13.8 = 99.9 %).
  double gate_chi2 = 13.8;

  // Initiation.
  double init_ray_distance_m = 0.04;           // epsilon: closest approach of two rays
  double parallel_angle_rad = 0.39269908169872414;  // pi/8: nearly parallel rays count once
  int unique_class_min_cameras = 2;
  int multi_class_min_cameras = 3;
  double init_max_reprojection_px = 15.0;      // after Gauss-Newton refinement, per ray
  int init_refine_iterations = 5;
  double new_track_min_distance_m = 0.25;      // no birth this close to a track of its class
  double new_track_relaxed_distance_m = 0.04;  // ... except every relax_every_frames frames
  int relax_every_frames = 100;
  // A track younger than this that comes within merge_distance_m of an older track of its
  // class is deleted; older tracks may stack.
  int young_track_frames = 60;
  double merge_distance_m = 0.05;

  // Track management.
  int max_missed_frames = 100;
  int min_measurements = 30;

  bool smooth = true;
  bool paper_mode = false;
  // Paper mode: random walk variance per frame (m²) and the greedy ray-distance threshold.
  double paper_position_variance_m2 = 0.1;
  double paper_association_distance_m = 0.1;

  template <typename V>
  void VisitFields(V& v) {
    v("min_confidence", min_confidence);
    v("max_outside_fraction", max_outside_fraction);
    v("sigma_px", sigma_px);
    v("confidence_exponent", confidence_exponent);
    v("rest_position_noise_m_per_sqrt_s", rest_position_noise_m_per_sqrt_s);
    v("move_acceleration_noise_m_per_s2", move_acceleration_noise_m_per_s2);
    v("rest_to_move_probability", rest_to_move_probability);
    v("move_to_rest_probability", move_to_rest_probability);
    v("initial_position_sigma_m", initial_position_sigma_m);
    v("initial_velocity_sigma_m_per_s", initial_velocity_sigma_m_per_s);
    v("initial_move_probability", initial_move_probability);
    v("gate_chi2", gate_chi2);
    v("init_ray_distance_m", init_ray_distance_m);
    v("parallel_angle_rad", parallel_angle_rad);
    v("unique_class_min_cameras", unique_class_min_cameras);
    v("multi_class_min_cameras", multi_class_min_cameras);
    v("init_max_reprojection_px", init_max_reprojection_px);
    v("init_refine_iterations", init_refine_iterations);
    v("new_track_min_distance_m", new_track_min_distance_m);
    v("new_track_relaxed_distance_m", new_track_relaxed_distance_m);
    v("relax_every_frames", relax_every_frames);
    v("young_track_frames", young_track_frames);
    v("merge_distance_m", merge_distance_m);
    v("max_missed_frames", max_missed_frames);
    v("min_measurements", min_measurements);
    v("smooth", smooth);
    v("paper_mode", paper_mode);
    v("paper_position_variance_m2", paper_position_variance_m2);
    v("paper_association_distance_m", paper_association_distance_m);
  }

  // Throws OptionError for values out of range.
  void Check() const;
};

}  // namespace mvtrack
