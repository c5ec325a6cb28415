#include "mvtrack/tracking/detection_source.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/tracking/tracker_options.h"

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
  options.measurement.sigma_px = 2.0;
  options.measurement.box_sigma_fraction = 0.08;
  options.input.min_confidence = 0.3;
  options.measurement.confidence_widens_gate = false;
  const std::vector<CameraDetections> per_camera = {dets};  // the source keeps a reference
  std::vector<PixelObservation> obs;
  DetectionCounts counts;
  DetectionSource(cameras, per_camera, scene, options.input, MeasurementModel(options.measurement, scene.TrackedClasses())).Frame(0, &obs, &counts);
  ASSERT_EQ(obs.size(), 2u);
  const double geometric = std::hypot(2.0, 0.08 * 200.0);  // 16.12 px
  EXPECT_NEAR(obs[0].sigma_px, geometric, 1e-9);
  EXPECT_NEAR(obs[0].GateSigmaPx(), geometric, 1e-9);
  // Confidence 0.6: (2 - 0.6)^10 = 28.9 times the noise in the update, not in the gate.
  EXPECT_NEAR(obs[1].sigma_px, MeasurementSigmaPx(geometric, 0.6, options.measurement.confidence_exponent), 1e-9);
  EXPECT_GT(obs[1].sigma_px, 20.0 * geometric);
  EXPECT_NEAR(obs[1].GateSigmaPx(), geometric, 1e-9);
  // The paper's model (the default): the gate widens with the confidence's noise.
  options.measurement.confidence_widens_gate = true;
  DetectionSource(cameras, per_camera, scene, options.input, MeasurementModel(options.measurement, scene.TrackedClasses())).Frame(0, &obs, &counts);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_NEAR(obs[1].GateSigmaPx(), obs[1].sigma_px, 1e-9);
}

// Boxes of one class overlapping by more than duplicate_box_iou are one detection, as a
// detector's NMS would leave them: the more confident is kept wherever it is listed.
TEST(DetectionSource, DuplicateBoxesOfAClassAreOneDetection) {
  const std::vector<Camera> cameras = test::RingCameras(1);
  const SceneConfig scene = test::MakeScene({{"plate", false}, {"cup", false}});
  CameraDetections dets;
  const int plate = dets.InternClass("plate"), cup = dets.InternClass("cup");
  // 100 x 100 boxes: 5 px apart (IoU 0.90), 40 px apart (IoU 0.43), and a cup on the first.
  dets.frames = {{{plate, 505, 300, 100, 100, 0.6},
                  {plate, 500, 300, 100, 100, 0.9},
                  {plate, 540, 300, 100, 100, 0.8},
                  {cup, 500, 300, 100, 100, 0.7}}};
  const std::vector<CameraDetections> per_camera = {dets};
  std::vector<PixelObservation> obs;
  DetectionCounts counts;
  DetectionSource(cameras, per_camera, scene, InputOptions(), MeasurementModel(MeasurementOptions(), scene.TrackedClasses())).Frame(0, &obs, &counts);
  ASSERT_EQ(obs.size(), 3u);
  EXPECT_EQ(counts.duplicate, 1);
  // Sorted by class, then input order: the 0.9 plate, the 0.8 plate, the cup.
  EXPECT_EQ(obs[0].pixel.x(), 500.0);
  EXPECT_EQ(obs[1].pixel.x(), 540.0);
  EXPECT_EQ(obs[2].pixel.x(), 500.0);
  EXPECT_EQ(obs[2].class_index, scene.TrackedClassIndex("cup"));
  // A lower threshold takes the 0.43 one too; 1 keeps every box.
  TrackerOptions options;
  options.input.duplicate_box_iou = 0.4;
  counts = {};
  DetectionSource(cameras, per_camera, scene, options.input, MeasurementModel(options.measurement, scene.TrackedClasses())).Frame(0, &obs, &counts);
  EXPECT_EQ(obs.size(), 2u);
  EXPECT_EQ(counts.duplicate, 2);
  options.input.duplicate_box_iou = 1.0;
  counts = {};
  DetectionSource(cameras, per_camera, scene, options.input, MeasurementModel(options.measurement, scene.TrackedClasses())).Frame(0, &obs, &counts);
  EXPECT_EQ(obs.size(), 4u);
  EXPECT_EQ(counts.duplicate, 0);
}

// A moving camera is placed at each frame's pose in the shared camera list; in a frame
// without one its detections are left out and counted; its noise grows by its pose sigma.
TEST(DetectionSource, AMovingCameraIsPlacedPerFrameAndUnusedWithoutAPose) {
  std::vector<Camera> cameras = test::RingCameras(2);
  const SceneConfig scene = test::MakeScene({{"cup", false}});
  CameraDetections dets;
  const int cup = dets.InternClass("cup");
  dets.frames = {{{cup, 640, 360, 20, 20, 0.9}}, {{cup, 600, 360, 20, 20, 0.9}, {cup, 300, 200, 20, 20, 0.9}}};
  const std::vector<CameraDetections> per_camera = {dets, dets};
  CameraPath path;
  path.camera = 1;
  const Rigid3d moved(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())) * cameras[1].world_from_cam().rotation,
                      cameras[1].centre_in_world() + Eigen::Vector3d(0.1, 0.0, 0.0));
  path.world_from_cam = {moved, std::nullopt};
  path.rotation_sigma_rad = 0.002;
  path.position_sigma_m = 0.0;
  const MeasurementModel measurement(MeasurementOptions(), scene.TrackedClasses());
  const DetectionSource source(&cameras, {path}, per_camera, scene, InputOptions(), measurement);
  std::vector<PixelObservation> obs;
  DetectionCounts counts;
  source.Frame(0, &obs, &counts);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_NEAR((cameras[1].centre_in_world() - moved.translation).norm(), 0.0, 1e-12);
  // f * 0.002 rad added in quadrature to the stationary camera's noise for the same box.
  const double focal = 0.5 * (cameras[1].intrinsics().fx + cameras[1].intrinsics().fy);
  EXPECT_NEAR(obs[1].sigma_px, std::hypot(obs[0].sigma_px, focal * 0.002), 1e-9);
  source.Frame(1, &obs, &counts);
  ASSERT_EQ(obs.size(), 2u);  // camera 0's two; camera 1 has no pose in frame 1
  for (const PixelObservation& o : obs) EXPECT_EQ(o.camera, 0);
  EXPECT_EQ(counts.without_camera_pose, 2);
  EXPECT_EQ(counts.total, 1 + 1 + 2 + 2);
}

// Detections made on 1280 x 720 frames, read with a camera configured as 640 x 360: the boxes
// beyond its image are not used, and the source says which camera, how many and what to check.
TEST(DetectionSource, BoxesOutsideTheConfiguredImageSayTheImageSizeIsWrong) {
  std::vector<Camera> cameras = test::RingCameras(2);
  Intrinsics small = cameras[1].intrinsics();
  small.width_px = 640;
  small.height_px = 360;
  cameras[1] = Camera(cameras[1].name(), small, cameras[1].world_from_cam());
  const SceneConfig scene = test::MakeScene({{"cup", false}});
  CameraDetections dets;
  const int cup = dets.InternClass("cup"), chair = dets.InternClass("chair");
  // 100 boxes spread over a 1280 x 720 frame; a chair (no tracked class) far outside.
  for (int i = 0; i < 100; ++i)
    dets.frames.push_back({{cup, 12.8 * i + 6.0, 100.0, 20, 20, 0.9}, {chair, 5000, 5000, 20, 20, 0.9}});
  const std::vector<CameraDetections> per_camera = {dets, dets};
  const InputOptions input;  // max_outside_fraction 0.25: points beyond x = 800 px are out: 37
  const MeasurementModel measurement(MeasurementOptions(), scene.TrackedClasses());  // the source keeps references
  const DetectionSource source(cameras, per_camera, scene, input, measurement);
  ASSERT_EQ(source.image_size_warnings().size(), 1u);
  const std::string& w = source.image_size_warnings()[0];
  EXPECT_NE(w.find("camera '" + cameras[1].name() + "': 37 of 100 boxes (37 %) lie outside its 640 x 360 px image"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("width_px, height_px"), std::string::npos) << w;
  std::vector<PixelObservation> obs;
  DetectionCounts counts;
  int used_by_small = 0;
  for (int f = 0; f < 100; ++f) {
    source.Frame(f, &obs, &counts);
    for (const PixelObservation& o : obs) used_by_small += o.camera == 1;
  }
  EXPECT_EQ(used_by_small, 63);
  EXPECT_EQ(counts.invalid, 37);
  // At most 5 % outside (a detector's boxes at the image's edges, annotations of people half
  // out of view) is no sign of a wrong size.
  for (int i = 0; i < 95; ++i) dets.frames[i][0].x_centre_px = 300.0;
  const std::vector<CameraDetections> few_outside = {dets, dets};
  EXPECT_TRUE(DetectionSource(cameras, few_outside, scene, input, measurement).image_size_warnings().empty());
}

}  // namespace
}  // namespace mvtrack
