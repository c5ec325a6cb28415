// The tracker's accuracy bars (issue 5) on a simulated 3-minute trial of the simulator's
// `paper` preset with the TSD rig (6 cameras, 20 objects): MOTA, IDF1, RMS position error
// while resting and while carried, and the share of objects that end within 5 cm, at the
// 0.15 m match threshold; the same with one camera removed; and the default tracker against
// the paper's method on the same detections.
//
// One trial is simulated per process and shared; each result is computed on first use, so a
// test run on its own (ctest runs each test in its own process) only pays for what it checks.

#include <algorithm>
#include <string>

#include <cstdio>

#include <gtest/gtest.h>

#include "mvtrack/evaluation/evaluate.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

constexpr double kTrialSeconds = 180.0;
// Left out in the 5-camera run (the paper's trials with a camera missing): the camera whose
// loss costs the most on this trial (lowest MOTA and IDF1, highest carried RMS of the six
// choices).
constexpr const char* kRemovedCamera = "back";

struct TrialInput {
  RigConfig config;
  SimulatedTrial trial;
  std::vector<Camera> cameras;
  std::vector<CameraDetections> detections;  // aligned with cameras
};

struct Scored {
  TrackerResult result;
  EvaluationReport evaluation;
};

class PaperPresetTrial : public ::testing::Test {
 protected:
  static const TrialInput& Input() {
    static const TrialInput input = [] {
      SetLogLevel(LogLevel::kWarning);
      TrialInput in;
      in.config = BuiltinTsdConfig();
      SimulationOptions options = ReadSimulationOptions(in.config, "paper");
      options.duration_s = kTrialSeconds;
      in.trial = SimulateTrial(in.config, options);
      for (const Camera& cam : in.trial.cameras)
        for (const auto& [name, dets] : in.trial.detections)
          if (name == cam.name()) {
            in.cameras.push_back(cam);
            in.detections.push_back(dets);
          }
      return in;
    }();
    return input;
  }

  static Scored Run(bool paper_mode, const std::string& without_camera) {
    const TrialInput& in = Input();
    std::vector<Camera> cameras;
    std::vector<CameraDetections> detections;
    for (size_t c = 0; c < in.cameras.size(); ++c) {
      if (in.cameras[c].name() == without_camera) continue;
      cameras.push_back(in.cameras[c]);
      detections.push_back(in.detections[c]);
    }
    TrackerOptions options;
    in.config.ReadSection("tracking", &options);
    if (paper_mode) options = WithPreset(options, "paper");
    Scored s;
    s.result = TrackObjects(cameras, detections, in.config.scene, options);
    s.evaluation = EvaluateTrajectories(in.trial.ground_truth, s.result.tracklets, in.config.scene, EvaluationOptions());
    return s;
  }

  static const Scored& SixCameras() {
    static const Scored s = Run(false, "");
    return s;
  }
  static const Scored& FiveCameras() {
    static const Scored s = Run(false, kRemovedCamera);
    return s;
  }
  static const Scored& PaperMode() {
    static const Scored s = Run(true, "");
    return s;
  }
};

void ExpectBars(const Scored& s, double min_mota) {
  const MetricSet& m = s.evaluation.overall;
  // The measured numbers, for docs/results.md (the bars below are what must hold).
  std::printf("  %d cameras: MOTA %.3f IDF1 %.3f RMS rest %.2f cm carried %.2f cm, final within 5 cm %.0f %%\n",
              s.result.report.num_cameras, m.clear.mota, m.identity.idf1, m.positions.rms_resting_cm,
              m.positions.rms_moving_cm, 100.0 * m.positions.final_within_share);
  EXPECT_DOUBLE_EQ(s.evaluation.options.match_threshold_m, 0.15);
  EXPECT_EQ(m.num_truth_objects, 20);
  EXPECT_GE(m.clear.mota, min_mota);
  EXPECT_GE(m.identity.idf1, 0.90);
  EXPECT_LE(m.positions.rms_resting_cm, 1.5);
  EXPECT_LE(m.positions.rms_moving_cm, 5.0);
  EXPECT_GT(m.positions.num_moving_matches, 500);  // the carried phases are really scored
  EXPECT_GE(m.positions.final_within_share, 0.95);
}

TEST_F(PaperPresetTrial, SixCamerasMeetTheBars) {
  ASSERT_EQ(Input().cameras.size(), 6u);
  EXPECT_GT(Input().trial.num_frames, 5000);
  const Scored& s = SixCameras();
  ExpectBars(s, 0.90);
  EXPECT_EQ(s.result.report.num_cameras, 6);
  // Nearly every valid detection is used by a track.
  const DetectionCounts& d = s.result.report.detections;
  EXPECT_GE(s.result.report.detections_used, 0.9 * (d.total - d.low_confidence - d.invalid - d.unknown_class));
}

TEST_F(PaperPresetTrial, OneCameraRemovedMeetsTheBars) {
  const Scored& s = FiveCameras();
  EXPECT_EQ(s.result.report.num_cameras, 5);
  ExpectBars(s, 0.85);
}

TEST_F(PaperPresetTrial, DefaultBeatsThePaperMethodOnTheSameDetections) {
  const MetricSet& d = SixCameras().evaluation.overall;
  const MetricSet& p = PaperMode().evaluation.overall;
  EXPECT_GT(d.clear.mota, p.clear.mota);
  EXPECT_GT(d.identity.idf1, p.identity.idf1);
  EXPECT_LT(d.positions.rms_resting_cm, p.positions.rms_resting_cm);
  EXPECT_LT(d.positions.rms_moving_cm, p.positions.rms_moving_cm);
}

}  // namespace
}  // namespace mvtrack
