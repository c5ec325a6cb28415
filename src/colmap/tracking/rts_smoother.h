#pragma once
// Offline smoothing (SPEC §5): a backward Rauch–Tung–Striebel pass over a finished track.
// For the IMM each forward step records the prediction of the model most probable after
// that frame's measurements (imm_filter.h: MakePredictionRecord); the pass smooths through
// that model, starting from the combined estimate of the last step.

#include <vector>

#include "colmap/tracking/imm_filter.h"

namespace mvtrack {

struct FilterStep {
  int frame = 0;
  Gaussian6 estimate;          // filtered; smoothed after RtsSmooth
  PredictionRecord prediction; // the prediction from the previous step into this one (unused for the first)
  int num_cameras = 0;         // cameras whose detections updated this step
};

// Replaces every step's estimate by the smoothed one (uses all steps, first to last).
void RtsSmooth(std::vector<FilterStep>* steps);

}  // namespace mvtrack
