#pragma once
// Motion of a simulated trial as in the TSD: objects rest on the counter; a person walks to
// the counter, picks up one or two objects, carries them on a smooth curved path (a cubic
// Bezier from the resting spot up to hand height and down onto the table) at a cruise speed
// of 0.5-1.5 m/s with limited acceleration, puts them down (plates sometimes on another
// plate) and walks back. Objects not yet carried when the trial ends keep resting.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/simulation/scene.h"
#include "mvtrack/simulation/simulation_options.h"

namespace mvtrack {

// Distance along a path over time: accelerate at `accel_m_s2`, cruise at `cruise_speed_m_s`,
// decelerate to rest (a triangular profile when the path is too short to reach cruise).
struct SpeedProfile {
  double length_m = 0.0;
  double cruise_speed_m_s = 0.0;  // peak speed actually reached
  double accel_m_s2 = 1.0;
  double accel_time_s = 0.0;
  double duration_s = 0.0;

  static SpeedProfile Make(double length_m, double cruise_speed_m_s, double accel_m_s2);
  double Distance(double t_s) const;
  double Speed(double t_s) const;
};

// A cubic Bezier curve with an arc-length table, so positions can be taken at a distance.
class BezierPath {
 public:
  BezierPath() = default;
  explicit BezierPath(const std::array<Eigen::Vector3d, 4>& control_points);
  double length_m() const { return cumulative_m_.empty() ? 0.0 : cumulative_m_.back(); }
  Eigen::Vector3d At(double u) const;  // curve parameter u in [0, 1]
  Eigen::Vector3d AtDistance(double s_m) const;
  const std::array<Eigen::Vector3d, 4>& control_points() const { return p_; }

 private:
  std::array<Eigen::Vector3d, 4> p_{};
  std::vector<double> cumulative_m_;  // arc length at u = i / (size-1)
};

// One object carried from the counter to the table.
struct Carry {
  int object_index = 0;   // into SimulatedScene::objects
  bool leads = true;      // the person's body follows this object (the first of a pair)
  double start_s = 0.0;   // lift-off time
  SpeedProfile profile;
  BezierPath path;
  Eigen::Vector2d stand_start_xy = Eigen::Vector2d::Zero();  // person at pick-up
  Eigen::Vector2d stand_end_xy = Eigen::Vector2d::Zero();    // person at put-down
  bool stacked = false;   // put onto another object of its class
  double end_s() const { return start_s + profile.duration_s; }
};

struct MotionPlan {
  int num_frames = 0;
  int num_objects = 0;
  double fps = 30.0;
  std::vector<Carry> carries;                    // in time order
  std::vector<Eigen::Vector3d> object_positions; // [frame * num_objects + object], box centres
  std::vector<Eigen::Vector2d> person_xy;        // per frame, body axis on the floor

  const Eigen::Vector3d& ObjectPosition(int frame, int object) const {
    return object_positions[static_cast<size_t>(frame) * static_cast<size_t>(num_objects) + static_cast<size_t>(object)];
  }
};

// Plans the trips of one trial (seeded stream "motion") and samples positions at every frame.
MotionPlan PlanMotion(const SimulatedScene& scene, const SimulationOptions& options, int num_frames, double fps);

}  // namespace mvtrack
