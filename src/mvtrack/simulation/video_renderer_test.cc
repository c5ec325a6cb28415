// Tests of the synthetic videos: objects are drawn in their class colour where the camera
// projects them, the person covers what is behind it, and the written .mp4 reads back with
// the right size and frame count.

#include <unistd.h>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/video_renderer.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

SimulatedTrial ShortTrial(double duration_s) {
  SimulationOptions o = ReadSimulationOptions(BuiltinTsdConfig());
  o.duration_s = duration_s;
  o.num_objects = 6;
  return SimulateTrial(BuiltinTsdConfig(), o);
}

int ColourDistance(const ImageBgr8& f, int x, int y, const std::array<std::uint8_t, 3>& bgr) {
  const size_t i = (static_cast<size_t>(y) * f.width + x) * 3;
  return std::abs(f.bgr[i] - bgr[0]) + std::abs(f.bgr[i + 1] - bgr[1]) + std::abs(f.bgr[i + 2] - bgr[2]);
}

TEST(VideoRendererTest, SizeIsScaledAndEven) {
  const Camera camera("c", Intrinsics::Tsd(), Rigid3d());
  VideoRenderOptions o;
  int w = 0, h = 0;
  RenderedVideoSize(camera, o, &w, &h);
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 360);
  o.scale = 0.3;  // 384 x 216
  RenderedVideoSize(camera, o, &w, &h);
  EXPECT_EQ(w, 384);
  EXPECT_EQ(h, 216);
  o.fourcc = "mp4";
  EXPECT_THROW(o.Check(), OptionError);
}

// One camera looking at one plate on a table, the person either far away or between them.
SimulatedTrial OnePlateTrial(bool person_in_front) {
  SimulatedTrial t;
  t.fps = 30.0;
  t.num_frames = 1;
  t.cameras.emplace_back("front", Intrinsics::Tsd(), WorldFromCamFromTsd({0.0, -3.0, 1.5, 0.0, -0.2, 0.0}));
  t.scene.cameras = t.cameras;
  t.scene.start_surface = {"counter", Eigen::Vector2d(2.0, 2.0), Eigen::Vector2d(3.0, 2.5), 0.9, Eigen::Vector2d(-1, 0)};
  t.scene.end_surface = {"table", Eigen::Vector2d(-0.5, -0.4), Eigen::Vector2d(0.5, 0.4), 0.735, Eigen::Vector2d(0, -1)};
  SimulatedObject plate;
  plate.id = 1;
  plate.class_name = "plate";
  plate.size_m = Eigen::Vector3d(0.26, 0.26, 0.03);
  t.scene.objects.push_back(plate);
  t.motion.num_frames = 1;
  t.motion.num_objects = 1;
  t.motion.object_positions = {Eigen::Vector3d(0.1, 0.0, 0.75)};
  t.motion.person_xy = {person_in_front ? Eigen::Vector2d(0.1, -1.5) : Eigen::Vector2d(4.0, 4.0)};
  return t;
}

TEST(VideoRendererTest, ObjectIsDrawnInItsColourAtItsProjectionUnlessThePersonCoversIt) {
  const RigConfig config = BuiltinTsdConfig();
  VideoRenderOptions options;
  options.person_opacity = 1.0;
  const auto plate_bgr = SyntheticClassColourBgr(config.scene.TrackedClassIndex("plate"));
  const SimulatedTrial open_view = OnePlateTrial(false);
  const Camera& camera = open_view.cameras[0];
  const Eigen::Vector2d centre = *camera.ProjectWorld(open_view.motion.object_positions[0]);
  const int x = static_cast<int>(centre.x() * 0.5), y = static_cast<int>(centre.y() * 0.5);
  {
    const ImageBgr8 f = SimulatedVideoRenderer(open_view, SyntheticClassColours(config.scene), options).Render(0, 0);
    EXPECT_LE(ColourDistance(f, x, y, plate_bgr), 3);
    // The plate is 0.26 m wide ≈ 70 px at 2.8 m in the full image: 35 px left of its centre
    // (in the half-size video) is no longer plate.
    EXPECT_GT(ColourDistance(f, x - 35, y, plate_bgr), 60);
  }
  const SimulatedTrial hidden = OnePlateTrial(true);
  const ImageBgr8 f = SimulatedVideoRenderer(hidden, SyntheticClassColours(config.scene), options).Render(0, 0);
  EXPECT_GT(ColourDistance(f, x, y, plate_bgr), 60);
}

TEST(VideoRendererTest, AHeadCameraIsDrawnFromItsPoseAtEachFrameAndDoesNotSeeItsWearer) {
  const RigConfig config = BuiltinTsdConfig();
  VideoRenderOptions options;
  options.person_opacity = 1.0;
  const auto plate_bgr = SyntheticClassColourBgr(config.scene.TrackedClassIndex("plate"));
  // The person stands between the camera and the plate (it hides the plate from a stationary
  // camera there, above); the camera on its head moves 0.3 m to the right from frame 0 to 1.
  SimulatedTrial t = OnePlateTrial(true);
  t.num_frames = t.motion.num_frames = 2;
  t.motion.object_positions.push_back(t.motion.object_positions[0]);
  t.motion.person_xy.push_back(t.motion.person_xy[0]);
  t.cameras[0] = Camera("pov", Intrinsics::Tsd(), t.cameras[0].world_from_cam());
  PovTruth pov;
  pov.camera = "pov";
  pov.world_from_cam = {t.cameras[0].world_from_cam(), t.cameras[0].world_from_cam()};
  pov.world_from_cam[1].translation.x() += 0.3;
  t.pov = {pov};
  const SimulatedVideoRenderer renderer(t, SyntheticClassColours(config.scene), options);
  double previous_x = 0.0;
  for (int frame = 0; frame < 2; ++frame) {
    Camera camera = t.cameras[0];
    camera.SetPose(pov.world_from_cam[static_cast<size_t>(frame)]);
    const Eigen::Vector2d centre = *camera.ProjectWorld(t.motion.object_positions[0]);
    const int x = static_cast<int>(centre.x() * 0.5), y = static_cast<int>(centre.y() * 0.5);
    const ImageBgr8 f = renderer.Render(0, frame);
    EXPECT_LE(ColourDistance(f, x, y, plate_bgr), 3) << frame;
    if (frame == 1) {
      EXPECT_LT(x, previous_x - 30);  // 0.3 m at 2.8 m ≈ 80 px of the full image
    }
    previous_x = x;
  }
}

TEST(VideoRendererTest, ClassColoursDiffer) {
  for (int a = 0; a < 10; ++a)
    for (int b = a + 1; b < 10; ++b) {
      const auto ca = SyntheticClassColourBgr(a), cb = SyntheticClassColourBgr(b);
      EXPECT_GT(std::abs(ca[0] - cb[0]) + std::abs(ca[1] - cb[1]) + std::abs(ca[2] - cb[2]), 20) << a << " " << b;
    }
}

TEST(VideoRendererTest, WrittenVideoReadsBackWithItsFramesInOrder) {
  const SimulatedTrial trial = ShortTrial(2.0);
  const RigConfig config = BuiltinTsdConfig();
  TrialFiles layout;
  layout.dir = std::filesystem::temp_directory_path() /
               ("mvtrack_video_renderer_" + std::to_string(::getpid()));
  layout.prefix = TrialPrefix(900, 1);
  std::filesystem::remove_all(layout.dir);
  VideoRenderOptions options;
  options.scale = 0.25;
  const VideoRenderReport report = RenderSimulatedVideos(trial, SyntheticClassColours(config.scene), layout, options);
  ASSERT_EQ(report.videos.size(), trial.cameras.size());
  EXPECT_EQ(report.num_frames, 60);
  EXPECT_EQ(report.width, 320);
  EXPECT_EQ(report.height, 180);
  const SimulatedVideoRenderer renderer(trial, SyntheticClassColours(config.scene), options);
  for (size_t cam = 0; cam < report.videos.size(); ++cam) {
    ASSERT_TRUE(std::filesystem::exists(report.videos[cam]));
    EXPECT_EQ(report.videos[cam].filename().string(), "s900t01.video." + trial.cameras[cam].name() + ".data.mp4");
    cv::VideoCapture capture(report.videos[cam].string(), cv::CAP_FFMPEG);
    ASSERT_TRUE(capture.isOpened());
    EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_COUNT)), 60);
    EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)), 320);
    // Decoded frames match the rendered ones up to compression noise.
    cv::Mat frame;
    for (int f = 0; f < 60; ++f) {
      ASSERT_TRUE(capture.read(frame)) << f;
      if (f % 20 != 0) continue;
      const ImageBgr8 expected = renderer.Render(static_cast<int>(cam), f);
      const cv::Mat e(expected.height, expected.width, CV_8UC3, const_cast<std::uint8_t*>(expected.bgr.data()));
      EXPECT_LT(cv::norm(frame, e, cv::NORM_L1) / (frame.total() * 3.0), 4.0) << "camera " << cam << " frame " << f;
    }
  }
  for (const auto& e : std::filesystem::directory_iterator(layout.dir))
    EXPECT_EQ(e.path().filename().string().rfind(".tmp", 0), std::string::npos) << e.path();
  std::filesystem::remove_all(layout.dir);
}

}  // namespace
}  // namespace mvtrack
