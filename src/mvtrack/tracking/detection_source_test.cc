#include "mvtrack/tracking/detection_source.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

TEST(DetectionSource, NoiseGrowsWithTheBoxAndTheGateWithTheConfidenceOnlyWhenAsked) {
  const std::vector<Camera> cameras = test::RingCameras(1);
  const SceneConfig scene = test::MakeScene({{"person", false}});
  CameraDetections dets;
  const int person = dets.InternClass("person");
  // A confident and an unconfident box of 100 x 400 px (sqrt(w h) = 200 px).
  dets.frames = {{{person, 640, 360, 100, 400, 1.0}, {person, 600, 360, 100, 400, 0.6}}};
  TrackerOptions options;
  options.sigma_px = 2.0;
  options.box_sigma_fraction = 0.08;
  options.min_confidence = 0.3;
  options.confidence_widens_gate = false;
  const std::vector<CameraDetections> per_camera = {dets};  // the source keeps a reference
  std::vector<PixelObservation> obs;
  DetectionCounts counts;
  DetectionSource(cameras, per_camera, scene, options).Frame(0, &obs, &counts);
  ASSERT_EQ(obs.size(), 2u);
  const double geometric = std::hypot(2.0, 0.08 * 200.0);  // 16.12 px
  EXPECT_NEAR(obs[0].sigma_px, geometric, 1e-9);
  EXPECT_NEAR(obs[0].GateSigmaPx(), geometric, 1e-9);
  // Confidence 0.6: (2 - 0.6)^10 = 28.9 times the noise in the update, not in the gate.
  EXPECT_NEAR(obs[1].sigma_px, MeasurementSigmaPx(geometric, 0.6, options.confidence_exponent), 1e-9);
  EXPECT_GT(obs[1].sigma_px, 20.0 * geometric);
  EXPECT_NEAR(obs[1].GateSigmaPx(), geometric, 1e-9);
  // The paper's model (the default): the gate widens with the confidence's noise.
  options.confidence_widens_gate = true;
  DetectionSource(cameras, per_camera, scene, options).Frame(0, &obs, &counts);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_NEAR(obs[1].GateSigmaPx(), obs[1].sigma_px, 1e-9);
}

}  // namespace
}  // namespace mvtrack
