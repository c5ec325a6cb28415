#include "mvtrack/tracking/gap_evidence.h"

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker_options.h"

namespace mvtrack {
namespace {

// Three cameras look at a plate's place. Frame by frame (each camera's box of the plate at its
// projection, or elsewhere in the image, or none):
//   0: camera 0 at the place, cameras 1 and 2 each a box elsewhere: two working cameras that see
//      the place miss it, the plate is gone (a ghost of camera 0): no sighting
//   1: cameras 0 and 1 at the place, camera 2 elsewhere: one misses it (hidden from one side): seen
//   2: camera 0 30 px off (beyond the gate of 2 px noise and 3 px persistent error): no sighting
//   3: camera 0 at the place, cameras 1 and 2 without any box (not working): seen
//   4: camera 0 a cup at the place: another class, no sighting
// With max_missing -1 any box at the place is a sighting, frame 0 too.
TEST(DetectionGapEvidence, ASightingIsABoxAtThePlaceThatAtMostOneOtherLookingCameraMisses) {
  std::vector<Camera> cameras = test::RingCameras(3);
  const SceneConfig scene = test::MakeScene({{"plate", false}, {"cup", false}});
  const Eigen::Vector3d place(0.8, -0.8, 0.75);
  std::vector<CameraDetections> dets(3);
  std::vector<Eigen::Vector2d> at(3);
  for (int c = 0; c < 3; ++c) {
    at[c] = *cameras[c].ProjectWorld(place);
    ASSERT_TRUE(cameras[c].InImage(at[c]));
    dets[c].InternClass("plate");
    dets[c].InternClass("cup");
    dets[c].frames.resize(5);
  }
  const auto box = [&](int cls, const Eigen::Vector2d& px) { return Detection{cls, px.x(), px.y(), 40, 40, 0.9}; };
  const Eigen::Vector2d elsewhere(100, 100);
  dets[0].frames[0] = {box(0, at[0])};
  dets[1].frames[0] = {box(0, elsewhere)};
  dets[2].frames[0] = {box(0, elsewhere)};
  dets[0].frames[1] = {box(0, at[0])};
  dets[1].frames[1] = {box(0, at[1])};
  dets[2].frames[1] = {box(0, elsewhere)};
  dets[0].frames[2] = {box(0, at[0] + Eigen::Vector2d(30, 0))};
  dets[0].frames[3] = {box(0, at[0])};
  dets[0].frames[4] = {box(1, at[0])};
  TrackerOptions options;
  options.measurement.sigma_px = 2.0;
  options.measurement.box_sigma_fraction = 0.0;
  const MeasurementModel measurement(options.measurement, scene.TrackedClasses());
  const DetectionSource source(cameras, dets, scene, options.input, measurement);
  GapSightingRule rule;
  rule.persistent_px = 3.0;
  const auto seen = [&](const GapSightingRule& r) {
    std::vector<RestingGap> gaps = {{"plate", place, 0, 5, std::vector<char>(5, 7)}};
    DetectionGapEvidence(source, &cameras, measurement, scene, r)(&gaps);
    return gaps[0].seen;
  };
  EXPECT_EQ(seen(rule), (std::vector<char>{0, 1, 0, 1, 0}));
  rule.max_missing = -1;
  EXPECT_EQ(seen(rule), (std::vector<char>{1, 1, 0, 1, 0}));
}

}  // namespace
}  // namespace mvtrack
