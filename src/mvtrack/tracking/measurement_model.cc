#include "mvtrack/tracking/measurement_model.h"

#include <algorithm>
#include <cmath>

#include "mvtrack/util/error.h"

namespace mvtrack {

void MeasurementOptions::Check() const {
  MVTRACK_CHECK_OPTION(sigma_px > 0.0, "tracking.measurement.sigma_px must be > 0, got {}", sigma_px);
  MVTRACK_CHECK_OPTION(box_sigma_fraction >= 0.0, "tracking.measurement.box_sigma_fraction must be >= 0, got {}",
                       box_sigma_fraction);
  MVTRACK_CHECK_OPTION(confidence_exponent >= 0.0, "tracking.measurement.confidence_exponent must be >= 0, got {}",
                       confidence_exponent);
  MVTRACK_CHECK_OPTION(robust_dof >= 0.0, "tracking.measurement.robust_dof must be >= 0 (0: Gaussian), got {}",
                       robust_dof);
  MVTRACK_CHECK_OPTION(noise_estimate_samples >= 20, "tracking.measurement.noise_estimate_samples must be >= 20, got {}",
                       noise_estimate_samples);
  MVTRACK_CHECK_OPTION(box_height_log_sigma >= 0.0,
                       "tracking.measurement.box_height_log_sigma must be >= 0 (0: off), got {}", box_height_log_sigma);
  MVTRACK_CHECK_OPTION(cut_box_probability >= 0.0 && cut_box_probability < 1.0,
                       "tracking.measurement.cut_box_probability must be in [0, 1) (0: off), got {}",
                       cut_box_probability);
  // A box is read as cut by comparing its height with the predicted one.
  MVTRACK_CHECK_OPTION(cut_box_probability == 0.0 || box_height_log_sigma > 0.0,
                       "tracking.measurement.cut_box_probability {} needs tracking.measurement.box_height_log_sigma > 0 "
                       "(0: off)",
                       cut_box_probability);
  MVTRACK_CHECK_OPTION(!BoxFromFloor() || box_height_log_sigma > 0.0,
                       "tracking.measurement.box_from_floor (true in the people preset) needs box_height_log_sigma > 0: "
                       "set box_from_floor: false to track without box heights");
  MVTRACK_CHECK_OPTION(height_prior_sigma_m > 0.0 && std::isfinite(height_prior_sigma_m),
                       "tracking.measurement.height_prior_sigma_m must be > 0, got {}", height_prior_sigma_m);
}

std::vector<Camera> ModelledCameras(const MeasurementOptions& options, const std::vector<Camera>& cameras) {
  if (options.lens_distortion) return cameras;
  std::vector<Camera> out;
  out.reserve(cameras.size());
  for (const Camera& c : cameras) {
    Intrinsics intr = c.intrinsics();
    intr.k1 = intr.k2 = intr.k3 = intr.p1 = intr.p2 = 0.0;
    out.emplace_back(c.name(), intr, c.world_from_cam());
  }
  return out;
}

double CutBoxCost(double probability) {
  if (!(probability > 0.0 && probability < 1.0)) return -1.0;
  return 2.0 * std::log((1.0 - probability) / probability);
}

double PredictedBoxHeightPx(const Camera& camera, const Eigen::Vector3d& point_in_world, double height_m,
                            MeasuredPoint point) {
  if (!(height_m > 0.0)) return 0.0;
  Eigen::Vector3d bottom = point_in_world;
  if (point == MeasuredPoint::kCentre) bottom.z() -= 0.5 * height_m;
  if (point == MeasuredPoint::kTop) bottom.z() -= height_m;
  const auto bottom_px = camera.ProjectWorld(bottom);
  const auto top_px = camera.ProjectWorld(bottom + Eigen::Vector3d(0.0, 0.0, height_m));
  return bottom_px && top_px ? (*top_px - *bottom_px).norm() : 0.0;
}

bool MayBeCutAtTheBottom(const Camera& camera, double width_over_height, const std::vector<double>& depth_m,
                         const std::vector<LinearisedTrack>& tracks, size_t a) {
  const double image_bottom_px = camera.intrinsics().height_px - kImageBorderPx;
  if (tracks[a].pixel.predicted_px.y() + 0.5 * tracks[a].predicted_height_px >= image_bottom_px) return true;
  for (size_t b = 0; b < tracks.size(); ++b) {
    if (b == a || !tracks[b].visible || !(depth_m[b] < depth_m[a])) continue;
    const double half_widths = 0.5 * width_over_height * (tracks[a].predicted_height_px + tracks[b].predicted_height_px);
    if (std::abs(tracks[a].pixel.predicted_px.x() - tracks[b].pixel.predicted_px.x()) < half_widths) return true;
  }
  return false;
}

void KeepCutReadingsWhereOccluded(const Camera& camera, double width_over_height, const std::vector<double>& depth_m,
                                  std::vector<LinearisedTrack>* tracks) {
  // Occluders are judged by `visible` alone, so clearing top_visible on the way is safe.
  for (size_t a = 0; a < tracks->size(); ++a)
    if ((*tracks)[a].top_visible)
      (*tracks)[a].top_visible = MayBeCutAtTheBottom(camera, width_over_height, depth_m, *tracks, a);
}

MeasurementModel::MeasurementModel(const MeasurementOptions& options, std::vector<ClassConfig> classes)
    : options_(options), classes_(std::move(classes)),
      box_{options.box_height_log_sigma, CutBoxCost(options.cut_box_probability)},
      box_from_floor_(options.BoxFromFloor()), noise_(options.noise_estimate_samples) {
  for (const ClassConfig& c : classes_) {
    const double height_m = c.size_m.z();
    prior_height_m_.push_back(options.point == MeasuredPoint::kBottom ? 0.0
                              : options.point == MeasuredPoint::kTop  ? height_m
                                                                      : 0.5 * height_m);
  }
}

double MeasurementModel::MeasuredY(const Detection& d) const {
  switch (options_.point) {
    case MeasuredPoint::kBottom: return d.y_centre_px + 0.5 * d.height_px;
    case MeasuredPoint::kTop: return d.y_centre_px - 0.5 * d.height_px;
    case MeasuredPoint::kCentre: break;
  }
  return d.y_centre_px;
}

PixelObservation MeasurementModel::Observe(const Detection& d, int camera, int class_index) const {
  PixelObservation o;
  o.camera = camera;
  o.class_index = class_index;
  o.pixel = Eigen::Vector2d(d.x_centre_px, MeasuredY(d));
  const double box_px = std::sqrt(std::max(0.0, d.width_px) * std::max(0.0, d.height_px));
  const double geometric_sigma_px = std::hypot(options_.sigma_px, options_.box_sigma_fraction * box_px);
  o.sigma_px = MeasurementSigmaPx(geometric_sigma_px, std::clamp(d.confidence, 0.0, 1.0), options_.confidence_exponent);
  o.box_height_px = std::max(0.0, d.height_px);
  if (options_.point != MeasuredPoint::kBottom) {
    o.top_px = Eigen::Vector2d(d.x_centre_px, d.y_centre_px - 0.5 * o.box_height_px);
    o.top_known = o.top_px.y() > kImageBorderPx;
  }
  o.gate_sigma_px = options_.confidence_widens_gate ? o.sigma_px : geometric_sigma_px;
  return o;
}

void MeasurementModel::ScaleNoise(std::vector<PixelObservation>* observations) const {
  if (!options_.estimate_noise) return;
  for (PixelObservation& o : *observations) {
    o.noise_level = PixelNoiseEstimator::Level(o.sigma_px);
    if (o.gate_sigma_px > 0.0) o.gate_sigma_px *= noise_.Scale(PixelNoiseEstimator::Level(o.gate_sigma_px));
    o.sigma_px *= noise_.Scale(o.noise_level);
  }
}

bool MeasurementModel::CutBoxes(int class_index) const {
  return box_.cut_box_cost >= 0.0 && box_.height_log_sigma > 0.0 && options_.point == MeasuredPoint::kCentre &&
         classes_[class_index].size_m.z() > 0.0;
}

double MeasurementModel::WidthOverHeight(int class_index) const {
  const Eigen::Vector3d& size = classes_[class_index].size_m;
  return size.x() / size.z();
}

double MeasurementModel::PredictedHeightPx(const Camera& camera, int class_index,
                                           const Eigen::Vector3d& position) const {
  if (!box_from_floor_) return PredictedBoxHeightPx(camera, position, classes_[class_index].size_m.z(), options_.point);
  const auto floor_box = PredictFloorBoxHeight(camera, position);
  return floor_box ? std::exp(floor_box->log_height_px) : 0.0;
}

void MeasurementModel::Linearise(const Camera& camera, int class_index, const Gaussian3& position, bool cut_boxes,
                                 LinearisedTrack* lin) const {
  lin->visible = LinearisePixel(camera, position, &lin->pixel);
  lin->predicted_height_px =
      box_.height_log_sigma > 0.0 && lin->visible ? PredictedHeightPx(camera, class_index, position.mean) : 0.0;
  lin->top_visible = false;
  if (!cut_boxes || !lin->visible) return;
  // The box's top: half the box above the tracked centre (with box_from_floor, the track's
  // own height; else its class's).
  const double height_m = box_from_floor_ ? std::max(0.0, 2.0 * position.mean.z()) : classes_[class_index].size_m.z();
  Gaussian3 top = position;
  top.mean.z() += 0.5 * height_m;
  lin->top_visible = LinearisePixel(camera, top, &lin->top);
  // The top moves with the tracked point: the update's first-order term is taken there.
  lin->top.linearised_at = position.mean;
  if (box_from_floor_) {
    // ... twice as fast in height, the top being at twice the centre's.
    lin->top.jacobian.col(2) *= 2.0;
    lin->top.hph = lin->top.jacobian * position.cov * lin->top.jacobian.transpose();
  }
}

bool MeasurementModel::Update(const Camera& camera, const PixelInnovation& linearised, const PixelObservation& o,
                              bool whole_box, bool established, ImmState* state) {
  double d2 = 0.0, log_det = 0.0;
  PixelMahalanobis(linearised, o.pixel, o.sigma_px, &d2, &log_det);
  // Established tracks only: a young track's own error is not the detector's noise.
  if (options_.estimate_noise && established) {
    const double noise_var = o.sigma_px * o.sigma_px;
    noise_.Add(o.noise_level, d2, noise_var / (noise_var + 0.5 * linearised.hph.trace()));
  }
  ImmPixelUpdate(linearised, o.pixel, RobustSigmaPx(o.sigma_px, d2, options_.robust_dof), state);
  // A box whose top or bottom the image's edge clips has lost its height.
  return box_from_floor_ && whole_box && o.top_known &&
         o.pixel.y() + 0.5 * o.box_height_px < camera.intrinsics().height_px - kImageBorderPx &&
         ImmFloorBoxHeightUpdate(camera, o.box_height_px, options_.box_height_log_sigma, kBoxHeightTruncationD2, state);
}

// One camera cannot observe depth along its ray: the update's change of each model's
// position and velocity along the ray through the track (from that camera's centre) is
// undone, so a track seen by one camera holds its depth instead of sliding along the ray.
void MeasurementModel::HoldDepth(const std::vector<Camera>& cameras, Track* t) const {
  const Eigen::Vector3d centre = cameras[t->first_update_camera].centre_in_world();
  const Eigen::Vector3d p = t->state.CombinedPosition().mean;
  const Eigen::Vector3d ray = (p - centre).normalized();
  if (!ray.allFinite()) return;
  for (int j = 0; j < t->state.num_models; ++j) {
    Vector6d& mean = t->state.models[j].mean;
    const Vector6d delta = mean - t->mean_before_update[j];
    mean.head<3>() -= ray * ray.dot(delta.head<3>());
    mean.tail<3>() -= ray * ray.dot(delta.tail<3>());
  }
}

void MeasurementModel::ApplyDepthModel(const std::vector<Camera>& cameras, Track* t) const {
  switch (options_.single_camera_depth) {
    case SingleCameraDepth::kHold:
      if (t->steps.back().num_cameras == 1) HoldDepth(cameras, t);
      return;
    case SingleCameraDepth::kHeightPrior:
      // The prior observes the height every frame, so with one camera the ray's meeting with
      // that height is the depth: holding the depth as well would undo what it fixes.
      ImmHeightUpdate(prior_height_m_[t->class_index], options_.height_prior_sigma_m, &t->state);
      return;
    case SingleCameraDepth::kFree: return;
  }
}

}  // namespace mvtrack
