#pragma once
// Test helper: small hand-made truth and track sets for the evaluation tests.

#include <functional>
#include <string>
#include <vector>

#include "mvtrack/evaluation/evaluate.h"

namespace mvtrack::test {

using PositionAt = std::function<Eigen::Vector3d(int frame)>;

inline Eigen::Vector3d At(double x, double y = 0.0, double z = 0.0) { return Eigen::Vector3d(x, y, z); }

// Adds object `id` of `class_name` to `truth` for frames [first, last].
inline void AddTruth(std::vector<GroundTruthRow>& truth, int id, const std::string& class_name, int first,
                     int last, const PositionAt& position) {
  for (int f = first; f <= last; ++f) truth.push_back({f, id, class_name, position(f), 2, ""});
}

// Adds points to tracklet `id` (created on first use) for frames [first, last].
inline void AddTrack(std::vector<Tracklet>& tracks, int id, const std::string& class_name, int first, int last,
                     const PositionAt& position) {
  Tracklet* t = nullptr;
  for (Tracklet& existing : tracks)
    if (existing.id == id) t = &existing;
  if (t == nullptr) {
    tracks.push_back({id, class_name, {}});
    t = &tracks.back();
  }
  for (int f = first; f <= last; ++f) t->points.push_back({f, position(f), Eigen::Matrix3d::Identity() * 1e-4, 2});
}

inline PositionAt Fixed(const Eigen::Vector3d& p) {
  return [p](int) { return p; };
}

inline std::string SameClass(const std::string& name) { return name; }

inline EvaluationReport Evaluate(const std::vector<GroundTruthRow>& truth, const std::vector<Tracklet>& tracks,
                                 bool per_class = false) {
  EvaluationOptions options;
  options.per_class = per_class;
  return EvaluateTrajectories(truth, tracks, SameClass, 30.0, options);
}

}  // namespace mvtrack::test
