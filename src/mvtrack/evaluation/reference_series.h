#pragma once
// Internal to the evaluation module: a reference body as a series that can be interpolated
// at any time, and a tracker trajectory on the trial's frame grid.

#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/reference_trajectories.h"
#include "mvtrack/io/trajectories.h"

namespace mvtrack {

class ReferenceSeries {
 public:
  ReferenceSeries(const ReferenceBody& body, double max_gap_s);
  // Linear interpolation at reference time t_s; false outside the series, in a dropout, or
  // between samples further apart than max_gap_s. O(1) for uniform sampling (Motive).
  bool At(double t_s, Eigen::Vector3d* position) const;
  double front_s() const { return t_.front(); }
  double back_s() const { return t_.back(); }
  const ReferenceBody& body() const { return *body_; }

 private:
  const ReferenceBody* body_;
  const std::vector<double>& t_;
  double max_gap_s_;
  bool uniform_ = false;
  double dt_ = 0.0;
};

// Positions of a set of tracklets on frames [0, num_frames); NaN where none has a point.
// Where tracklets overlap, the point with the smaller covariance trace wins.
std::vector<Eigen::Vector3d> TrackerOnFrames(const std::vector<const Tracklet*>& tracklets, int num_frames);

}  // namespace mvtrack
