#pragma once
// Options of the 3D tracker (the rig config's `tracking:` section). Every constant of the
// paper's §4.4–4.5 lives here; `paper_mode` switches to the paper's own configuration
// (position-only random walk, greedy nearest ray, no smoothing, rays without distortion) so
// the improvements of conventions.md §10 can be measured against it on the same detections.
// Durations are in seconds, so one config serves a 4 fps and a 60 fps rig alike.

#include <string>

#include "mvtrack/tracking/tracklet_linking.h"
#include "mvtrack/tracking/tracking_volume.h"

namespace mvtrack {

struct TrackerOptions {
  static constexpr const char* kSection = "tracking";  // rig config section
  // Input filtering.
  double min_confidence = 0.5;
  // Boxes of one tracked class in one camera and frame that overlap more than this (IoU) are
  // one detection, the more confident kept: what a detector's NMS does (ultralytics' default
  // 0.7), for detection files from tools that skip it or merge two detectors' outputs. A
  // duplicate box otherwise goes to a second, uncertain track nearby (a carried plate's track
  // took a resting plate's duplicate box 200 px away on the independent simulator). 1: off.
  double duplicate_box_iou = 0.7;
  double max_outside_fraction = 0.25;
  std::string measured_point = "centre";

  // Measurement model: sigma = hypot(sigma_px, box_sigma_fraction · sqrt(w h)) · (2 − conf)^
  // confidence_exponent (the paper's §4.5 confidence factor on a box-size dependent noise).
  double sigma_px = 0.35;
  double box_sigma_fraction = 0.0;
  double confidence_exponent = 10.0;
  // The paper's model: a low confidence means a noisier box, so its gate widens with its
  // sigma. False: a real detector's low confidence means a doubtful box (a crowd's merged or
  // partial boxes), which counts less in the update but is gated on its geometric noise.
  bool confidence_widens_gate = true;
  // Heavy-tailed (Student-t) update: a detection with a large innovation has its noise
  // inflated by (dof + d²) / (dof + 2). 0 = plain Gaussian update.
  double robust_dof = 4.0;
  // The configured noise is a guess; detectors differ by factors of several. True: it is
  // scaled, per noise level, until the innovations of established tracks are consistent with
  // it (pixel_noise_estimator.h), re-estimated every noise_estimate_samples innovations.
  bool estimate_noise = true;
  int noise_estimate_samples = 400;

  // Motion (IMM of a resting and a constant-velocity model), SI units.
  // Two motion models (IMM: resting and moving) or one constant-velocity model (false):
  // objects that lie still between uses (tableware) need the first; people never stand quite
  // still, and a resting model that wins for a few frames holds a walking person back.
  bool rest_model = true;
  double rest_position_noise_m_per_sqrt_s = 0.002;
  double move_acceleration_noise_m_per_s2 = 3.0;
  // 0: as move_acceleration_noise_m_per_s2. Else the vertical part of it: a walking person's
  // height changes far less than their course, and a height that stays is what tells two
  // people apart where their paths cross (with box_from_floor, the height is each one's own).
  double move_vertical_acceleration_noise_m_per_s2 = 0.0;
  // Model switching rates: the 30 fps per-frame probabilities 0.01 and 0.02 as rates.
  double rest_to_move_rate_per_s = 0.30150;
  double move_to_rest_rate_per_s = 0.60607;
  double initial_position_sigma_m = 0.03;
  double initial_velocity_sigma_m_per_s = 0.3;
  double initial_move_probability = 0.1;

  // Association: chi-square gate on the pixel innovation (2 dof; 13.8 = 99.9 %).
  double gate_chi2 = 13.8;
  // 0: off. Else the per-camera association also compares each box's height with the height
  // its class (size_m z, standing upright on its bottom; with box_from_floor the track's own
  // height) would have at the track, as a log-ratio with this standard deviation: of two
  // people on one camera's ray, the nearer has the taller box. The term is truncated at two
  // sigmas, so a box cut short by an occluder or the image edge counts no worse than a
  // 2-sigma one. For upright objects (people); a flat plate's box height depends on the view,
  // not on its size_m.
  double box_height_log_sigma = 0.0;
  // false: a box's predicted height is its class's size_m height, the same for every track.
  // true (needs box heights and the box centre as the measured point): the box spans from the
  // floor to twice the track's centre height (people standing or walking), so each track's
  // box height is its own, learned with its position; and every whole box's height updates the
  // track (a log-ratio measurement with box_height_log_sigma): a box's height is the depth
  // that one camera's pixel cannot tell, and of two people in file along the cameras' axis the
  // nearer one has the taller box in every frame, not only where association compares them.
  bool box_from_floor = false;
  // box_from_floor where it applies: a track measured at its box's centre has a height of its
  // own; one measured at its bottom (on the floor) has none, and its boxes are compared with
  // its class's height as without it.
  bool BoxFromFloor() const { return box_from_floor && measured_point == "centre"; }
  // 0: off. Else (with box heights and the box centre as the measured point), where a nearer
  // track's box or the image's bottom edge can hide a track's lower part, a box shorter than
  // its class would be there may be one cut at the bottom, with this prior probability: the
  // association also scores its top centre against the track's top (half the class's size_m
  // height above the tracked point), at a cost of 2 ln((1 - p) / p), and the cheaper reading
  // updates the track. A person's partial box (head and shoulders above someone nearer) has
  // its centre far above the body's. Annotated boxes are never cut: 0 for them.
  double cut_box_probability = 0.0;
  // per_camera: each camera's detections matched to the tracks in the image; multi_view:
  // detections first clustered across cameras and matched in 3D (crowds of one class), the
  // rest per camera. Gate on the 3D distance (3 dof; 16.3 = 99.9 %).
  std::string association = "per_camera";
  double multi_view_gate_chi2 = 16.3;

  // Multi-hypothesis association: 1 = one hypothesis (each camera's best assignment decides
  // at once). N > 1: the N most likely joint histories of assignments are kept; each frame
  // every one of them branches, at each camera's association whose second-best assignment
  // costs less than hypothesis_margin more than its best, into that alternative; the most
  // likely history at the end is the result. Lets later frames decide who a box on one line
  // of sight belonged to (crowds). Time grows about N x (1 + branches).
  int hypotheses = 1;
  double hypothesis_margin = 8.0;
  // hypotheses: a history whose live tracks are those of a likelier kept one, each within this
  // squared Mahalanobis distance of it in position and velocity (6 dof, against twice the kept
  // track's covariance), has the same future: it is dropped, and the beam keeps histories that
  // differ. Without it the beam fills with copies of one history that differ in a choice of no
  // consequence, and the history that later frames favour is pruned (CMC2: the chosen
  // history's cost -39699 -> -40242, IDF1 0.67 -> 0.87). 0: only exact copies are dropped.
  double hypothesis_merge_chi2 = 0.1;
  // hypotheses: how likely a camera detects a track in its image, in the open and behind a
  // nearer object of its class (whose predicted box overlaps it across). A hypothesis in which
  // a track is not seen pays for it, one in which a hidden track is not seen much less.
  double detection_probability = 0.9;
  double occluded_detection_probability = 0.5;
  double new_track_cost = 20.0;
  double clutter_per_image = 1.0;
  // hypotheses: two objects of one class cannot stand in one place. A history in which two
  // tracks' centres are closer than exclusion_distance_m on the floor (horizontally) pays
  // exclusion_cost (1 - d / exclusion_distance_m)² per frame (twice the negative log of a
  // soft hard-core prior): two tracks drawn together by the boxes two people share where they
  // overlap in a view make a history unlikely, and the one that keeps them apart wins.
  // 0: off (stacked objects: the TSD preset).
  double exclusion_distance_m = 0.0;
  double exclusion_cost = 20.0;

  // Depth only from geometry that observes it.
  bool hold_depth_with_one_camera = true;
  double max_single_camera_s = 2.0;
  double max_position_sigma_m = 1.5;
  TrackingVolumeOptions volume;
  // Height prior (people on a floor): 0 = off; else each frame every track's height is pulled
  // to its class's (half its size_m height for measured_point centre, the floor for bottom)
  // with this sigma.
  double height_prior_sigma_m = 0.0;

  // Initiation.
  double init_ray_distance_m = 0.04;
  double parallel_angle_rad = 0.39269908169872414;
  int unique_class_min_cameras = 2;
  int multi_class_min_cameras = 3;
  double init_max_reprojection_px = 15.0;
  int init_refine_iterations = 5;
  double new_track_min_distance_m = 0.25;
  double new_track_relaxed_distance_m = 0.04;
  double relax_every_s = 3.3333333333333335;

  // Duplicates.
  double young_track_s = 2.0;
  double merge_distance_m = 0.05;
  double unique_merge_distance_m = 0.3;
  double merge_after_s = 1.0;

  // Track management.
  double max_missed_s = 3.3333333333333335;
  double min_measured_s = 1.0;

  // Joining the tracklets of an object the tracker lost for a while (tracklet_linking.h).
  TrackletLinkOptions link;

  bool smooth = true;
  bool paper_mode = false;
  double paper_position_variance_m2 = 0.1;
  double paper_association_distance_m = 0.1;

  template <typename V>
  void VisitFields(V& v) {
    v("min_confidence", min_confidence, "detections below this confidence are ignored [0..1]");
    v("duplicate_box_iou", duplicate_box_iou, "boxes of one class, camera and frame overlapping more than this (IoU) are one detection, the more confident kept (a detector's NMS; 1: off)");
    v("max_outside_fraction", max_outside_fraction, "a measured point further outside the image than this fraction of its size is rejected");
    v("measured_point", measured_point, "pixel of a box that is tracked: centre, or bottom (its bottom centre, e.g. feet on the floor)");
    v("sigma_px", sigma_px, "box-centre noise of a confident detection, size-independent part [px]");
    v("box_sigma_fraction", box_sigma_fraction, "box-centre noise per box size sqrt(w h), added in quadrature to sigma_px [px/px]");
    v("confidence_exponent", confidence_exponent, "noise grows as (2 - confidence)^this (paper 4.5)");
    v("confidence_widens_gate", confidence_widens_gate, "the association's gate widens with a low confidence's noise too (false: gated on sigma_px and box_sigma_fraction alone)");
    v("robust_dof", robust_dof, "Student-t degrees of freedom of the update: outlying boxes pull less (0: Gaussian)");
    v("estimate_noise", estimate_noise, "scale the noise above, per noise level, until established tracks' innovations fit it (the detector's real noise)");
    v("noise_estimate_samples", noise_estimate_samples, "estimate_noise: innovations per re-estimate of a noise level's scale");
    v("rest_model", rest_model, "two motion models, resting and moving (IMM); false: one constant-velocity model (people)");
    v("rest_position_noise_m_per_sqrt_s", rest_position_noise_m_per_sqrt_s, "random-walk density of a resting object [m/sqrt(s)]");
    v("move_acceleration_noise_m_per_s2", move_acceleration_noise_m_per_s2, "white acceleration of a moving object [m/s^2]");
    v("move_vertical_acceleration_noise_m_per_s2", move_vertical_acceleration_noise_m_per_s2, "0: as move_acceleration_noise_m_per_s2; else its vertical part [m/s^2] (people keep their height)");
    v("rest_to_move_rate_per_s", rest_to_move_rate_per_s, "rate of switching from resting to moving [1/s]");
    v("move_to_rest_rate_per_s", move_to_rest_rate_per_s, "rate of switching from moving to resting [1/s]");
    v("initial_position_sigma_m", initial_position_sigma_m, "position uncertainty of a new track [m]");
    v("initial_velocity_sigma_m_per_s", initial_velocity_sigma_m_per_s, "velocity uncertainty of a new track [m/s]");
    v("initial_move_probability", initial_move_probability, "probability that a new track is moving [0..1]");
    v("gate_chi2", gate_chi2, "chi-square gate on the pixel innovation (2 dof; 13.8 = 99.9 %)");
    v("box_height_log_sigma", box_height_log_sigma, "0: off; else boxes' heights are compared with the height predicted at each track, its class's size_m height or with box_from_floor its own (log-ratio sigma; upright objects such as people)");
    v("box_from_floor", box_from_floor, "false: boxes are compared with their class's height; true: a box spans from the floor to twice the track's centre height (people), and its height also updates the track (needs box_height_log_sigma; measured_point centre only, off for bottom)");
    v("cut_box_probability", cut_box_probability, "0: off; else where a nearer track or the image's bottom edge can hide a track's lower part, a box shorter than its class there may be cut at the bottom with this probability, and is then matched and measured by its top centre (needs box_height_log_sigma and measured_point centre; 0 for annotated boxes)");
    v("association", association, "per_camera (each camera's detections in the image) or multi_view (clustered across cameras, matched in 3D, then per camera)");
    v("multi_view_gate_chi2", multi_view_gate_chi2, "multi_view: chi-square gate on the 3D track-cluster distance (3 dof; 16.3 = 99.9 %)");
    v("hypotheses", hypotheses, "1: each camera's best assignment decides at once; N > 1: the N most likely histories of assignments are kept and the likeliest wins at the end (crowds; costs time: 32 on CMC2 5 x, on WILDTRACK 23 x)");
    v("hypothesis_margin", hypothesis_margin, "hypotheses: a camera's second-best assignment within this cost of its best branches a hypothesis (squared Mahalanobis units)");
    v("hypothesis_merge_chi2", hypothesis_merge_chi2, "hypotheses: a history whose tracks all lie this close (squared Mahalanobis, position and velocity) to a likelier one's is the same and dropped, keeping the beam diverse (0: exact copies only)");
    v("detection_probability", detection_probability, "hypotheses: probability that a camera detects a track in its image (0..1)");
    v("occluded_detection_probability", occluded_detection_probability, "hypotheses: the same for a track behind a nearer one of its class there (0..1)");
    v("new_track_cost", new_track_cost, "hypotheses: what a new track costs a hypothesis (-2 ln of its prior odds; squared Mahalanobis units)");
    v("clutter_per_image", clutter_per_image, "hypotheses: false detections of a class per camera and frame expected, spread over the image");
    v("exclusion_distance_m", exclusion_distance_m, "hypotheses: two tracks of a class closer than this on the floor are improbable (0: off; stacked objects) [m]");
    v("exclusion_cost", exclusion_cost, "hypotheses: what two tracks at one place cost a history per frame, falling as (1 - d / exclusion_distance_m)^2 (squared Mahalanobis units)");
    v("hold_depth_with_one_camera", hold_depth_with_one_camera, "a frame with one camera moves a track only across that camera's ray, never along it");
    v("max_single_camera_s", max_single_camera_s, "a track without two cameras measuring it in one frame for this long ends [s]");
    v("max_position_sigma_m", max_position_sigma_m, "a track whose position sigma (sqrt of the covariance trace) exceeds this ends [m]");
    v("volume", volume, "the part of the world where objects can be");
    v("height_prior_sigma_m", height_prior_sigma_m, "0: off; else tracks' heights are held near their class's (half its height for centre, the floor for bottom) with this sigma [m]");
    v("init_ray_distance_m", init_ray_distance_m, "new objects: rays of two cameras must pass this close [m]");
    v("parallel_angle_rad", parallel_angle_rad, "rays closer in angle than this count as one camera [rad]");
    v("unique_class_min_cameras", unique_class_min_cameras, "cameras needed to start a track of a unique class");
    v("multi_class_min_cameras", multi_class_min_cameras, "cameras needed to start a track of a class with several instances");
    v("init_max_reprojection_px", init_max_reprojection_px, "new objects: largest RMS reprojection error after refinement [px]");
    v("init_refine_iterations", init_refine_iterations, "Gauss-Newton iterations refining a new object's position");
    v("new_track_min_distance_m", new_track_min_distance_m, "no new track this close to a track of its class [m]");
    v("new_track_relaxed_distance_m", new_track_relaxed_distance_m, "... except every relax_every_s, when this distance applies [m]");
    v("relax_every_s", relax_every_s, "period of the relaxed birth distance (stacked objects) [s]");
    v("young_track_s", young_track_s, "a track younger than this near an older one of its class is deleted [s]");
    v("merge_distance_m", merge_distance_m, "tracks of a class with several instances this close are duplicates [m]");
    v("unique_merge_distance_m", unique_merge_distance_m, "tracks of a unique class this close are duplicates [m]");
    v("merge_after_s", merge_after_s, "duplicates of any age that stay close this long are merged into the better-supported one [s]");
    v("max_missed_s", max_missed_s, "a track without any measurement for this long ends [s]");
    v("min_measured_s", min_measured_s, "tracks measured by two or more cameras for less than this in total are dropped [s]");
    v("link", link.enabled, "join a tracklet that ends to one of its class that starts soon after nearby (one object, one id)");
    v("link_max_gap_s", link.max_gap_s, "longest gap between the tracklets joined [s]");
    v("link_max_overlap_s", link.max_overlap_s, "the later tracklet may start this long before the earlier one ends [s]");
    v("link_distance_m", link.distance_m, "largest distance from the earlier tracklet's end to the later one's start at no gap [m]");
    v("link_speed_m_per_s", link.speed_m_per_s, "... growing by this per second of gap [m/s]");
    v("smooth", smooth, "run the RTS smoother over finished tracks");
    v("paper_mode", paper_mode, "the paper's configuration (random walk, greedy nearest ray, no smoothing, no distortion)");
    v("paper_position_variance_m2", paper_position_variance_m2, "paper mode: random-walk variance per frame [m^2]");
    v("paper_association_distance_m", paper_association_distance_m, "paper mode: greedy ray-distance threshold [m]");
  }

  // Throws OptionError for values out of range.
  void Check() const;
};

}  // namespace mvtrack
