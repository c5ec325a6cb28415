#pragma once
// Comparison of mvtrack's trajectories with a reference system (motion capture, another
// mvtrack run): `mvtrack compare`.
//
// Model: the reference's clock reads t_ref = t_trial + time_offset_s, and each body's
// reference point sits at a constant world offset from the tracked object's centre (Motive
// rigid-body markers ~10 cm above it): reference(t_trial + time_offset_s) = object(t_trial)
// + offset_m. Steps:
// 1. Match: each reference body gets the tracklets of one class (given by the name map, else
//    the class whose best tracklet has the smallest median distance to it); a tracklet of
//    that class goes to the body it is nearest to (median distance at the initial time offset
//    within max_match_distance_m). A body may collect several tracklets (fragments).
// 2. Resample: the reference is interpolated linearly at the trial's frame times (never
//    across a dropout longer than max_interpolation_gap_s).
// 3. Time offset: least squares over the search window (a grid 5 × time_offset_step_s apart,
//    a grid at the step around its best point, then a parabola through the best three), one offset for all bodies, with each body's mean
//    residual removed; its σ from the Gauss-Newton information Σ|v − v̄|² (v the reference
//    velocity), inflated for the residuals' lag-1 autocorrelation ρ by sqrt((1+ρ)/(1−ρ)).
// 4. Offset: per body, the mean residual reference − tracker over resting samples (all
//    samples when it never rests), σ per axis from the same autocorrelation correction.
// 5. Statistics per body: RMSE and per-axis bias before and after removing the offset, while
//    resting and while carried (reference speed above carried_speed_m_s), the share of the
//    compared span in which each system has data, the final-position difference, and manual
//    final positions (folding rule) checked against both systems.

#include <iosfwd>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/reference_trajectories.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/util/error.h"

namespace mvtrack {

// Rig config section `compare:`.
struct CompareOptions {
  static constexpr const char* kSection = "compare";
  ReferenceFrameOptions reference;
  double initial_time_offset_s = 0.0;
  double time_offset_search_s = 2.0;
  double time_offset_step_s = 0.01;
  double max_match_distance_m = 0.3;
  double min_match_overlap_s = 1.0;
  double max_interpolation_gap_s = 0.1;
  double carried_speed_m_s = 0.05;
  double speed_window_s = 0.2;
  double measured_tolerance_m = 0.05;

  template <typename V>
  void VisitFields(V& v) {
    v("reference", reference, "how reference coordinates become world coordinates");
    v("initial_time_offset_s", initial_time_offset_s, "centre of the time-offset search, t_ref - t_trial [s]");
    v("time_offset_search_s", time_offset_search_s, "half-width of the time-offset search window [s]");
    v("time_offset_step_s", time_offset_step_s, "fine grid step of the time-offset search (the coarse grid is 5 steps apart) [s]");
    v("max_match_distance_m", max_match_distance_m, "largest median distance at which a tracklet matches a body [m]");
    v("min_match_overlap_s", min_match_overlap_s, "shortest common time for a tracklet to match a body [s]");
    v("max_interpolation_gap_s", max_interpolation_gap_s, "reference samples further apart are a dropout, not interpolated [s]");
    v("carried_speed_m_s", carried_speed_m_s, "reference speed above which an object counts as carried [m/s]");
    v("speed_window_s", speed_window_s, "time span of the central difference for the reference speed [s]");
    v("measured_tolerance_m", measured_tolerance_m, "a manual final position agrees with a system within this distance [m]");
  }
  void Check() const;
};

// What to compare: the name map (reference body → tracked class; empty: automatic) and
// manual final positions (reference body → world position, metres).
struct CompareRequest {
  std::map<std::string, std::string> body_class;
  std::map<std::string, Eigen::Vector3d> measured_final_in_world;
  double fps = 30.0;       // trial frame rate
  int num_frames = 0;      // trial length (0: up to the last tracklet frame)
};

// Mean, RMS and count of a set of residual vectors.
struct ErrorStats {
  int count = 0;
  double rmse_m = 0.0;
  Eigen::Vector3d bias_m = Eigen::Vector3d::Zero();
};

// One trial frame of a matched body (NaN where that system has no data).
struct CompareSample {
  double t_s = 0.0;  // trial time
  Eigen::Vector3d tracker_in_world = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d reference_in_world = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // at t_s + offset, minus the body offset
  bool carried = false;
};

struct BodyComparison {
  std::string body;
  std::string class_name;
  std::vector<int> tracklet_ids;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();        // reference − object centre
  Eigen::Vector3d offset_sigma_m = Eigen::Vector3d::Zero();
  ErrorStats before, after, after_resting, after_carried;
  double span_s = 0.0;                 // compared span (reference's time range in trial time)
  double reference_share = 0.0;        // of the span's frames with reference data
  double tracker_share = 0.0;          // … with a tracker position
  double both_share = 0.0;
  Eigen::Vector3d final_reference_in_world = Eigen::Vector3d::Zero();  // offset removed
  Eigen::Vector3d final_tracker_in_world = Eigen::Vector3d::Zero();
  double final_difference_m = 0.0;
  bool has_measured = false;
  Eigen::Vector3d measured_in_world = Eigen::Vector3d::Zero();
  double measured_vs_reference_m = 0.0;
  double measured_vs_tracker_m = 0.0;
  std::vector<CompareSample> samples;  // every trial frame of the span
};

struct CompareReport {
  std::string reference_source;
  std::string reference_format;
  double reference_rate_hz = 0.0;
  double time_offset_s = 0.0;
  double time_offset_sigma_s = 0.0;
  bool time_offset_at_window_edge = false;  // the optimum is not inside the search window
  int num_time_samples = 0;                 // samples the offset was estimated from
  std::vector<BodyComparison> bodies;
  std::vector<std::string> unmatched_bodies;  // with the reason
  double measured_tolerance_m = 0.05;
  double seconds = 0.0;  // wall time

  std::string ToText() const;
  // One row per body (pandas: pd.read_csv).
  void WriteCsv(std::ostream& out) const;
  // Per body per frame: body,t_s,tracker_x_m,…,reference_x_m,…,error_m,carried (empty cells: no data).
  void WriteSamplesCsv(std::ostream& out) const;
  // The summary and every body's numbers as YAML (yaml.safe_load).
  void WriteYaml(std::ostream& out) const;
};

// Throws DataError when no reference body matches a tracklet, OptionError for a name map or
// measured position naming a body the reference lacks.
CompareReport CompareWithReference(const ReferenceTrajectories& reference, const std::vector<Tracklet>& tracklets,
                                   const CompareRequest& request, const CompareOptions& options);

}  // namespace mvtrack
