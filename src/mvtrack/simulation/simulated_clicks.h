#pragma once
// A person's clicks of the rig's landmark points in one camera's picture, for the simulated
// image annotations of stationary cameras (SimulateAnnotations) and of a moving camera's frames
// (SimulatePovClicks).

#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/random.h"

namespace mvtrack {

// Appends one point per landmark point of `landmarks_in_world` (their order) to `out`, with
// `frame`: its pixel in `camera` plus normal noise of `noise_px`, clamped into the image (a
// person clicks inside it, whatever the noise); null where the point is behind the camera,
// beyond the fold radius or outside the image. Two draws of `rng` per point, shown or not.
void AppendSimulatedClicks(const Camera& camera, const std::vector<LandmarkGroup>& landmarks_in_world, double noise_px,
                           int frame, Rng* rng, CameraAnnotations* out);

}  // namespace mvtrack
