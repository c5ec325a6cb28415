#pragma once
// What the detections say of a resting gap (tracklet_linking.h, `linking.fill_gaps_at_rest`):
// in which of its frames a camera saw the object at its place.
//
// A gap frame is a sighting where some camera has a box of the object's class within the
// association's gate of the place's projection (the box noise as the tracker estimated it, and
// the cameras' persistent error: a box that would have updated a track resting there), and at
// most `max_missing` other working cameras (those with any box in the frame) that have the place
// in view miss it: the deleter's rule for a resting track that one camera measures
// (ending.max_cameras_missing_at_rest). A person hides a resting object from one side at a
// time; an object that several cameras miss at once has gone, and a detector's ghost, false
// boxes at one image place of one camera, is missed by every other camera looking there.

#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/detection_source.h"
#include "mvtrack/tracking/measurement_model.h"
#include "mvtrack/tracking/tracklet_linking.h"

namespace mvtrack {

struct GapSightingRule {
  double gate_chi2 = 13.8;     // association.gate_chi2 (2 dof)
  double persistent_px = 0.0;  // the cameras' persistent pixel error (tracking.uncertainty; 0: none)
  int max_missing = 1;         // ending.max_cameras_missing_at_rest (-1: any number)
};

// The evidence for LinkTracklets: reads the gaps' frames from `source` again, the boxes' noise
// scaled as `measurement` estimated it; `cameras` is the list the source poses moving cameras in.
// The references must outlive the returned function.
GapEvidence DetectionGapEvidence(const DetectionSource& source, std::vector<Camera>* cameras,
                                 const MeasurementModel& measurement, const SceneConfig& scene,
                                 const GapSightingRule& rule);

}  // namespace mvtrack
