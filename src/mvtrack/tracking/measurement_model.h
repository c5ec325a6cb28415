#pragma once
// The measurement model component: what a detection measures of a track and how well. It
// owns every piece of box logic: which pixel of a box is tracked (centre, bottom or top), its
// noise from the box's size and the detector's confidence (and, estimated from the data, the
// detector's real noise), the box height a track predicts in a camera (its class's, or with
// box_from_floor its own from the floor to twice its centre), the reading of a box cut at the
// bottom by a nearer object, the EKF update with a box (robust, with its height), and what
// gives a track its depth when one camera sees it (single_camera_depth).

#include <span>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/imm_filter.h"
#include "mvtrack/tracking/pixel_noise_estimator.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/tracking/track.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

// The pixel of a box that is tracked: its centre; its bottom centre (feet on the floor); its
// top centre (a head seen from above).
enum class MeasuredPoint { kCentre, kBottom, kTop };
inline constexpr EnumName<MeasuredPoint> kMeasuredPointNames[] = {
    {MeasuredPoint::kCentre, "centre"}, {MeasuredPoint::kBottom, "bottom"}, {MeasuredPoint::kTop, "top"}};
constexpr std::span<const EnumName<MeasuredPoint>> EnumNames(MeasuredPoint) { return kMeasuredPointNames; }

// What fixes a track's depth along a camera's ray in a frame only one camera measures it:
//   hold          nothing: the update moves the track only across that camera's ray (tableware);
//   height_prior  the track's height, held near its class's usual height every frame, where the
//                 ray meets it (people on a floor);
//   free          the update as it comes, depth and all (the paper's).
enum class SingleCameraDepth { kHold, kHeightPrior, kFree };
inline constexpr EnumName<SingleCameraDepth> kSingleCameraDepthNames[] = {{SingleCameraDepth::kHold, "hold"},
                                                                          {SingleCameraDepth::kHeightPrior, "height_prior"},
                                                                          {SingleCameraDepth::kFree, "free"}};
constexpr std::span<const EnumName<SingleCameraDepth>> EnumNames(SingleCameraDepth) { return kSingleCameraDepthNames; }

// `tracking: measurement:`.
struct MeasurementOptions {
  MeasuredPoint point = MeasuredPoint::kCentre;
  // false: rays and projections ignore the cameras' lens distortion (what the paper's code did).
  bool lens_distortion = true;
  // Noise: sigma = hypot(sigma_px, box_sigma_fraction · sqrt(w h)) · (2 − conf)^confidence_exponent
  // (the paper's §4.5 confidence factor on a box-size dependent noise). A YOLO box centre on
  // tableware at 720p scatters by about a third of a pixel.
  double sigma_px = 0.35;
  double box_sigma_fraction = 0.0;
  double confidence_exponent = 10.0;
  // The paper's model: a low confidence means a noisier box, so its gate widens with its
  // sigma. False: a real detector's low confidence means a doubtful box (a crowd's merged or
  // partial boxes), which counts less in the update but is gated on its geometric noise.
  bool confidence_widens_gate = true;
  // Heavy-tailed (Student-t) update: a detection with a large innovation has its noise
  // inflated by (dof + d²) / (dof + 2); 4 dof gives a box 4 sigmas off a tenth of the weight
  // of a Gaussian update. 0 = plain Gaussian update.
  double robust_dof = 4.0;
  // The configured noise is a guess; detectors differ by factors of several. True: it is
  // scaled, per noise level, until the innovations of established tracks are consistent with
  // it (pixel_noise_estimator.h), re-estimated every noise_estimate_samples innovations.
  bool estimate_noise = true;
  int noise_estimate_samples = 400;
  // 0: off. Else each box's height is compared with the height predicted at the track, as a
  // log-ratio with this standard deviation: of two people on one camera's ray, the nearer has
  // the taller box. Truncated at two sigmas, so a box cut short by an occluder or the image
  // edge counts no worse than a 2-sigma one. For upright objects (people); a flat plate's box
  // height depends on the view, not on its size_m.
  double box_height_log_sigma = 0.0;
  // false: a box's predicted height is its class's size_m height. true (box heights, point
  // centre): the box spans from the floor to twice the track's centre height (people standing
  // or walking), so each track's box height is its own, and every whole box's height updates
  // the track: a box's height is the depth that one camera's pixel cannot tell.
  bool box_from_floor = false;
  // 0: off. Else (box heights, point centre), where a nearer track's box or the image's bottom
  // edge can hide a track's lower part, a box shorter than its class would be there may be one
  // cut at the bottom, with this prior probability: it is then scored and measured by its top
  // centre against the track's top, at a cost of 2 ln((1 - p) / p). Annotated boxes are never
  // cut: 0 for them.
  double cut_box_probability = 0.0;
  SingleCameraDepth single_camera_depth = SingleCameraDepth::kHold;
  // height_prior: each frame every track's height is pulled to its class's (half its size_m
  // height for the centre, the floor for the bottom, its height for the top) with this sigma.
  double height_prior_sigma_m = 0.1;

  // box_from_floor where it applies: a track of the box centre has a height of its own; one of
  // its bottom or top has none, and its boxes are compared with its class's height.
  bool BoxFromFloor() const { return box_from_floor && point == MeasuredPoint::kCentre; }

  template <typename V>
  void VisitFields(V& v) {
    v("point", point, "pixel of a box that is tracked: centre, bottom (its bottom centre: feet on the floor) or top");
    v("lens_distortion", lens_distortion, "use the cameras' lens distortion (false: the paper's undistorted rays)");
    v("sigma_px", sigma_px, "box-centre noise of a confident detection, size-independent part [px]");
    v("box_sigma_fraction", box_sigma_fraction, "box-centre noise per box size sqrt(w h), added in quadrature to sigma_px [px/px]");
    v("confidence_exponent", confidence_exponent, "noise grows as (2 - confidence)^this (paper 4.5)");
    v("confidence_widens_gate", confidence_widens_gate, "the association's gate widens with a low confidence's noise too (false: gated on sigma_px and box_sigma_fraction alone)");
    v("robust_dof", robust_dof, "Student-t degrees of freedom of the update: outlying boxes pull less (0: Gaussian)");
    v("estimate_noise", estimate_noise, "scale the noise above, per noise level, until established tracks' innovations fit it (the detector's real noise)");
    v("noise_estimate_samples", noise_estimate_samples, "estimate_noise: innovations per re-estimate of a noise level's scale");
    v("box_height_log_sigma", box_height_log_sigma, "0: off; else boxes' heights are compared with the height predicted at each track, its class's size_m height or with box_from_floor its own (log-ratio sigma; upright objects such as people)");
    v("box_from_floor", box_from_floor, "false: boxes are compared with their class's height; true: a box spans from the floor to twice the track's centre height (people), and its height also updates the track (needs box_height_log_sigma; point centre only)");
    v("cut_box_probability", cut_box_probability, "0: off; else where a nearer track or the image's bottom edge can hide a track's lower part, a box shorter than its class there may be cut at the bottom with this probability, and is then matched and measured by its top centre (needs box_height_log_sigma and point centre; 0 for annotated boxes)");
    v("single_camera_depth", single_camera_depth, "what fixes the depth where one camera measures a track: hold (nothing: it moves only across the ray), height_prior (its class's height, every frame: people on a floor) or free (the paper's)");
    v("height_prior_sigma_m", height_prior_sigma_m, "single_camera_depth height_prior: how tightly a track's height is held at its class's (half its height for centre, the floor for bottom) [m]");
  }
  // Throws OptionError for values out of range or combinations that cannot act.
  void Check() const;
};

// The cameras as the measurement model sees them: as calibrated, or without their lens
// distortion (lens_distortion false: what the paper's code used for rays and the EKF).
std::vector<Camera> ModelledCameras(const MeasurementOptions& options, const std::vector<Camera>& cameras);

// A track as one camera sees it: its position linearised in that camera (LinearisePixel), or
// not visible there. The tracker keeps these for the update of the matched tracks.
struct LinearisedTrack {
  bool visible = false;
  PixelInnovation pixel;
  double predicted_height_px = 0.0;  // its box height there (0: no height term)
  // Its top linearised in the camera, for a box cut at the bottom; `top.linearised_at` is the
  // tracked point, so the update applies to it.
  bool top_visible = false;
  PixelInnovation top;
};

// The box-height term's truncation, two sigmas squared: a box cut by an occluder or the
// image's edge costs no more, and with box_from_floor does not update its track's height.
inline constexpr double kBoxHeightTruncationD2 = 4.0;

// What a box's extent adds to the pixel cost (hypothesiser.h).
struct BoxTerms {
  double height_log_sigma = 0.0;  // > 0: box heights compared with the predicted ones
  double cut_box_cost = -1.0;     // >= 0: a shorter box may be cut at the bottom, at this cost
};

// The cost of reading a box as cut at the bottom, for a prior probability p of such boxes:
// 2 ln((1 - p) / p), in the units of a squared Mahalanobis distance; -1 (off) for p = 0.
double CutBoxCost(double probability);

// The height in `camera`'s image of an upright object `height_m` tall whose measured point is
// `point_in_world` (its centre, bottom or top): the distance between the projections of its
// bottom and top; 0 when height_m is not positive or either end is not in front of the camera.
double PredictedBoxHeightPx(const Camera& camera, const Eigen::Vector3d& point_in_world, double height_m,
                            MeasuredPoint point);

// Whether track `a`'s lower part may be hidden in `camera`: its predicted box reaches the
// image's bottom edge, or a nearer visible track's predicted box overlaps it across (widths:
// predicted_height_px x width_over_height). `depth_m` per track.
bool MayBeCutAtTheBottom(const Camera& camera, double width_over_height, const std::vector<double>& depth_m,
                         const std::vector<LinearisedTrack>& tracks, size_t a);

// Keeps `top_visible` only where the camera can see the track's box cut at the bottom
// (MayBeCutAtTheBottom): without an occluder a short box is a short view, not a cut one.
void KeepCutReadingsWhereOccluded(const Camera& camera, double width_over_height, const std::vector<double>& depth_m,
                                  std::vector<LinearisedTrack>* tracks);

class MeasurementModel {
 public:
  // `classes` are the tracked classes (SceneConfig::TrackedClasses()).
  MeasurementModel(const MeasurementOptions& options, std::vector<ClassConfig> classes);

  const MeasurementOptions& options() const { return options_; }
  int num_classes() const { return static_cast<int>(classes_.size()); }

  // The observation of detection `d` of tracked class `class_index` in camera `camera`: its
  // measured pixel, noise (sigma_px, gate_sigma_px), box height and top.
  PixelObservation Observe(const Detection& d, int camera, int class_index) const;
  // The measured pixel's y of a box (its centre, bottom or top).
  double MeasuredY(const Detection& d) const;

  // Scales the observations' sigma_px (and gate sigma) by the estimated noise of their level
  // (estimate_noise; a no-op otherwise).
  void ScaleNoise(std::vector<PixelObservation>* observations) const;

  // Whether boxes of this class are read as possibly cut at the bottom, and the terms a box's
  // extent adds to a pair's cost.
  bool CutBoxes(int class_index) const;
  BoxTerms box_terms() const { return box_; }
  // The box height [px] a track at `position` of this class predicts in `camera` (0: none).
  double PredictedHeightPx(const Camera& camera, int class_index, const Eigen::Vector3d& position) const;
  // A track at `position` as `camera` sees it: its pixel, predicted box height (with box
  // heights) and, with `cut_boxes`, its top (KeepCutReadingsWhereOccluded then narrows those).
  void Linearise(const Camera& camera, int class_index, const Gaussian3& position, bool cut_boxes,
                 LinearisedTrack* track) const;
  // The class's width over height (the cut-box occlusion test).
  double WidthOverHeight(int class_index) const;

  // Updates `state` with `o` linearised as `linearised`: the robust pixel update and, for a
  // whole box (not one read as cut) of a box_from_floor track that the image does not clip,
  // its height. `established`: the track's innovations may feed the noise estimate. Returns
  // whether the box's height updated the track.
  bool Update(const Camera& camera, const PixelInnovation& linearised, const PixelObservation& o, bool whole_box,
              bool established, ImmState* state);

  // After a frame's updates: what single_camera_depth says fixes the depth of `track`
  // (`cameras` are the tracker's).
  void ApplyDepthModel(const std::vector<Camera>& cameras, Track* track) const;

  PixelNoiseEstimator::Summary NoiseSummary() const { return noise_.Summarise(); }

 private:
  void HoldDepth(const std::vector<Camera>& cameras, Track* t) const;

  MeasurementOptions options_;
  std::vector<ClassConfig> classes_;
  BoxTerms box_;
  bool box_from_floor_;
  std::vector<double> prior_height_m_;  // per class: the tracked point's usual height
  PixelNoiseEstimator noise_;
};

}  // namespace mvtrack
