#include "mvtrack/pipeline/stage_config_sections.h"

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/detection/detection_options.h"
#include "mvtrack/evaluation/evaluate.h"
#include "mvtrack/evaluation/reference_compare.h"
#include "mvtrack/plotting/plot_options.h"
#include "mvtrack/simulation/simulation_options.h"
#include "mvtrack/tracking/tracker_options.h"

namespace mvtrack {

std::vector<ConfigSection> StageConfigSections() {
  return {MakeConfigSection<CalibrationOptions>(), MakeConfigSection<DetectionOptions>(),
          MakeConfigSection<TrackerOptions>(),
          // The preset's detector knobs, then the file's keys, as the simulator reads them.
          MakeConfigSection<SimulationOptions>([](const RigConfig& c) { return ReadSimulationOptions(c); }),
          MakeConfigSection<EvaluationOptions>(), MakeConfigSection<PlotOptions>(),
          MakeConfigSection<CompareOptions>()};
}

}  // namespace mvtrack
