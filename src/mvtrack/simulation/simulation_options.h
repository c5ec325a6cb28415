#pragma once
// Options of the trial simulator (rig config section `simulation:`).
//
//   simulation:
//     preset: paper          # easy | paper | hard: sets every `detection:` knob
//     duration_s: 180
//     num_objects: 20
//     seed: 1
//     detection: {miss_probability_base: 0.05}   # explicit keys override the preset
//
// ReadSimulationOptions() applies the preset first and the explicit keys on top of it.

#include <string>
#include <vector>

#include "mvtrack/simulation/mocap_reference.h"
#include "mvtrack/simulation/video_render_options.h"

namespace mvtrack {

struct RigConfig;

// The synthetic detector: how a visible object becomes (or fails to become) a box.
struct DetectionModelOptions {
  // Pixel noise of the box centre: sigma = pixel_noise_sigma_px + motion_blur_gain * image
  // speed (px/frame), so moving objects are located worse (motion blur).
  double pixel_noise_sigma_px = 1.5;
  double motion_blur_gain = 0.15;
  // Relative noise of box width and height.
  double box_size_noise = 0.05;
  // Miss probability = base + per_px_speed * image speed + per_m * max(0, depth - reference),
  // clamped to max_miss_probability. A miss continues into the next frame with
  // miss_burst_probability (real detectors lose an object for runs of frames).
  double miss_probability_base = 0.08;
  double miss_probability_per_px_speed = 0.01;
  double miss_probability_per_m = 0.03;
  double miss_reference_depth_m = 2.0;
  double max_miss_probability = 0.9;
  double miss_burst_probability = 0.5;
  // Objects whose box is smaller than this (px, larger side) are not detected.
  double min_box_size_px = 6.0;
  // Random false positives per frame and camera (Poisson): random class, random place,
  // confidence mostly low. Ghosts: per camera, fixed spots that a detector keeps mistaking
  // for an object (a fixed class and place), each present in a frame with ghost_probability.
  double false_positives_per_frame = 1.0;
  int ghosts_per_camera = 1;
  double ghost_probability = 0.3;
  // Probability that a class of a merge group (SPEC §2: salt/sugar, the salad utensils) is
  // reported as another member of its group.
  double class_confusion_probability = 0.1;
  // Probability of a second box near the first (a duplicate the NMS did not remove).
  double duplicate_probability = 0.01;
  // Confidence = base - per_px_speed * speed - per_m * depth - per_px_error * |centre error|
  // + N(0, sigma), clamped to [min_confidence, max_confidence]. Detections below
  // min_confidence are dropped, as a detector with that threshold does (the paper used 0.2).
  double confidence_base = 0.9;
  double confidence_per_px_speed = 0.01;
  double confidence_per_m = 0.03;
  double confidence_per_px_error = 0.03;
  double confidence_sigma = 0.06;
  double min_confidence = 0.2;
  double max_confidence = 0.99;

  template <typename V>
  void VisitFields(V& v) {
    v("pixel_noise_sigma_px", pixel_noise_sigma_px);
    v("motion_blur_gain", motion_blur_gain);
    v("box_size_noise", box_size_noise);
    v("miss_probability_base", miss_probability_base);
    v("miss_probability_per_px_speed", miss_probability_per_px_speed);
    v("miss_probability_per_m", miss_probability_per_m);
    v("miss_reference_depth_m", miss_reference_depth_m);
    v("max_miss_probability", max_miss_probability);
    v("miss_burst_probability", miss_burst_probability);
    v("min_box_size_px", min_box_size_px);
    v("false_positives_per_frame", false_positives_per_frame);
    v("ghosts_per_camera", ghosts_per_camera);
    v("ghost_probability", ghost_probability);
    v("class_confusion_probability", class_confusion_probability);
    v("duplicate_probability", duplicate_probability);
    v("confidence_base", confidence_base);
    v("confidence_per_px_speed", confidence_per_px_speed);
    v("confidence_per_m", confidence_per_m);
    v("confidence_per_px_error", confidence_per_px_error);
    v("confidence_sigma", confidence_sigma);
    v("min_confidence", min_confidence);
    v("max_confidence", max_confidence);
  }
  void Check() const;
};

// The knobs of a preset: "easy", "paper" (plausible for the TSD recordings), "hard".
// Throws OptionError for another name.
DetectionModelOptions DetectionModelPreset(const std::string& preset);
const std::vector<std::string>& DetectionModelPresetNames();

struct SimulationOptions {
  std::string preset = "paper";
  double duration_s = 180.0;  // the frame rate comes from the scene
  int num_objects = 20;
  int seed = 1;
  // True camera poses: the config's initial pose jittered by these (normal sigmas).
  double camera_position_jitter_m = 0.05;
  double camera_rotation_jitter_deg = 1.0;
  // Movable landmark groups are displaced by uniform x, y offsets within ±this.
  double group_offset_max_m = 0.03;
  // Instances of a class that allows several (uniform in [min, max]).
  int min_instances = 2;
  int max_instances = 4;
  // Classes whose instances may be stacked on the table, and how often, and how much higher
  // a stacked object's centre is than the one below (uniform in the range).
  std::vector<std::string> stackable_classes = {"plate"};
  double stack_probability = 0.5;
  double stack_height_min_m = 0.01;
  double stack_height_max_m = 0.02;
  // Objects keep at least this gap between their footprints on a surface.
  double placement_gap_m = 0.03;
  // The person (occluder): a vertical cylinder standing on the floor.
  double person_radius_m = 0.25;
  double person_height_m = 1.8;
  double person_reach_m = 0.45;       // horizontal distance from body axis to the hands
  double walk_speed_m_s = 1.0;        // walking without objects
  // Carrying: cruise speed uniform in [min, max], at hand height, with acceleration limit.
  double carry_speed_min_m_s = 0.5;
  double carry_speed_max_m_s = 1.5;
  double carry_acceleration_m_s2 = 2.0;
  double hand_height_m = 1.0;
  double carry_curvature_m = 0.3;     // max sideways bulge of the carry path
  double two_object_probability = 0.3;
  // Pauses (uniform in [min, max] seconds).
  double pickup_pause_min_s = 0.8;
  double pickup_pause_max_s = 2.0;
  double place_pause_min_s = 0.5;
  double place_pause_max_s = 1.2;
  double idle_pause_min_s = 0.5;
  double idle_pause_max_s = 5.0;
  // Clicked landmark pixels: normal noise sigma.
  double annotation_click_noise_px = 1.0;
  DetectionModelOptions detection;
  // The synthetic videos of `mvtrack simulate --render-videos` (off by default).
  VideoRenderOptions video;
  // The optional Motive-layout mocap reference of `mvtrack simulate --reference` (off by default).
  MocapReferenceOptions reference;

  template <typename V>
  void VisitFields(V& v) {
    v("preset", preset);
    v("duration_s", duration_s);
    v("num_objects", num_objects);
    v("seed", seed);
    v("camera_position_jitter_m", camera_position_jitter_m);
    v("camera_rotation_jitter_deg", camera_rotation_jitter_deg);
    v("group_offset_max_m", group_offset_max_m);
    v("min_instances", min_instances);
    v("max_instances", max_instances);
    v("stackable_classes", stackable_classes);
    v("stack_probability", stack_probability);
    v("stack_height_min_m", stack_height_min_m);
    v("stack_height_max_m", stack_height_max_m);
    v("placement_gap_m", placement_gap_m);
    v("person_radius_m", person_radius_m);
    v("person_height_m", person_height_m);
    v("person_reach_m", person_reach_m);
    v("walk_speed_m_s", walk_speed_m_s);
    v("carry_speed_min_m_s", carry_speed_min_m_s);
    v("carry_speed_max_m_s", carry_speed_max_m_s);
    v("carry_acceleration_m_s2", carry_acceleration_m_s2);
    v("hand_height_m", hand_height_m);
    v("carry_curvature_m", carry_curvature_m);
    v("two_object_probability", two_object_probability);
    v("pickup_pause_min_s", pickup_pause_min_s);
    v("pickup_pause_max_s", pickup_pause_max_s);
    v("place_pause_min_s", place_pause_min_s);
    v("place_pause_max_s", place_pause_max_s);
    v("idle_pause_min_s", idle_pause_min_s);
    v("idle_pause_max_s", idle_pause_max_s);
    v("annotation_click_noise_px", annotation_click_noise_px);
    v("detection", detection);
    v("video", video);
    v("reference", reference, "simulated Motive reference file (mvtrack compare)");
  }
  void Check() const;
};

// Options with `preset` applied: the config's `simulation:` section is read, the detection
// knobs are set from its preset (or from `preset_override` when non-empty), then the keys
// the section gives explicitly are applied on top. Throws ParseError/OptionError.
SimulationOptions ReadSimulationOptions(const RigConfig& config, const std::string& preset_override = "");

}  // namespace mvtrack
