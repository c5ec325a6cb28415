#include "mvtrack/plotting/trajectory_plot.h"

#include <cairo.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "mvtrack/plotting/palette.h"
#include "mvtrack/plotting/synthetic_trial_test_util.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

struct Pixel {
  int r, g, b;
};

// A PNG read back with Cairo (ARGB32, premultiplied; the plots are opaque).
class PngImage {
 public:
  explicit PngImage(const fs::path& path) : surface_(cairo_image_surface_create_from_png(path.c_str())) {}
  ~PngImage() { cairo_surface_destroy(surface_); }
  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  Pixel At(int x, int y) const {
    cairo_surface_flush(surface_);
    const unsigned char* row = cairo_image_surface_get_data(surface_) + y * cairo_image_surface_get_stride(surface_);
    const uint32_t argb = reinterpret_cast<const uint32_t*>(row)[x];
    return {static_cast<int>((argb >> 16) & 0xff), static_cast<int>((argb >> 8) & 0xff), static_cast<int>(argb & 0xff)};
  }
  // Smallest colour distance (max over channels) to `colour` in a (2r+1)² window.
  int NearestDistance(const Eigen::Vector2d& pixel, const Rgb& colour, int r = 2) const {
    int best = 255;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int x = static_cast<int>(std::lround(pixel.x())) + dx, y = static_cast<int>(std::lround(pixel.y())) + dy;
        if (x < 0 || y < 0 || x >= width() || y >= height()) continue;
        const Pixel p = At(x, y);
        const int d = std::max({std::abs(p.r - static_cast<int>(std::lround(colour.r * 255))),
                                std::abs(p.g - static_cast<int>(std::lround(colour.g * 255))),
                                std::abs(p.b - static_cast<int>(std::lround(colour.b * 255)))});
        best = std::min(best, d);
      }
    return best;
  }
  // Pixels in a rectangle (pixel coordinates) that are not white.
  int CountNonWhite(int x0, int y0, int x1, int y1) const {
    int n = 0;
    for (int y = std::max(0, y0); y < std::min(height(), y1); ++y)
      for (int x = std::max(0, x0); x < std::min(width(), x1); ++x) {
        const Pixel p = At(x, y);
        n += (p.r < 250 || p.g < 250 || p.b < 250) ? 1 : 0;
      }
    return n;
  }

 private:
  cairo_surface_t* surface_;
};

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = BuiltinTsdConfig();
    cameras_ = test::CamerasFromInitialPoses(config_.scene);
    dir_ = fs::path(::testing::TempDir()) / ("mvtrack_plot_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    options_.width_px = 1200;
    options_.height_px = 900;
    options_.scale = 1.5;
    options_.trial_name = "s999t01";
  }
  // A tracklet moving straight along y = 1.0 from x = -1.2 to 0.8 with a small covariance.
  Tracklet StraightTrack(const std::string& class_name) const {
    Tracklet t{7, class_name, {}};
    for (int f = 0; f <= 100; ++f) {
      TrajectoryPoint p;
      p.frame = f;
      p.position_in_world = Eigen::Vector3d(-1.2 + 0.02 * f, 1.0, 0.9);
      p.covariance_m2 = Eigen::Matrix3d::Identity() * 1e-4;
      t.points.push_back(p);
    }
    return t;
  }
  Rgb ColourOf(const std::string& class_name) const {
    return StyleColour(config_.scene.TrackedClassIndex(class_name));
  }

  RigConfig config_;
  std::vector<Camera> cameras_;
  fs::path dir_;
  PlotOptions options_;
};

TEST_F(PlotTest, PngHasRequestedSizeAndTrackPixels) {
  const std::vector<Tracklet> tracklets = {StraightTrack("milk")};
  const fs::path png = dir_ / "t.png";
  PlotTrajectories(config_.scene, cameras_, nullptr, tracklets, nullptr, options_, png);
  PngImage image(png);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image.width(), 1200);
  EXPECT_EQ(image.height(), 900);
  const PlotLayout layout = ComputePlotLayout({config_.scene, cameras_, nullptr, tracklets, nullptr}, options_,
                                              PlotKind::kTrajectories);
  // On the path (away from grid lines and the end marker): the class colour, opaque.
  const Eigen::Vector2d on_path = layout.PixelFromWorld({-0.37, 1.0});
  EXPECT_LE(image.NearestDistance(on_path, ColourOf("milk")), 12);
  // Half a metre off the path there is no trace of it.
  const Eigen::Vector2d off_path = layout.PixelFromWorld({-0.37, 1.5});
  EXPECT_GT(image.NearestDistance(off_path, ColourOf("milk")), 60);
  // Only the final file exists: no temporary left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(PlotTest, UncertainPartsFade) {
  Tracklet t = StraightTrack("milk");
  for (auto& p : t.points) p.covariance_m2 = Eigen::Matrix3d::Identity() * (0.5 * 0.5);  // σ = 50 cm
  const std::vector<Tracklet> tracklets = {t};
  const fs::path png = dir_ / "faint.png";
  PlotTrajectories(config_.scene, cameras_, nullptr, tracklets, nullptr, options_, png);
  PngImage image(png);
  const PlotLayout layout = ComputePlotLayout({config_.scene, cameras_, nullptr, tracklets, nullptr}, options_,
                                              PlotKind::kTrajectories);
  const Eigen::Vector2d on_path = layout.PixelFromWorld({-0.37, 1.0});
  // Drawn (not white) but far from the opaque colour.
  EXPECT_GT(image.CountNonWhite(static_cast<int>(on_path.x()) - 1, static_cast<int>(on_path.y()) - 2,
                                static_cast<int>(on_path.x()) + 2, static_cast<int>(on_path.y()) + 3), 0);
  EXPECT_GT(image.NearestDistance(on_path, ColourOf("milk")), 100);
}

TEST_F(PlotTest, AlphaFromCovarianceIsMonotonic) {
  auto alpha = [&](double sigma) { return AlphaFromCovariance(Eigen::Matrix3d::Identity() * sigma * sigma, options_); };
  EXPECT_DOUBLE_EQ(alpha(0.005), 1.0);
  EXPECT_DOUBLE_EQ(alpha(1.0), options_.min_alpha);
  const double mid = alpha(std::sqrt(options_.sigma_opaque_m * options_.sigma_faint_m));
  EXPECT_NEAR(mid, 0.5 * (1.0 + options_.min_alpha), 1e-9);  // log-linear: halfway at the geometric mean
  EXPECT_GT(alpha(0.05), alpha(0.1));
}

TEST_F(PlotTest, LegendDoesNotCoverData) {
  // Every tracked class present: the longest legend.
  std::vector<Tracklet> tracklets;
  for (const auto& c : config_.scene.TrackedClasses()) {
    Tracklet t = StraightTrack(c.name);
    t.id = static_cast<int>(tracklets.size());
    tracklets.push_back(t);
  }
  for (const PlotKind kind : {PlotKind::kTrajectories, PlotKind::kFinalPositions}) {
    const PlotLayout layout = ComputePlotLayout({config_.scene, cameras_, nullptr, tracklets, nullptr}, options_, kind);
    EXPECT_FALSE(layout.legend_pt.Overlaps(layout.axes_pt));
    EXPECT_GE(layout.legend_pt.x0, layout.axes_pt.x1);
    EXPECT_LE(layout.legend_pt.x1, layout.width_pt);
    EXPECT_LE(layout.legend_pt.y1, layout.height_pt);
    EXPECT_GT(layout.axes_pt.width(), 0.5 * layout.width_pt);
    // Equal scale: one metre is as long in x as in y, and every camera is in view.
    EXPECT_NEAR((layout.x_max_m - layout.x_min_m) * layout.pt_per_m, layout.axes_pt.width(), 1e-6);
    EXPECT_NEAR((layout.y_max_m - layout.y_min_m) * layout.pt_per_m, layout.axes_pt.height(), 1e-6);
    for (const auto& camera : cameras_)
      EXPECT_TRUE(layout.axes_pt.Contains(layout.PointFromWorld(camera.centre_in_world().head<2>()).x(),
                                          layout.PointFromWorld(camera.centre_in_world().head<2>()).y()));
  }
  const fs::path png = dir_ / "all.png";
  PlotTrajectories(config_.scene, cameras_, nullptr, tracklets, nullptr, options_, png);
  PngImage image(png);
  const PlotLayout layout = ComputePlotLayout({config_.scene, cameras_, nullptr, tracklets, nullptr}, options_,
                                              PlotKind::kTrajectories);
  // The legend is drawn where the layout says.
  const PlotRect& l = layout.legend_pt;
  EXPECT_GT(image.CountNonWhite(static_cast<int>(l.x0 * layout.scale), static_cast<int>(l.y0 * layout.scale),
                                static_cast<int>(l.x1 * layout.scale), static_cast<int>(l.y1 * layout.scale)), 1000);
}

TEST_F(PlotTest, EmptyTrajectoriesStillShowLandmarks) {
  const std::vector<Tracklet> none;
  for (const char* name : {"empty.png", "empty.finalpositions.png"}) {
    const fs::path png = dir_ / name;
    if (std::string(name).find("final") == std::string::npos)
      PlotTrajectories(config_.scene, cameras_, nullptr, none, nullptr, options_, png);
    else
      PlotFinalPositions(config_.scene, cameras_, nullptr, none, nullptr, options_, png);
    PngImage image(png);
    ASSERT_TRUE(image.ok());
    const PlotLayout layout = ComputePlotLayout({config_.scene, cameras_, nullptr, none, nullptr}, options_,
                                                PlotKind::kTrajectories);
    // Inside the table outline: the landmark fill colour.
    EXPECT_LE(image.NearestDistance(layout.PixelFromWorld({0.6, -1.1}), Rgb{0.945, 0.937, 0.918}, 0), 3);
  }
}

TEST_F(PlotTest, OffsetsShiftLandmarks) {
  CameraPoses poses;
  poses.offsets.push_back({"table", 0.30, 0.0});
  const std::vector<Tracklet> none;
  const fs::path png = dir_ / "shifted.png";
  PlotTrajectories(config_.scene, cameras_, &poses, none, nullptr, options_, png);
  PngImage image(png);
  const PlotLayout layout = ComputePlotLayout({config_.scene, cameras_, &poses, none, nullptr}, options_,
                                              PlotKind::kTrajectories);
  const Rgb fill{0.945, 0.937, 0.918};
  EXPECT_LE(image.NearestDistance(layout.PixelFromWorld({1.38, -1.1}), fill, 0), 3);  // beyond the nominal edge 1.18
  EXPECT_GT(image.NearestDistance(layout.PixelFromWorld({0.5, -1.1}), fill, 0), 3);   // left of the shifted edge 0.68
}

TEST_F(PlotTest, SvgIsXmlWithClassNamesAsText) {
  test::SyntheticTrial trial = test::MakeSyntheticTrial(config_.scene, 6, 400, 3);
  const fs::path svg = dir_ / "t.svg";
  PlotTrajectories(config_.scene, cameras_, nullptr, trial.tracklets, &trial.truth, options_, svg);
  const std::string text = ReadFileToString(svg);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  for (const auto& t : trial.tracklets) EXPECT_NE(text.find(t.class_name), std::string::npos) << t.class_name;
  EXPECT_NE(text.find("table-side"), std::string::npos);
  EXPECT_NE(text.find("s999t01"), std::string::npos);
  EXPECT_THROW(PlotTrajectories(config_.scene, cameras_, nullptr, trial.tracklets, nullptr, options_, dir_ / "t.jpg"),
               OptionError);
}

TEST_F(PlotTest, FinalPositionsMarkEndsAndSummariseErrors) {
  test::SyntheticTrial trial = test::MakeSyntheticTrial(config_.scene, 10, 900, 5);
  const fs::path png = dir_ / "final.png";
  PlotFinalPositions(config_.scene, cameras_, nullptr, trial.tracklets, &trial.truth, options_, png);
  PngImage image(png);
  ASSERT_TRUE(image.ok());
  const PlotScene input{config_.scene, cameras_, nullptr, trial.tracklets, &trial.truth};
  const PlotLayout layout = ComputePlotLayout(input, options_, PlotKind::kFinalPositions);
  int checked = 0;
  for (const auto& t : trial.tracklets) {
    if (t.points.back().frame != 899) continue;
    // The marker's centre has the class colour (a ±1 px window: labels never cover markers).
    EXPECT_LE(image.NearestDistance(layout.PixelFromWorld(t.points.back().position_in_world.head<2>()),
                                    ColourOf(t.class_name), 1), 12) << t.class_name;
    ++checked;
  }
  EXPECT_EQ(checked, 10);
  EXPECT_FALSE(layout.legend_pt.Overlaps(layout.axes_pt));
}

TEST_F(PlotTest, BadOptionsAreRejected) {
  PlotOptions bad = options_;
  bad.sigma_faint_m = bad.sigma_opaque_m;
  const std::vector<Tracklet> none;
  EXPECT_THROW(PlotTrajectories(config_.scene, cameras_, nullptr, none, nullptr, bad, dir_ / "x.png"), OptionError);
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

// Writes the README example when MVTRACK_PLOT_EXAMPLE_DIR is set (scripts and docs use it);
// otherwise renders it to the test folder and checks it is a sensible size.
TEST_F(PlotTest, ExampleTrial) {
  const char* env = std::getenv("MVTRACK_PLOT_EXAMPLE_DIR");
  const fs::path out = env ? fs::path(env) : dir_;
  test::SyntheticTrial trial = test::MakeSyntheticTrial(config_.scene, 20, 5400, 11);
  PlotOptions options;
  options.trial_name = "simulated s001t01";
  PlotTrajectories(config_.scene, cameras_, nullptr, trial.tracklets, &trial.truth, options,
                   out / "trajectories_example.png");
  PlotFinalPositions(config_.scene, cameras_, nullptr, trial.tracklets, &trial.truth, options,
                     out / "finalpositions_example.png");
  PlotTrajectories(config_.scene, cameras_, nullptr, trial.tracklets, &trial.truth, options,
                   out / "trajectories_example.svg");
  EXPECT_LT(fs::file_size(out / "trajectories_example.png"), 600u * 1024u);
  EXPECT_LT(fs::file_size(out / "trajectories_example.svg"), 4u * 1024u * 1024u);
}

}  // namespace
}  // namespace mvtrack
