#include <cairo.h>

#include <sstream>

#include <gtest/gtest.h>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/plotting/palette.h"
#include "mvtrack/plotting/plot_internal.h"
#include "mvtrack/plotting/plot_options.h"

namespace mvtrack {
namespace {

// Every range check of PlotOptions names its key under the section it is read from, so the
// error points at the key's line in the rig config.
TEST(PlotOptions, OutOfRangeOptionNamesItsYamlLine) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"width_px", "10"},      {"height_px", "10"},         {"scale", "0"},
      {"margin_pt", "-1"},     {"font_size_pt", "0.5"},     {"line_width_pt", "0"},
      {"sigma_faint_m", "0.01"}, {"min_alpha", "2"},        {"extent_margin_m", "-1"},
      {"alive_tolerance_frames", "-1"}, {"ellipse_sigmas", "-1"}};
  for (const auto& [key, value] : bad) {
    std::istringstream in("cameras: [{name: a}]\nplotting:\n  show_truth: true\n  " + key + ": " + value + "\n");
    const RigConfig config = ReadRigConfig(in, "rig.yaml");
    try {
      config.Read<PlotOptions>();
      ADD_FAILURE() << key << ": no error";
    } catch (const OptionError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("rig.yaml:4: plotting." + key, 0), 0u) << e.what();
    }
  }
}

TEST(Palette, DistinctColoursForEveryTsdClass) {
  for (int i = 0; i < kPaletteSize; ++i)
    for (int j = i + 1; j < kPaletteSize; ++j) {
      const Rgb a = StyleColour(i), b = StyleColour(j);
      const double d = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
      EXPECT_GT(d, 0.08) << i << " vs " << j;
    }
  EXPECT_EQ(StyleMarker(0), MarkerShape::kCircle);
  EXPECT_EQ(StyleMarker(9), MarkerShape::kSquare);
  EXPECT_EQ(StyleMarker(26), MarkerShape::kDiamond);
}

TEST(Palette, ClassStylesFollowConfigIndex) {
  const RigConfig config = BuiltinTsdConfig();
  std::vector<Tracklet> tracklets = {{0, "plate", {}}, {1, "zebra", {}}, {2, "salt/sugar", {}}, {3, "aardvark", {}}};
  const auto styles = ClassStyles(config.scene, tracklets);
  EXPECT_EQ(styles.at("plate"), config.scene.TrackedClassIndex("plate"));
  EXPECT_EQ(styles.at("salt/sugar"), config.scene.TrackedClassIndex("salt/sugar"));
  const int n = static_cast<int>(config.scene.TrackedClasses().size());
  EXPECT_EQ(styles.at("aardvark"), n);  // unknown classes after the config's, in name order
  EXPECT_EQ(styles.at("zebra"), n + 1);
}

TEST(LabelPlacer, LabelsAtOneAnchorDoNotOverlap) {
  LabelPlacer placer({0, 0, 500, 500});
  std::vector<PlotRect> boxes;
  for (int i = 0; i < 12; ++i) boxes.push_back(placer.Place(250, 250, 40, 10, 4));
  for (size_t i = 0; i < boxes.size(); ++i) {
    EXPECT_TRUE(boxes[i].x0 >= 0 && boxes[i].x1 <= 500 && boxes[i].y0 >= 0 && boxes[i].y1 <= 500);
    for (size_t j = i + 1; j < boxes.size(); ++j) EXPECT_FALSE(boxes[i].Overlaps(boxes[j])) << i << " " << j;
  }
  // The first label goes right of its anchor, at the gap.
  EXPECT_DOUBLE_EQ(boxes[0].x0, 254.0);
}

TEST(FinalErrors, GreedyPerClassMatching) {
  PlotOptions options;
  std::vector<Tracklet> tracklets(3);
  tracklets[0] = {0, "plate", {{100, Eigen::Vector3d(1.02, 0, 0.75), Eigen::Matrix3d::Identity() * 1e-4, 3}}};
  tracklets[1] = {1, "plate", {{100, Eigen::Vector3d(0.0, 0.9, 0.75), Eigen::Matrix3d::Identity() * 1e-4, 3}}};
  tracklets[2] = {2, "cup-coffee", {{100, Eigen::Vector3d(5.0, 5.0, 0.75), Eigen::Matrix3d::Identity() * 1e-4, 3}}};
  std::vector<GroundTruthRow> truth = {
      {50, 10, "plate", Eigen::Vector3d(0.0, 0.0, 0.75), 3},  // superseded by frame 100
      {100, 10, "plate", Eigen::Vector3d(1.0, 0.0, 0.75), 3},
      {100, 11, "plate", Eigen::Vector3d(0.0, 1.0, 0.75), 3},
      {100, 12, "bread", Eigen::Vector3d(5.0, 5.0, 0.75), 3},  // no bread tracked
  };
  const FinalErrors errors =
      ComputeFinalErrors(FinalPositions(tracklets, options), truth, BuiltinTsdConfig().scene);
  ASSERT_EQ(errors.matches.size(), 2u);
  EXPECT_EQ(errors.true_final_in_world.size(), 3u);
  EXPECT_NEAR(errors.matches[0].error_m, 0.02, 1e-9);  // nearest pair first
  EXPECT_NEAR(errors.median_m, 0.06, 1e-9);
  EXPECT_NEAR(errors.max_m, 0.10, 1e-9);
}

}  // namespace
}  // namespace mvtrack

#include <filesystem>

#include "mvtrack/plotting/bar_chart.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

TEST(FinalErrors, TrueClassesMatchMergedTrackClasses) {
  // The truth says "salt" and "sugar"; the tracker reports the merged "salt/sugar".
  PlotOptions options;
  std::vector<Tracklet> tracklets(2);
  tracklets[0] = {0, "salt/sugar", {{100, Eigen::Vector3d(1.0, 0, 0.75), Eigen::Matrix3d::Identity() * 1e-4, 3}}};
  tracklets[1] = {1, "salt/sugar", {{100, Eigen::Vector3d(0.0, 1.0, 0.75), Eigen::Matrix3d::Identity() * 1e-4, 3}}};
  const std::vector<GroundTruthRow> truth = {{100, 1, "salt", Eigen::Vector3d(1.01, 0, 0.75), 3},
                                             {100, 2, "sugar", Eigen::Vector3d(0.0, 1.03, 0.75), 3}};
  const FinalErrors errors =
      ComputeFinalErrors(FinalPositions(tracklets, options), truth, BuiltinTsdConfig().scene);
  ASSERT_EQ(errors.matches.size(), 2u);
  EXPECT_NEAR(errors.max_m, 0.03, 1e-9);
}

TEST(ResidualChart, WritesPngAndSvgWithCameraNames) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "mvtrack_residual_chart";
  std::filesystem::create_directories(dir);
  const std::vector<CameraResidualBar> bars = {{"table-side", 1.2, 3.4, 7}, {"ceiling", 0.8, 1.9, 9}};
  PlotCalibrationResiduals(bars, 10.0, "s028t01 calibration residuals", 900, 500, 1.5, dir / "r.png");
  PlotCalibrationResiduals(bars, 10.0, "s028t01 calibration residuals", 900, 500, 1.5, dir / "r.svg");
  cairo_surface_t* png = cairo_image_surface_create_from_png((dir / "r.png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), 900);
  EXPECT_EQ(cairo_image_surface_get_height(png), 500);
  cairo_surface_destroy(png);
  const std::string svg = ReadFileToString(dir / "r.svg");
  EXPECT_NE(svg.find("table-side"), std::string::npos);
  EXPECT_NE(svg.find("threshold 10 px"), std::string::npos);
}

}  // namespace
}  // namespace mvtrack
