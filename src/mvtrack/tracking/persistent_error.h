#pragma once
// What does not average away: each camera's persistent pixel error, estimated from the data,
// and the covariance it gives a written point (`tracking: uncertainty:`).
//
// The filter's covariance holds the detections' noise, which averages away over frames: an
// object resting for a minute in view of six cameras gets a sigma of a fraction of a millimetre.
// Its error does not: a camera's calibrated pose is off by a fraction of a degree, and a
// detector puts a box's centre where the object's shape and the view put it, not on the
// projection of the object's centre. Both stay the same frame after frame, so no number of frames
// lowers them (docs/results.md, "Do the covariances tell the errors?").
//
// The estimator measures them where they show: while an established track rests, each camera's
// measured pixels are averaged (precision-weighted); when the stretch ends, the mean's distance
// from the projection of the track's position is that camera's persistent residual there.
// A residual shows only part of a camera's error, because the point moves towards each
// camera's error (with two cameras about a quarter of it), so the error's variance b² (per pixel
// coordinate, one for the rig's stationary cameras) is found by least squares from what each
// stretch's geometry says its residuals show of it:
//   E|r̄_c|² = Σ_d ‖(I - P)_cd‖²_F (b² + 1 / w_d),
// P the stretch's hat matrix (P_cd = w_d J_c H⁻¹ J_dᵀ, H = Σ_d w_d J_dᵀ J_d, J_c the projection's
// Jacobian, w_d the summed precisions of camera d's pixels), the 1 / w_d term the noise left in a
// mean. Each written point then carries, added to the filter's covariance, the covariance that
// error gives a point measured by its step's cameras (weighted alike):
//   H⁺ (Σ_c b² J_cᵀ J_c) H⁺ = b² H⁺,  H = Σ_c J_cᵀ J_c
// (H⁺ the pseudo-inverse: one camera's error moves a point across its ray only).
//
// Walkers (motion.model constant_velocity: people) never rest: a stretch is stretch_s of an
// established track's innovations, whose mean per camera holds the persistent error the way a
// resting track's residual does (the prediction carries every camera's error, as the point
// does); its noise, 2 s² / n with s² the innovations' own scatter, is what is subtracted.
//
// What this cannot see: an error all cameras share (a box centre above the object's centroid in
// every view moves the point without a residual), and a moving camera, whose pose error is in
// its measurement noise (its pixels are not used, and it adds nothing to a point's floor).

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"

namespace mvtrack {

// `tracking: uncertainty:`.
struct UncertaintyOptions {
  bool persistent_error = true;
  // A stretch this long gives a sample: a shorter one's mean still holds the noise, and an
  // object put down settles for a fraction of a second (its box moves with the hand leaving).
  double stretch_s = 2.0;

  template <typename V>
  void VisitFields(V& v) {
    v("persistent_error", persistent_error, "add to each written covariance what the cameras' persistent pixel error gives the point (what does not average away over frames: a calibrated pose's error, a detector's bias by view), estimated from the residuals of resting tracks (rest_move) or of walkers' stretches (constant_velocity; not random_walk, the paper's); false: the filter's covariance alone, the detections' noise");
    v("stretch_s", stretch_s, "persistent_error: a track resting (rest_move) or followed (constant_velocity) this long in view of two cameras is one sample (a shorter stretch's mean still holds the frame-to-frame noise, and an object put down settles for a fraction of a second) [s]");
  }
  void Check() const;
};

// One track's current stretch: at rest (rest_move), per camera the precision-weighted sum of its
// measured pixels; for a walker (constant_velocity), of its innovations over stretch_s (empty
// between stretches).
struct RestStretch {
  struct PerCamera {
    // Σ w x and Σ w over its samples x (at rest a pixel, w = 1 / sigma² [1/px²]; a walker's an
    // innovation, w = 1), so their mean is weighted_sum_px / weight; a walker's also Σ |x|².
    Eigen::Vector2d weighted_sum_px = Eigen::Vector2d::Zero();
    double weight = 0.0;
    double sum_sq_px2 = 0.0;
    int count = 0;
  };
  std::vector<PerCamera> cameras;
  bool innovations = false;
  int first_frame = -1;
  int last_frame = -1;
  // Where the projections are taken: the track's position the last frame it rested, or its
  // mean over a walker's stretch (position_sum / positions).
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_sum = Eigen::Vector3d::Zero();
  int positions = 0;
};

// What the estimator found, for the report and the floor.
struct PersistentErrorEstimate {
  bool estimated = false;
  double bias_px = 0.0;  // b [px per coordinate], and its 95 % interval (each stretch a cluster)
  double bias_px_low = 0.0, bias_px_high = 0.0;
  int num_stretches = 0;
};

class PersistentErrorEstimator {
 public:
  // Cameras whose bit is in `moving_cameras` (CameraBit) are not sampled.
  PersistentErrorEstimator(const UncertaintyOptions& options, int num_cameras, uint64_t moving_cameras, double fps);

  bool enabled() const { return options_.persistent_error; }

  // A measured pixel of an established track at rest in `frame`.
  void Add(int frame, int camera, const Eigen::Vector2d& pixel, double sigma_px, RestStretch* stretch) const;
  // An innovation (measured less predicted pixel) of an established walker in `frame`. Over a
  // stretch, their mean is the camera's persistent residual plus noise whose variance their own
  // scatter tells (what the configured noise says of a people detector's boxes is a guess, and
  // a guess too large would be subtracted from the residuals).
  void AddInnovation(int frame, int camera, const Eigen::Vector2d& innovation_px, RestStretch* stretch) const;
  // Whether a walker's stretch has lasted stretch_s (it is then ended and the next one begun).
  bool Full(const RestStretch& stretch) const {
    return !stretch.cameras.empty() && stretch.last_frame - stretch.first_frame + 1 >= min_rest_frames_;
  }
  // The stretch is over (the track moves, or ended): a sample, taken at the stretch's
  // position_in_world, when it lasted stretch_s and two or more cameras measured it; cleared either way.
  void EndStretch(std::span<const Camera> cameras, RestStretch* stretch);

  // The least-squares b from the samples so far.
  PersistentErrorEstimate Estimate() const;

  // The covariance [m²] a persistent error of `bias_px` in each camera gives a point at
  // `position_in_world` measured by the cameras `measured_by` (bits; moving ones ignored):
  // b² H⁺ (H⁺ (Σ b² J_cᵀ J_c) H⁺ with one b for all).
  Eigen::Matrix3d FloorCovariance(std::span<const Camera> cameras, double bias_px,
                                  const Eigen::Vector3d& position_in_world, uint64_t measured_by) const;

 private:
  // One stretch: Σ_c |r̄_c|² less the noise's share (T_s), and Σ_cd ‖(I - P)_cd‖²_F (A_s, about
  // its residuals' degrees of freedom).
  struct Sample {
    double target = 0.0;
    double a = 0.0;
  };

  // One sample x of weight w of `camera` into the stretch (begun if empty, as `innovations`).
  void Accumulate(int frame, int camera, const Eigen::Vector2d& x, double w, bool innovations,
                  RestStretch* stretch) const;

  UncertaintyOptions options_;
  int num_cameras_;
  uint64_t moving_cameras_;
  int min_rest_frames_;
  std::vector<Sample> samples_;
};

}  // namespace mvtrack
