// API tests of `mvtrack annotate`: a simulated trial with exact clicks, the server on a free
// port in-process, called with httplib::Client.

#include "mvtrack/ui/annotate_server.h"

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "mvtrack/io/annotations.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/simulation/video_renderer.h"
#include "mvtrack/ui/annotate_session.h"
#include "mvtrack/ui/annotate_transfer.h"
#include "mvtrack/util/file_util.h"

// After Eigen: httplib's system headers define macros that break Eigen when they come first.
#include "mvtrack/ui/web_test_util.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

// A simulated trial of `duration_s` (seed 5) written to `dir` as s900t01.
SimulatedTrial SimulateInto(const RigConfig& config, const fs::path& dir, double duration_s, double click_noise_px,
                            TrialFiles* layout) {
  fs::remove_all(dir);
  SimulationOptions options = ReadSimulationOptions(config, "");
  options.duration_s = duration_s;
  options.seed = 5;
  options.annotation_click_noise_px = click_noise_px;
  SimulatedTrial trial = SimulateTrial(config, options);
  layout->dir = dir;
  layout->prefix = TrialPrefix(900, 1);
  WriteSimulatedTrial(trial, *layout);
  return trial;
}

TrialFiles SimulateExactTrial(const fs::path& dir) {
  TrialFiles layout;
  SimulateInto(BuiltinTsdConfig(), dir, 1.0, 0.0, &layout);
  return DiscoverTrial(dir);
}

class AnnotateServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mvtrack_annotate_test_" + std::to_string(::getpid()));
    trial_ = SimulateExactTrial(dir_);
    original_ = ReadImageAnnotations(*trial_.annotations);
    StartServer();
  }
  void TearDown() override {
    StopServer();
    fs::remove_all(dir_);
  }
  void StartServer() {
    session_ = std::make_unique<AnnotateSession>(BuiltinTsdConfig(), DiscoverTrial(dir_), AnnotateSessionOptions{});
    WebServerOptions options;
    options.max_body_bytes = 4096;
    server_ = std::make_unique<WebServer>(options);
    AddAnnotateRoutes(*server_, *session_);
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Run(false); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_default_headers(test::OwnerHeaders(*server_));
  }
  void StopServer() {
    server_->Stop();
    thread_.join();
    server_.reset();
    session_.reset();
  }
  Json Put(const std::string& path, const Json& body, int expected_status = 200) {
    auto response = client_->Put(path.c_str(), body.dump(), "application/json");
    EXPECT_TRUE(response);
    EXPECT_EQ(response->status, expected_status) << response->body;
    return Json::parse(response->body);
  }

  fs::path dir_;
  TrialFiles trial_;
  ImageAnnotations original_;
  std::unique_ptr<AnnotateSession> session_;
  std::unique_ptr<WebServer> server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;  // the owner: access cookie and Origin
};

TEST_F(AnnotateServerTest, ServesThePageTrialInfoAndImages) {
  auto page = client_->Get("/annotate/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<title>mvtrack annotate</title>"), std::string::npos);
  EXPECT_EQ(client_->Get("/annotate/app.js")->get_header_value("Content-Type").rfind("text/javascript", 0), 0u);

  const Json session = Json::parse(client_->Get("/api/session")->body);
  EXPECT_EQ(session["trial"], "s900t01");
  ASSERT_EQ(session["cameras"].size(), 6u);
  EXPECT_EQ(session["cameras"][0]["name"], "table-side");
  EXPECT_EQ(session["cameras"][0]["points"].size(), 9u);  // 4 table, 4 counter, origin
  EXPECT_EQ(session["landmarks"][0]["group"], "table");
  // The simulated clicks were loaded: the same pixels as in the file.
  const auto& first = original_.cameras[0].points[0];
  ASSERT_TRUE(first.pixel);
  EXPECT_DOUBLE_EQ(session["cameras"][0]["points"][0]["pixel"][0].get<double>(), first.pixel->x());

  auto png = client_->Get("/api/image/back.png");
  ASSERT_TRUE(png);
  EXPECT_EQ(png->status, 200);
  ASSERT_GT(png->body.size(), 24u);
  EXPECT_EQ(png->body.substr(1, 3), "PNG");
  const auto be32 = [&](size_t at) {
    return (static_cast<unsigned char>(png->body[at]) << 24) | (static_cast<unsigned char>(png->body[at + 1]) << 16) |
           (static_cast<unsigned char>(png->body[at + 2]) << 8) | static_cast<unsigned char>(png->body[at + 3]);
  };
  EXPECT_EQ(be32(16), 1280);  // IHDR width, height
  EXPECT_EQ(be32(20), 720);
  EXPECT_EQ(client_->Get("/api/image/nocamera.png")->status, 404);
}

TEST_F(AnnotateServerTest, RefusesPathsOutsideTheApp) {
  const std::string annotations = trial_.AnnotationsPath().filename().string();
  for (const std::string& path : std::vector<std::string>{
           "/api/image/..%2F..%2Fetc%2Fpasswd.png", "/api/image/../../etc/passwd.png", "/api/image/%2e%2e%2fback.png",
           "/api/image/%2Fetc%2Fpasswd.png", "/api/image//etc/passwd.png", "/api/image/back%00.png",
           "/api/image/back.png%00.png", "/api/image/..%5C..%5Cetc%5Cpasswd.png", "/api/image/%2e%2e.png",
           "/api/image/" + annotations, "/api/image/..%2F" + annotations + ".png", "/annotate/../../CMakeLists.txt",
           "/annotate/%2e%2e/%2e%2e/CMakeLists.txt", "/annotate/%2E%2E%2F%2E%2E%2Fetc%2Fpasswd",
           "/annotate/..%5C..%5CCMakeLists.txt", "/annotate//etc/passwd", "/annotate/app.js%00.html",
           "/common/../annotate_server.cc", "/common/%2e%2e/%2e%2e/README.md"}) {
    auto response = client_->Get(path.c_str());
    ASSERT_TRUE(response) << path;
    EXPECT_EQ(response->status, 404) << path;
    EXPECT_EQ(response->body.find("secret"), std::string::npos);
  }
  // Names in request bodies are looked up in the rig config, never used as paths.
  for (const char* camera : {"../back", "/etc/passwd", "back\\..", "..", "back/../back"})
    Put("/api/point", {{"camera", camera}, {"group", "table"}, {"point", "ul"}, {"state", "todo"}}, 404);
  Put("/api/point", {{"camera", std::string("back\0", 5)}, {"group", "table"}, {"point", "ul"}, {"state", "todo"}},
      404);
  Put("/api/camera", {{"camera", "../../etc"}, {"skipped", true}}, 404);
}

TEST_F(AnnotateServerTest, OnlyTheOwnerMayReadOrChangeTheAnnotations) {
  const fs::path file = trial_.AnnotationsPath();
  const std::string before = ReadFileToString(file);
  httplib::Client stranger("127.0.0.1", port_);
  const Json point = {{"camera", "back"}, {"group", "table"}, {"point", "ul"}, {"state", "invisible"}};
  EXPECT_EQ(stranger.Get("/api/session")->status, 403);
  EXPECT_EQ(stranger.Get("/api/image/back.png")->status, 403);
  EXPECT_EQ(stranger.Put("/api/point", point.dump(), "application/json")->status, 403);
  EXPECT_EQ(stranger.Post("/api/save", "{}", "application/json")->status, 403);
  const httplib::Headers foreign = {{"Cookie", server_->CookieHeader()}, {"Origin", "http://127.0.0.1:1"}};
  EXPECT_EQ(stranger.Put("/api/point", foreign, point.dump(), "application/json")->status, 403);
  EXPECT_EQ(stranger.Put("/api/camera", foreign, R"({"camera": "back", "skipped": true})", "application/json")->status,
            403);
  EXPECT_EQ(stranger.Post("/api/save", foreign, "{}", "application/json")->status, 403);
  EXPECT_EQ(
      stranger
          .Get("/api/session", {{"Cookie", server_->CookieHeader()}, {"Host", "evil.example:" + std::to_string(port_)}})
          ->status,
      403);
  EXPECT_EQ(ReadFileToString(file), before);
  EXPECT_FALSE(fs::exists(session_->SideFilePath()));  // nothing was saved
  EXPECT_EQ(stranger.Get("/annotate/")->status, 200);  // the page itself is no secret
  // The owner: the same change goes through.
  Put("/api/point", point);
  EXPECT_NE(ReadFileToString(file), before);
}

TEST_F(AnnotateServerTest, RefusesAVideoThatLinksOutOfTheTrial) {
  const fs::path outside = dir_.string() + "_outside";
  fs::create_directories(outside);
  std::ofstream(outside / "video.mp4") << "not the trial's";
  fs::create_symlink(outside / "video.mp4", trial_.VideoPath("back"));
  EXPECT_THROW(AnnotateSession(BuiltinTsdConfig(), DiscoverTrial(dir_), AnnotateSessionOptions{}), NotFoundError);
  fs::remove(trial_.VideoPath("back"));
  fs::remove_all(outside);
}

TEST_F(AnnotateServerTest, ChangesAreSavedAtOnceAndSurviveARestart) {
  const fs::path file = trial_.AnnotationsPath();
  Json result = Put("/api/point", {{"camera", "back"}, {"group", "table"}, {"point", "ul"}, {"state", "placed"},
                                   {"pixel", {100.25, 200.5}}, {"review", true}});
  EXPECT_EQ(result["saved"]["annotations_path"], file.string());
  Put("/api/point", {{"camera", "back"}, {"group", "table"}, {"point", "ur"}, {"state", "invisible"}});
  Put("/api/point", {{"camera", "back"}, {"group", "table"}, {"point", "lr"}, {"state", "todo"}});
  Put("/api/camera", {{"camera", "front"}, {"skipped", true}});

  const ImageAnnotations written = ReadImageAnnotations(file);
  EXPECT_EQ(written.Find("front"), nullptr);  // skipped: left out of the file
  ASSERT_NE(written.Find("back"), nullptr);
  const auto& back = written.Find("back")->points;
  EXPECT_EQ(back[0].group, "table");
  ASSERT_TRUE(back[0].pixel);
  EXPECT_DOUBLE_EQ(back[0].pixel->x(), 100.25);
  EXPECT_DOUBLE_EQ(back[0].pixel->y(), 200.5);
  EXPECT_FALSE(back[1].pixel);
  EXPECT_FALSE(back[2].pixel);
  EXPECT_EQ(written.Find("table-side")->NumAnnotated(), original_.Find("table-side")->NumAnnotated());

  StopServer();
  StartServer();  // a new process would see the same
  const Json session = Json::parse(client_->Get("/api/session")->body);
  const Json& back_json = session["cameras"][2];
  ASSERT_EQ(back_json["name"], "back");
  EXPECT_EQ(back_json["points"][0]["state"], "placed");
  EXPECT_EQ(back_json["points"][0]["review"], true);
  EXPECT_EQ(back_json["points"][1]["state"], "invisible");
  EXPECT_EQ(back_json["points"][2]["state"], "todo");
  EXPECT_EQ(session["cameras"][5]["skipped"], true);
}

TEST_F(AnnotateServerTest, SolveFromExactClicksReprojectsThemAndShowsABadClick) {
  auto response = client_->Post("/api/solve", "{}", "application/json");
  ASSERT_TRUE(response);
  ASSERT_EQ(response->status, 200) << response->body;
  Json solve = Json::parse(response->body);
  EXPECT_TRUE(solve["accepted"].get<bool>());
  // Not 0: the Gaussian priors on the table and counter offsets pull them slightly towards 0.
  EXPECT_LT(solve["rms_px"].get<double>(), 0.1);
  int num_points = 0;
  for (const auto& camera : original_.cameras) num_points += camera.NumAnnotated();
  EXPECT_EQ(solve["num_points"], num_points);
  const Json& table_side = solve["cameras"][0];
  EXPECT_TRUE(table_side["solved"].get<bool>());
  ASSERT_EQ(table_side["landmarks"].size(), 9u);  // every landmark reprojected, clicked or not
  const auto& clicked = *original_.cameras[0].points[0].pixel;
  EXPECT_NEAR(table_side["landmarks"][0]["pixel"][0].get<double>(), clicked.x(), 0.1);
  EXPECT_NEAR(table_side["landmarks"][0]["pixel"][1].get<double>(), clicked.y(), 0.1);

  // A click 25 px off: its residual stands out in its camera.
  Put("/api/point", {{"camera", "table-side"}, {"group", "table"}, {"point", "ul"}, {"state", "placed"},
                     {"pixel", {clicked.x() + 25.0, clicked.y()}}});
  solve = Json::parse(client_->Post("/api/solve", "{}", "application/json")->body);
  const Json& points = solve["cameras"][0]["points"];
  double worst = 0.0;
  std::string worst_name;
  for (const auto& p : points)
    if (p["residual_px"].get<double>() > worst) {
      worst = p["residual_px"].get<double>();
      worst_name = p["group"].get<std::string>() + "/" + p["point"].get<std::string>();
    }
  EXPECT_EQ(worst_name, "table/ul");
  EXPECT_GT(worst, 8.0);
  EXPECT_GT(solve["rms_px"].get<double>(), 1.0);
}

TEST_F(AnnotateServerTest, BadRequestsAreRefusedWithTheirReason) {
  auto bad_json = client_->Put("/api/point", "{camera: back", "application/json");
  EXPECT_EQ(bad_json->status, 400);
  Json error = Put("/api/point", {{"camera", "back"}, {"group", "table"}, {"point", "ul"}, {"state", "lost"}}, 400);
  EXPECT_NE(error["error"].get<std::string>().find("state"), std::string::npos);
  error = Put("/api/point", {{"camera", "back"}, {"group", "table"}, {"point", "ul"}, {"state", "placed"},
                             {"pixel", {1281.0, 10.0}}}, 400);
  EXPECT_EQ(error["error"], "pixel: (1281.0, 10.0) is outside the 1280x720 image");
  Put("/api/point", {{"camera", "back"}, {"group", "table"}, {"point", "ul"}, {"state", "placed"}, {"pixel", "1,2"}}, 400);
  Put("/api/point", {{"camera", "back"}, {"group", "table"}, {"point", "ul"}, {"state", "placed"}}, 400);
  Put("/api/point", {{"camera", "nowhere"}, {"group", "table"}, {"point", "ul"}, {"state", "todo"}}, 404);
  Put("/api/point", {{"camera", "back"}, {"group", "sofa"}, {"point", "ul"}, {"state", "todo"}}, 404);
  Put("/api/camera", {{"camera", "back"}, {"skipped", "yes"}}, 400);
  auto big = client_->Put("/api/point", std::string(5000, ' ') + "{}", "application/json");
  EXPECT_EQ(big->status, 413);
  // None of it reached the file.
  const ImageAnnotations unchanged = ReadImageAnnotations(trial_.AnnotationsPath());
  EXPECT_EQ(unchanged.Find("back")->points[0].pixel, original_.Find("back")->points[0].pixel);
}

// A texture of random grey rectangles: plenty of corners for ORB.
ImageBgr8 RandomTexture(int width, int height, int seed) {
  ImageBgr8 image{width, height, std::vector<std::uint8_t>(static_cast<size_t>(width) * height * 3, 90)};
  std::mt19937 rng(seed);
  for (int k = 0; k < 600; ++k) {
    const int x0 = rng() % width, y0 = rng() % height, w = 8 + rng() % 60, h = 8 + rng() % 60;
    const std::uint8_t grey = static_cast<std::uint8_t>(rng() % 256);
    for (int y = y0; y < std::min(height, y0 + h); ++y)
      for (int x = x0; x < std::min(width, x0 + w); ++x)
        for (int c = 0; c < 3; ++c) image.bgr[(static_cast<size_t>(y) * width + x) * 3 + c] = grey;
  }
  return image;
}

ImageBgr8 Shifted(const ImageBgr8& image, int dx, int dy) {
  ImageBgr8 out{image.width, image.height, std::vector<std::uint8_t>(image.bgr.size(), 90)};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const int sx = x - dx, sy = y - dy;
      if (sx < 0 || sy < 0 || sx >= image.width || sy >= image.height) continue;
      for (int c = 0; c < 3; ++c)
        out.bgr[(static_cast<size_t>(y) * image.width + x) * 3 + c] = image.bgr[(static_cast<size_t>(sy) * image.width + sx) * 3 + c];
    }
  return out;
}

TEST(AnnotateTransfer, TakesOverCarriesOrRefusesByTheImageRegistration) {
  const ImageBgr8 before = RandomTexture(640, 360, 1);
  CameraAnnotations clicks{"cam", {{"table", "ul", Eigen::Vector2d(200.0, 150.0)},
                                   {"table", "ur", Eigen::Vector2d(420.5, 160.25)},
                                   {"origin", "ul", std::nullopt}}};
  const ImageTransferOptions options;

  const CameraTransfer same = TransferCameraAnnotations(clicks, before, before, options);
  EXPECT_EQ(same.outcome, TransferOutcome::kTakenOver) << same.detail;
  EXPECT_EQ(same.num_points, 2);
  EXPECT_EQ(*same.points.points[1].pixel, Eigen::Vector2d(420.5, 160.25));  // unchanged, bit for bit
  EXPECT_FALSE(same.points.points[2].pixel);

  const CameraTransfer moved = TransferCameraAnnotations(clicks, before, Shifted(before, 7, -4), options);
  EXPECT_EQ(moved.outcome, TransferOutcome::kCarried) << moved.detail;
  EXPECT_NEAR(moved.max_shift_px, std::hypot(7.0, 4.0), 0.3);
  EXPECT_NEAR(moved.points.points[0].pixel->x(), 207.0, 0.3);
  EXPECT_NEAR(moved.points.points[0].pixel->y(), 146.0, 0.3);

  const CameraTransfer other = TransferCameraAnnotations(clicks, before, RandomTexture(640, 360, 2), options);
  EXPECT_EQ(other.outcome, TransferOutcome::kNotTransferred) << other.detail;
  EXPECT_TRUE(other.points.points.empty());
  const CameraTransfer resized = TransferCameraAnnotations(clicks, before, RandomTexture(320, 180, 1), options);
  EXPECT_EQ(resized.outcome, TransferOutcome::kNotTransferred);
  EXPECT_NE(resized.detail.find("sizes differ"), std::string::npos);
}

// A head camera (preset tsd-pov) is clicked in single video frames: the session offers evenly
// spread frames besides those already clicked, shows each frame's own picture, and saves every
// frame's clicks under the camera with their frame.
TEST(AnnotateMovingCamera, OffersVideoFramesAndKeepsEachFramesClicks) {
  const fs::path dir = fs::temp_directory_path() / ("mvtrack_annotate_pov_" + std::to_string(::getpid()));
  const RigConfig config = LoadRigConfigOrDefault(fs::path("tsd-pov"));
  TrialFiles layout;
  const SimulatedTrial trial = SimulateInto(config, dir, 4.0, 1.0, &layout);
  VideoRenderOptions render;
  render.scale = 0.25;
  RenderSimulatedVideos(trial, SyntheticClassColours(config.scene), layout, render);
  const ImageAnnotations simulated = ReadImageAnnotations(*DiscoverTrial(dir).annotations);
  const CameraAnnotations* pov_clicks = simulated.Find("pov");
  ASSERT_NE(pov_clicks, nullptr);
  std::set<int> clicked;
  for (const PointAnnotation& p : pov_clicks->points) clicked.insert(p.frame);
  ASSERT_GE(clicked.size(), 3u);
  EXPECT_EQ(clicked.count(-1), 0u);

  AnnotateSessionOptions session_options;
  session_options.moving_camera_frames = 3;  // 120 frames: 30, 60, 90
  AnnotateSession session(config, DiscoverTrial(dir), session_options);
  std::set<int> offered = clicked;
  offered.insert({30, 60, 90});
  std::set<int> shown;
  const Json state = session.StateJson();
  for (const Json& camera : state["cameras"]) {
    if (camera["camera"] != "pov") continue;
    const int frame = camera["frame"].get<int>();
    shown.insert(frame);
    EXPECT_EQ(camera["name"], fmt::format("pov@{}", frame));
    // The simulated clicks are loaded into their frame's picture.
    int placed = 0;
    for (const Json& p : camera["points"]) placed += p["state"] == "placed";
    if (clicked.count(frame)) {
      EXPECT_GE(placed, 4) << frame;
    }
  }
  EXPECT_EQ(shown, offered);
  EXPECT_NE(session.ImagePng("pov@30"), session.ImagePng("pov@90"));  // each frame its own picture
  EXPECT_THROW(session.ImagePng("pov@31"), NotFoundError);
  {  // ... and the page can ask for it (the name is URL-encoded there)
    WebServer server(WebServerOptions{});
    AddAnnotateRoutes(server, session);
    const int port = server.Bind();
    std::thread thread([&] { server.Run(false); });
    httplib::Client client("127.0.0.1", port);
    client.set_default_headers(test::OwnerHeaders(server));
    const auto image = client.Get("/api/image/pov%4030.png");
    ASSERT_TRUE(image);
    EXPECT_EQ(image->status, 200);
    EXPECT_EQ(image->body, session.ImagePng("pov@30"));
    EXPECT_EQ(client.Get("/api/image/pov%40x.png")->status, 404);
    EXPECT_EQ(client.Get("/api/image/pov%4031.png")->status, 404);
    server.Stop();
    thread.join();
  }

  const LandmarkGroup& group = config.scene.landmarks.front();
  session.SetPoint({{"camera", "pov@60"}, {"group", group.name}, {"point", group.points.front().name},
                    {"state", "placed"}, {"pixel", {100.0, 120.0}}});
  const ImageAnnotations saved = ReadImageAnnotations(*DiscoverTrial(dir).annotations);
  const CameraAnnotations* pov = saved.Find("pov");
  ASSERT_NE(pov, nullptr);
  std::set<int> saved_frames;
  for (const PointAnnotation& p : pov->points)
    if (p.pixel) saved_frames.insert(p.frame);
  std::set<int> expected = clicked;
  expected.insert(60);
  EXPECT_EQ(saved_frames, expected);
  const auto at_60 = std::find_if(pov->points.begin(), pov->points.end(), [&](const PointAnnotation& p) {
    return p.frame == 60 && p.pixel && p.group == group.name && p.point == group.points.front().name;
  });
  ASSERT_NE(at_60, pov->points.end());
  EXPECT_EQ(*at_60->pixel, Eigen::Vector2d(100.0, 120.0));
  // The stationary cameras' clicks are untouched.
  EXPECT_EQ(saved.Find(config.scene.cameras.front().name)->NumAnnotated(),
            simulated.Find(config.scene.cameras.front().name)->NumAnnotated());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mvtrack
