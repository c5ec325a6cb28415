// Mount calibration from landmarks clicked in a few PoV frames (mount_calibration.h,
// "Clicks"), alone and with the detections, on the synthetic trial of
// mount_calibration_test_util.h; and the clicks that cannot give a mount.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mvtrack/calibration/mount_calibration.h"
#include "mvtrack/calibration/mount_calibration_test_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using namespace mvtrack::test;  // NOLINT: the synthetic trial's helpers

TEST(MountCalibrationTest, ClickedFramesAloneGiveTheMountAndTheOffset) {
  SyntheticOptions synthetic;
  synthetic.seed = 5;
  SyntheticTrial trial = MakeTrial(synthetic);
  AddClicks(&trial, {20.0, 55.0, 90.0, 125.0, 160.0}, synthetic.fps, 3);
  ASSERT_GE(trial.problem.clicks.size(), 25u);
  MountCalibrationOptions options;
  options.use_detections = false;
  options.drift_knot_spacing_s = 0.0;
  const MountCalibration calibration = TimedCalibrate(trial.problem, options, "clicks only");
  EXPECT_EQ(calibration.num_inliers, 0);  // no detection used
  EXPECT_EQ(calibration.num_clicks, static_cast<int>(trial.problem.clicks.size()));
  EXPECT_EQ(calibration.num_clicked_frames, 5);
  EXPECT_LT(calibration.click_rms_px, 3.0);
  const MountErrors e = ErrorsAt(calibration, trial, 0.0);
  const double offset_error_s = calibration.time_offset_s - trial.true_time_offset_s;
  std::cout << "[ mount    ] clicks only: " << 100 * e.translation_m << " cm (sigma "
            << 100 * calibration.TranslationSigmaAt(0.0) << "), " << e.rotation_deg << " deg (sigma "
            << calibration.RotationSigmaAt(0.0) / kDeg << "), offset " << 1000 * offset_error_s << " ms (sigma "
            << 1000 * calibration.time_offset_sigma_s << ")\n";
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_deg, 0.5);
  EXPECT_LT(std::abs(offset_error_s), 1.0 / 30.0);
  EXPECT_LT(e.translation_m, 3.0 * std::sqrt(3.0) * calibration.TranslationSigmaAt(0.0));
  EXPECT_LT(e.rotation_deg * kDeg, 3.0 * calibration.RotationSigmaAt(0.0));
  EXPECT_LT(std::abs(offset_error_s), 3.0 * calibration.time_offset_sigma_s);

  // With the detections too, both are used and the result holds.
  options.use_detections = true;
  const MountCalibration both = TimedCalibrate(trial.problem, options, "clicks and detections");
  EXPECT_EQ(both.num_clicks, static_cast<int>(trial.problem.clicks.size()));
  EXPECT_GT(both.num_inliers, 15000);
  ExpectWithinBars(both, trial);
}

TEST(MountCalibrationTest, ClicksThatCannotPoseTheCameraThrow) {
  SyntheticOptions synthetic;
  synthetic.duration_s = 20.0;
  SyntheticTrial trial = MakeTrial(synthetic);
  AddClicks(&trial, {5.0, 12.0}, synthetic.fps, 4);
  // Three clicks per frame: no frame determines the camera's pose.
  std::vector<MountClick> few;
  for (const MountClick& c : trial.problem.clicks)
    if (std::count_if(few.begin(), few.end(), [&](const MountClick& k) { return k.frame == c.frame; }) < 3)
      few.push_back(c);
  trial.problem.clicks = few;
  MountCalibrationOptions options;
  options.use_detections = false;
  try {
    CalibrateMount(trial.problem, options);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("4 landmark points"), std::string::npos) << e.what();
  }
  trial.problem.clicks.clear();
  EXPECT_THROW(CalibrateMount(trial.problem, options), DataError);  // use_detections false, no clicks
  // A clock window that misses the true offset (0.37 s): the clicks cannot fit.
  AddClicks(&trial, {3.0, 8.0, 14.0, 18.0}, synthetic.fps, 5);
  options.time_offset_search_s = 0.2;
  try {
    CalibrateMount(trial.problem, options);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("do not fit") != std::string::npos || what.find("search window") != std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace mvtrack
