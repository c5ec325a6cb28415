#pragma once
// The picture a user checks a calibration with, per camera: the annotated points (green
// circles), their reprojections (red crosses, joined to the click), and the landmark outlines
// projected with the solved pose and group offsets (yellow, sampled densely so distortion shows),
// on the camera's median background or on a blank canvas.

#include <string>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/image/image.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

// `background` may be null or empty (blank canvas of the camera's image size); a background of
// another size is resized. `annotations` (may be null) supplies the clicks of a camera that was
// left out. Precondition: `camera` is one of scene.cameras.
ImageBgr8 DrawCalibrationImage(const SceneConfig& scene, const CalibrationResult& result, const std::string& camera,
                               const CameraAnnotations* annotations, const ImageBgr8* background);

}  // namespace mvtrack
