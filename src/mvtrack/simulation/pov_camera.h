#pragma once
// A simulated point-of-view camera on the person's head (a rig config camera with `moving:`,
// io/moving_camera.h), with its truth:
// - the head: on the person's body axis, `eye_below_top_m` under the top of the occluding
//   cylinder, bobbing while walking; it turns (with a lag) towards where the hands work — the
//   object being fetched or carried, then the next one — taking `gaze_pitch_share` of the
//   gaze's pitch, plus a slow random sway. Its body frame is Motive's for a body created
//   level: +z forward, +y up, +x left.
// - the true mount: the config's nominal one moved by `mount_error_m` and `mount_error_deg` in
//   random directions, drifting by `drift_m` and `drift_deg` over the trial (the cap's fabric
//   sliding: a steady slide with a slow wobble), written as knots every second.
// - the head as a Motive rigid body at the reference's rate and clock
//   (simulation.reference.rate_hz, time_offset_s), with jitter and dropouts.
// Random streams "pov/<camera>/..." so the stationary cameras' draws do not change.

#include <string>
#include <vector>

#include "mvtrack/camera/rigid3.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/moving_camera.h"
#include "mvtrack/io/reference_trajectories.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/motion.h"
#include "mvtrack/simulation/pov_options.h"
#include "mvtrack/simulation/scene.h"

namespace mvtrack {

struct SimulationOptions;

struct PovTruth {
  std::string camera;
  std::string body;
  std::vector<Rigid3d> world_from_body;  // per video frame, trial clock
  std::vector<Rigid3d> world_from_cam;   // per video frame
  CameraMount mount;                      // the true mount, knots every second (trial clock)
};

// The head's path and the camera's true poses over every frame of `motion`.
PovTruth SimulatePovPath(const CameraConfig& camera, const SimulatedScene& scene, const MotionPlan& motion,
                         const SimulationOptions& options);

// A person's clicks of the rig's landmark points in `pov.clicked_frames` frames of the moving
// camera, one near each of as many evenly spread times (within 2 s, the frame that shows the
// most points), true pixel plus annotation_click_noise_px; points outside the image are null.
// Frames that show fewer than 4 points are not clicked. Stream "annotations/<camera>".
CameraAnnotations SimulatePovClicks(const CameraConfig& camera, const PovTruth& truth, const SimulatedScene& scene,
                                    const SimulationOptions& options, double fps);

// The head as a Motive rigid body named the camera's moving.body, sampled at the reference's
// rate on the mocap clock (t_ref = t_trial + reference.time_offset_s), positions and
// rotations with jitter, NaN in dropouts.
ReferenceBody SimulateHeadBody(const PovTruth& truth, double fps, const SimulationOptions& options);

}  // namespace mvtrack
