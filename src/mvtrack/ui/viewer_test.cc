// Tests of `mvtrack view`'s data layer with real numbers: projection and uncertainty
// ellipses, per-frame JSON and range requests, the HTTP API with its guards, and detections
// beyond a camera's video (frame_source_test.cc tests the frames themselves).

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/video_renderer.h"
#include "mvtrack/ui/viewer_projection.h"
#include "mvtrack/ui/viewer_server.h"
#include "mvtrack/ui/web_access.h"

// After Eigen: httplib's system headers define macros Eigen's kernels trip over.
#include "mvtrack/ui/web_test_util.h"

namespace mvtrack {
namespace {

// A pinhole camera (no distortion) at the origin looking along +z (x right, y down).
Camera PinholeAtOrigin(const std::string& name = "pin") {
  Intrinsics k;  // fx = fy = 750, cx = 640, cy = 360, 1280 x 720, no distortion
  return Camera(name, k, Rigid3d());
}

TEST(ViewerProjectionTest, KnownPointLandsOnTheExpectedPixel) {
  const auto e = ProjectWithUncertainty(PinholeAtOrigin(), Eigen::Vector3d(0.2, -0.1, 2.0),
                                        Eigen::Matrix3d::Identity() * 1e-4, 2.0);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->centre_px.x(), 640.0 + 750.0 * 0.1, 1e-9);   // 715
  EXPECT_NEAR(e->centre_px.y(), 360.0 - 750.0 * 0.05, 1e-9);  // 322.5
  EXPECT_FALSE(ProjectWithUncertainty(PinholeAtOrigin(), Eigen::Vector3d(0, 0, -1), Eigen::Matrix3d::Identity(), 2));
}

TEST(ViewerProjectionTest, EllipseAxesFollowTheCovariance) {
  // On the optical axis at 2 m, d(pixel)/d(x, y) = 750 / 2 = 375 px/m and z does not move the
  // pixel: σx = 2 cm → 7.5 px, σy = 1 cm → 3.75 px; at 2σ: 15 px along x, 7.5 px along y.
  const Eigen::Vector3d sigma(0.02, 0.01, 0.5);
  const auto e = ProjectWithUncertainty(PinholeAtOrigin(), Eigen::Vector3d(0, 0, 2.0),
                                        sigma.cwiseAbs2().asDiagonal(), 2.0);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->semi_major_px, 15.0, 1e-9);
  EXPECT_NEAR(e->semi_minor_px, 7.5, 1e-9);
  EXPECT_NEAR(std::abs(e->angle_rad), 0.0, 1e-9);
  // [[5, 3], [3, 5]]: eigenvalues 8 and 2, major axis along (1, 1).
  Eigen::Matrix2d c;
  c << 5, 3, 3, 5;
  const PixelEllipse r = EllipseFromCovariance(Eigen::Vector2d(1, 2), c, 1.0);
  EXPECT_NEAR(r.semi_major_px, std::sqrt(8.0), 1e-12);
  EXPECT_NEAR(r.semi_minor_px, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.angle_rad, std::numbers::pi / 4, 1e-12);
  c << 5, -3, -3, 5;
  EXPECT_NEAR(EllipseFromCovariance(Eigen::Vector2d(1, 2), c, 1.0).angle_rad, -std::numbers::pi / 4, 1e-12);
}

// Two pinhole cameras, 10 frames of detections, one track on frames 3..7 and its truth.
ViewerInputs SmallInputs() {
  ViewerInputs in;
  in.name = "s001t01";
  in.cameras = {PinholeAtOrigin("a"), Camera("b", Intrinsics(), Rigid3d(Eigen::Quaterniond::Identity(),
                                                                       Eigen::Vector3d(100.0, 0.0, 0.0)))};
  CameraDetections a, b;
  a.frames.resize(10);
  b.frames.resize(10);
  const int cup = a.InternClass("cup-coffee");
  for (int f = 0; f < 10; ++f) a.frames[static_cast<size_t>(f)].push_back({cup, 715.0, 322.5, 40.0, 40.0, 0.9});
  in.detections = {a, b};
  Tracklet t;
  t.id = 7;
  t.class_name = "cup-coffee";
  for (int f = 3; f <= 7; ++f) {
    TrajectoryPoint p;
    p.frame = f;
    p.position_in_world = Eigen::Vector3d(0.2, -0.1, 2.0);
    p.covariance_m2 = Eigen::Matrix3d::Identity() * 1e-4;
    p.num_cameras = 1;
    t.points.push_back(p);
    in.truth.push_back({f, 1, "cup-coffee", Eigen::Vector3d(0.2, -0.1, 2.0), 1, {}});
  }
  in.tracklets = {t};
  return in;
}

TEST(ViewerDataTest, FrameRangesCarryDetectionsTracksAndTruth) {
  ViewerOptions options;
  options.max_range_frames = 5;
  const ViewerData data(BuiltinTsdConfig().scene, SmallInputs(), options);
  EXPECT_EQ(data.num_frames(), 10);
  const Json frames = Json::parse(data.FramesJson(2, 4));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0]["f"], 2);
  EXPECT_TRUE(frames[0]["trk"].empty());
  ASSERT_EQ(frames[1]["trk"].size(), 1u);
  const Json& track = frames[1]["trk"][0];
  EXPECT_EQ(track[0], 7);
  EXPECT_NEAR(track[5][0][0].get<double>(), 715.0, 0.05);
  EXPECT_NEAR(track[5][0][1].get<double>(), 322.5, 0.05);
  EXPECT_NEAR(track[5][0][2].get<double>(), 2.0 * 3.75, 0.05);  // 2σ of 1 cm at 375 px/m
  EXPECT_TRUE(track[5][1].is_null());  // camera b is 100 m away, looking elsewhere
  EXPECT_NEAR(frames[1]["gt"][0][4][0][0].get<double>(), 715.0, 0.05);
  ASSERT_EQ(frames[1]["det"].size(), 2u);
  EXPECT_EQ(frames[1]["det"][0].size(), 1u);
  EXPECT_TRUE(frames[1]["det"][1].empty());
  // Out-of-trial frames are left out; bad ranges are errors (HTTP 400).
  EXPECT_EQ(Json::parse(data.FramesJson(8, 12)).size(), 2u);
  EXPECT_EQ(Json::parse(data.FramesJson(-3, -1)).size(), 0u);
  EXPECT_THROW(data.FramesJson(5, 4), InputError);
  EXPECT_THROW(data.FramesJson(0, 5), InputError);  // 6 frames > 5
  // Summary: the track was inside camera a's cup box on all 5 frames, never seen by b.
  ASSERT_EQ(data.tracks().size(), 1u);
  EXPECT_EQ(data.tracks()[0].first_frame, 3);
  EXPECT_EQ(data.tracks()[0].last_frame, 7);
  ASSERT_EQ(data.tracks()[0].camera_frames.size(), 1u);
  EXPECT_EQ(data.tracks()[0].camera_frames[0], (std::pair<std::string, int>{"a", 5}));
  const Json& summary = data.summary();
  EXPECT_TRUE(summary["has_truth"].get<bool>());
  ASSERT_EQ(summary["classes"].size(), 1u);
  EXPECT_EQ(summary["classes"][0]["colour"].get<std::string>().size(), 7u);
}

TEST(ViewerDataTest, AMovingCameraProjectsWithItsPoseOfEachFrame) {
  ViewerInputs in = SmallInputs();
  // A head camera: at the origin on frames 0-3, 0.2 m to the right on frame 4, no pose on 5.
  in.cameras.push_back(PinholeAtOrigin("pov"));
  in.detections.emplace_back();
  in.camera_paths.resize(3);
  in.camera_path_sources = {"", "", "s001t01.mocap.objecttracking.pov.poses.csv"};
  auto& path = in.camera_paths[2];
  path.assign(10, Rigid3d());
  path[4] = Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.2, 0.0, 0.0));
  path[5] = std::nullopt;
  const ViewerData data(BuiltinTsdConfig().scene, std::move(in), ViewerOptions{});
  const Json frames = Json::parse(data.FramesJson(3, 5));
  // The track at (0.2, -0.1, 2): 715 px from the origin, 640 px (on the axis) from x = 0.2 m.
  EXPECT_NEAR(frames[0]["trk"][0][5][2][0].get<double>(), 715.0, 0.05);
  EXPECT_NEAR(frames[1]["trk"][0][5][2][0].get<double>(), 640.0, 0.05);
  EXPECT_NEAR(frames[1]["gt"][0][4][2][0].get<double>(), 640.0, 0.05);
  EXPECT_TRUE(frames[2]["trk"][0][5][2].is_null());  // no pose: not projected
  EXPECT_TRUE(frames[2]["gt"][0][4][2].is_null());
  EXPECT_NEAR(frames[2]["trk"][0][5][0][0].get<double>(), 715.0, 0.05);  // the stationary camera still is
  // The frame's pose: centre and the corner rays at unit depth ((0 - 640) / 750 = -0.8533).
  ASSERT_EQ(frames[1]["mov"].size(), 1u);
  const Json& pose = frames[1]["mov"][0];
  EXPECT_EQ(pose["c"], 2);
  EXPECT_NEAR(pose["centre"][0].get<double>(), 0.2, 1e-9);
  EXPECT_NEAR(pose["corners"][0][0].get<double>(), -0.8533, 1e-4);
  EXPECT_NEAR(pose["corners"][2][1].get<double>(), 0.48, 1e-4);  // (720 - 360) / 750
  EXPECT_NEAR(pose["corners"][0][2].get<double>(), 1.0, 1e-9);
  EXPECT_TRUE(frames[2]["mov"].empty());
  EXPECT_TRUE(frames[0]["mov"][0].contains("landmarks"));
  const Json& camera = data.summary()["cameras"][2];
  EXPECT_TRUE(camera["moving"].get<bool>());
  EXPECT_FALSE(data.summary()["cameras"][0]["moving"].get<bool>());
  EXPECT_EQ(camera["poses_source"], "s001t01.mocap.objecttracking.pov.poses.csv");
  ASSERT_EQ(camera["path"].size(), 4u);  // frames 0, 3, 6, 9 (every 3rd), [frame, x, y]
  EXPECT_EQ(camera["path"][1][0], 3);
}

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mvtrack_viewer_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A 2-second simulated trial with rendered videos and the truth written as its trajectories.
class ViewerAppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = BuiltinTsdConfig();
    SimulationOptions o = ReadSimulationOptions(config_);
    o.duration_s = 2.0;
    o.num_objects = 5;
    trial_ = SimulateTrial(config_, o);
    layout_.dir = TempDir("app");
    layout_.prefix = "s900t01";
    WriteSimulatedTrial(trial_, layout_);
    VideoRenderOptions render;
    render.scale = 0.25;
    RenderSimulatedVideos(trial_, SyntheticClassColours(config_.scene), layout_, render);
    std::vector<Tracklet> tracklets;
    for (const GroundTruthRow& r : trial_.ground_truth) {
      if (static_cast<int>(tracklets.size()) < r.object_id) tracklets.resize(static_cast<size_t>(r.object_id));
      Tracklet& t = tracklets[static_cast<size_t>(r.object_id - 1)];
      t.id = r.object_id;
      t.class_name = config_.scene.MergedClassName(r.class_name);
      TrajectoryPoint p;
      p.frame = r.frame;
      p.position_in_world = r.position_in_world;
      p.covariance_m2 = Eigen::Matrix3d::Identity() * 1e-4;
      t.points.push_back(p);
    }
    WriteTrajectoriesCsv(layout_.TrajectoriesCsvPath(), tracklets, 30.0);
  }
  void TearDown() override { std::filesystem::remove_all(layout_.dir); }

  RigConfig config_;
  SimulatedTrial trial_;
  TrialFiles layout_;
};

// A head camera (tsd-pov) is read with its per-frame poses: the tracked ones
// (P.pov.poses.csv), else the simulated truth's; without either it is left out.
TEST(ViewerInputsTest, AMovingCameraComesWithItsPosesOrIsLeftOut) {
  const RigConfig config = LoadRigConfigOrDefault(std::filesystem::path("tsd-pov"));
  SimulationOptions o = ReadSimulationOptions(config);
  o.duration_s = 2.0;
  o.num_objects = 4;
  TrialFiles layout;
  layout.dir = TempDir("pov");
  layout.prefix = "s900t01";
  WriteSimulatedTrial(SimulateTrial(config, o), layout);
  const auto truth_csv = layout.ObjectTrackingPath("pov.poses.groundtruth.csv");
  ViewerInputs in = LoadViewerInputs(config, DiscoverTrial(layout.dir));
  ASSERT_EQ(in.cameras.size(), 7u);
  EXPECT_EQ(in.cameras.back().name(), "pov");
  ASSERT_EQ(in.camera_paths.size(), 7u);
  EXPECT_TRUE(in.camera_paths.front().empty());  // stationary
  EXPECT_EQ(in.camera_paths.back().size(), 60u);
  EXPECT_EQ(in.camera_path_sources.back(), truth_csv.filename().string());
  std::filesystem::copy_file(truth_csv, layout.CameraPathCsvPath("pov"));
  in = LoadViewerInputs(config, DiscoverTrial(layout.dir));
  EXPECT_EQ(in.camera_path_sources.back(), layout.CameraPathCsvPath("pov").filename().string());
  std::filesystem::remove(truth_csv);
  std::filesystem::remove(layout.CameraPathCsvPath("pov"));
  in = LoadViewerInputs(config, DiscoverTrial(layout.dir));
  EXPECT_EQ(in.cameras.size(), 6u);
  EXPECT_TRUE(in.camera_paths.empty());
  std::filesystem::remove_all(layout.dir);
}

TEST_F(ViewerAppTest, TracksProjectOntoTheTruthAndFramesComeFromTheVideos) {
  ViewerApp app(config_, DiscoverTrial(layout_.dir), ViewerOptions{});
  EXPECT_EQ(app.data().num_frames(), 60);
  const Json& summary = app.summary();
  ASSERT_EQ(summary["cameras"].size(), 6u);
  EXPECT_TRUE(summary["cameras"][0]["video"].get<bool>());
  EXPECT_EQ(summary["cameras"][0]["image_width"], 320);
  EXPECT_EQ(summary["cameras"][0]["width"], 1280);
  EXPECT_EQ(summary["poses_source"], "s900t01.mocap.objecttracking.cameraposes.groundtruth.yaml");
  // Tracks are the truth, so each track's pixel is its object's true pixel.
  const Json frame = Json::parse(app.data().FramesJson(30, 30))[0];
  ASSERT_EQ(frame["trk"].size(), 5u);
  int compared = 0;
  for (size_t i = 0; i < 5; ++i)
    for (size_t c = 0; c < 6; ++c) {
      const Json& t = frame["trk"][i][5][c];
      const Json& g = frame["gt"][i][4][c];
      ASSERT_EQ(t.is_null(), g.is_null());
      if (t.is_null()) continue;
      const auto px = trial_.cameras[c].ProjectWorld(trial_.ground_truth[30 * 5 + i].position_in_world);
      EXPECT_NEAR(t[0].get<double>(), px->x(), 0.05);
      EXPECT_NEAR(t[1].get<double>(), px->y(), 0.05);
      EXPECT_NEAR(g[0].get<double>(), px->x(), 0.05);
      ++compared;
    }
  EXPECT_GE(compared, 10);
  // At least one camera sees each resting object near a detection of its class.
  for (const ViewerTrackSummary& t : app.data().tracks()) EXPECT_FALSE(t.camera_frames.empty()) << t.id;
  const std::string jpeg = app.FrameJpeg(trial_.cameras[2].name(), 59);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[0]), 0xFF);
  EXPECT_THROW(app.FrameJpeg("nope", 0), NotFoundError);
  EXPECT_THROW(app.FrameJpeg(trial_.cameras[0].name(), 60), NotFoundError);
}

TEST_F(ViewerAppTest, ServesTheApiAndRefusesWhatItShouldNot) {
  ViewerApp app(config_, DiscoverTrial(layout_.dir), ViewerOptions{});
  WebServer server(WebServerOptions{});
  app.AddRoutes(server);
  const int port = server.Bind();
  std::thread thread([&] { server.Run(/*stop_on_signals=*/false); });
  httplib::Client client("127.0.0.1", port);
  client.set_default_headers(test::OwnerHeaders(server));
  const auto trial = client.Get("/api/trial");
  ASSERT_TRUE(trial);
  EXPECT_EQ(trial->status, 200);
  EXPECT_EQ(Json::parse(trial->body)["num_frames"], 60);
  const auto frames = client.Get("/api/frames?from=10&to=19");
  ASSERT_TRUE(frames);
  EXPECT_EQ(frames->status, 200);
  EXPECT_EQ(Json::parse(frames->body).size(), 10u);
  EXPECT_EQ(client.Get("/api/frames?from=1x&to=19")->status, 400);
  EXPECT_EQ(client.Get("/api/frames?to=19")->status, 400);
  EXPECT_EQ(client.Get("/api/frames?from=%FF&to=19")->status, 400);  // quoted in the message: not UTF-8
  EXPECT_EQ(client.Get("/api/frames?from=0&to=5000")->status, 400);
  const auto image = client.Get("/api/image/" + trial_.cameras[0].name() + "/3.jpg");
  ASSERT_TRUE(image);
  EXPECT_EQ(image->status, 200);
  EXPECT_EQ(image->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_EQ(client.Get("/api/image/nope/3.jpg")->status, 404);
  EXPECT_EQ(client.Get("/api/image/" + trial_.cameras[0].name() + "/60.jpg")->status, 404);
  const std::string camera = trial_.cameras[0].name();
  const std::string video = layout_.VideoPath(camera).filename().string();
  for (const std::string& path : std::vector<std::string>{
           "/api/image/..%2F..%2Fetc/3.jpg", "/api/image/" + camera + "/../../groundtruth.csv",
           "/api/image/%2e%2e/3.jpg", "/api/image/%2e%2e%2f" + camera + "/3.jpg", "/api/image/%2Fetc%2Fpasswd/3.jpg",
           "/api/image//etc/3.jpg", "/api/image/" + camera + "%00/3.jpg", "/api/image/" + camera + "/3.jpg%00",
           "/api/image/..%5C" + camera + "/3.jpg", "/api/image/" + video + "/3.jpg", "/api/image/" + camera + "/-1.jpg",
           "/view/../../CMakeLists.txt", "/view/%2e%2e/%2e%2e/CMakeLists.txt", "/view/..%5C..%5CREADME.md",
           "/view//etc/passwd", "/view/main.js%00.html", "/api/frames/../../" + video})
    EXPECT_EQ(client.Get(path.c_str())->status, 404) << path;
  const auto page = client.Get("/view/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  // Only the owner: without the cookie, or through a foreign Host, nothing but the page.
  httplib::Client stranger("127.0.0.1", port);
  for (const std::string& path :
       std::vector<std::string>{"/api/trial", "/api/frames?from=10&to=19", "/api/image/" + camera + "/3.jpg"}) {
    EXPECT_EQ(stranger.Get(path.c_str())->status, 403) << path;
    EXPECT_EQ(
        stranger.Get(path.c_str(), {{"Cookie", "mvtrack_token_" + std::to_string(port) + "=" + NewAccessToken()}})
            ->status,
        403);
    EXPECT_EQ(client.Get(path.c_str(), {{"Host", "rebound.example:" + std::to_string(port)}})->status, 403) << path;
    EXPECT_EQ(client.Get(path.c_str(), {{"Sec-Fetch-Site", "same-site"}})->status, 403) << path;
    const auto ok = client.Get(path.c_str());
    EXPECT_EQ(ok->status, 200) << path;
    EXPECT_FALSE(test::HasCorsHeader(*ok));
  }
  EXPECT_EQ(stranger.Get("/view/")->status, 200);
  EXPECT_EQ(client.Options("/api/frames?from=1&to=2")->status, 405);
  server.Stop();
  thread.join();
}

TEST_F(ViewerAppTest, DetectionsBeyondTheVideoAreReportedAndShownOverAPlaceholder) {
  // A detections file 30 frames longer than the 60-frame videos (another recording's, say).
  const std::string camera = trial_.cameras[0].name();
  CameraDetections detections = ReadTsdDetections(layout_.DetectionsPath(camera));
  ASSERT_EQ(detections.frames.size(), 60u);
  detections.frames.resize(90);
  detections.frames[80].push_back({detections.InternClass("plate"), 100.0, 100.0, 20.0, 20.0, 0.9});
  WriteTsdDetections(layout_.DetectionsPath(camera), detections);
  ViewerApp app(config_, DiscoverTrial(layout_.dir), ViewerOptions{});
  EXPECT_EQ(app.data().num_frames(), 90);  // the timeline covers the detections
  const Json& summary = app.summary();
  EXPECT_EQ(summary["cameras"][0]["video_frames"], 60);
  ASSERT_EQ(summary["warnings"].size(), 1u);
  EXPECT_EQ(summary["warnings"][0], camera + ": the detections have 90 frames, its video 60 (frames 60-89 have no picture)");
  EXPECT_EQ(Json::parse(app.data().FramesJson(80, 80))[0]["det"][0].size(), 1u);
  // Frames after the video's end: a picture that says so; after the timeline: 404.
  EXPECT_EQ(app.FrameJpeg(camera, 75),
            app.frame_source(0).PlaceholderJpeg("frame 75: after the end of the video (60 frames)"));
  EXPECT_NE(app.FrameJpeg(camera, 59), app.FrameJpeg(camera, 60));
  EXPECT_THROW(app.FrameJpeg(camera, 90), NotFoundError);
  EXPECT_EQ(app.frame_source(0).stats().unreadable, 0);
}

TEST_F(ViewerAppTest, AVideoThatDoesNotOpenShowsTheCanvasAndTheOthersTheirVideos) {
  const std::string camera = trial_.cameras[1].name();
  const auto video = layout_.VideoPath(camera);
  std::ofstream(video, std::ios::trunc) << "not a video";
  ViewerApp app(config_, DiscoverTrial(layout_.dir), ViewerOptions{});
  const Json& summary = app.summary();
  EXPECT_FALSE(summary["cameras"][1]["video"].get<bool>());
  EXPECT_TRUE(summary["cameras"][0]["video"].get<bool>());
  ASSERT_EQ(summary["warnings"].size(), 1u);
  EXPECT_EQ(summary["warnings"][0], camera + ": " + video.string() + ": cannot open the video (showing the canvas)");
  EXPECT_EQ(app.FrameJpeg(camera, 0), app.FrameJpeg(camera, 59));  // the canvas
  EXPECT_NE(app.FrameJpeg(trial_.cameras[0].name(), 0), app.FrameJpeg(trial_.cameras[0].name(), 59));
}

TEST_F(ViewerAppTest, RefusesAVideoThatLinksOutOfTheTrial) {
  const auto outside = TempDir("outside");
  const auto video = layout_.VideoPath(trial_.cameras[0].name());
  std::filesystem::rename(video, outside / "video.mp4");
  std::filesystem::create_symlink(outside / "video.mp4", video);
  EXPECT_THROW(ViewerApp(config_, DiscoverTrial(layout_.dir), ViewerOptions{}), NotFoundError);
  std::filesystem::remove_all(outside);
}

}  // namespace
}  // namespace mvtrack
