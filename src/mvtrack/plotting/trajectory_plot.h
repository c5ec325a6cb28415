#pragma once
// Top-down (x-y) plots of a trial, the published `*.3dtrajetories.png` and
// `*.3dtrajetories.finalpositions.png` (conventions.md §7; the paper's Figures 8b and 9):
// - PlotTrajectories: landmark groups outlined (shifted by the solved offsets), cameras
//   (a triangle along the viewing direction projected to the floor, a ringed dot for cameras
//   that look straight down), every tracklet's path in its class colour with opacity from
//   its covariance, ground truth dashed grey underneath, a legend right of the axes.
// - PlotFinalPositions: each tracklet's last position with its uncertainty ellipse and a
//   class label placed clear of the others (leader lines where moved); with ground truth, the
//   true final positions and an error summary.
// Both use metre axes at equal scale with ticks and grid and the same floor extent, so the
// two figures of a trial line up. The output format follows the extension: `.png` or `.svg`
// (same drawing code; the SVG also carries every label as text). Written atomically.

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/plotting/plot_options.h"

namespace mvtrack {

// A rectangle in points, y down (x0 < x1, y0 < y1).
struct PlotRect {
  double x0 = 0.0;
  double y0 = 0.0;
  double x1 = 0.0;
  double y1 = 0.0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  bool Overlaps(const PlotRect& other) const {
    return x0 < other.x1 && other.x0 < x1 && y0 < other.y1 && other.y0 < y1;
  }
  bool Contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

enum class PlotKind { kTrajectories, kFinalPositions };

// Where everything goes; the same layout the renderer uses.
struct PlotLayout {
  double width_pt = 0.0;
  double height_pt = 0.0;
  double scale = 1.0;  // PNG pixels per point
  PlotRect title_pt;
  PlotRect axes_pt;    // the data area (floor view)
  PlotRect legend_pt;  // right of the axes, never overlapping them
  double x_min_m = 0.0, x_max_m = 1.0, y_min_m = 0.0, y_max_m = 1.0;  // floor shown
  double pt_per_m = 1.0;                                               // equal in x and y

  // World x-y (metres) → point in the figure (x right, y down).
  Eigen::Vector2d PointFromWorld(const Eigen::Vector2d& xy_m) const {
    return {axes_pt.x0 + (xy_m.x() - x_min_m) * pt_per_m, axes_pt.y1 - (xy_m.y() - y_min_m) * pt_per_m};
  }
  // World x-y → pixel of the PNG.
  Eigen::Vector2d PixelFromWorld(const Eigen::Vector2d& xy_m) const { return PointFromWorld(xy_m) * scale; }
};

// Everything a plot shows. `offsets` and `truth` may be null.
struct PlotScene {
  const SceneConfig& scene;
  const std::vector<Camera>& cameras;
  const CameraPoses* offsets;
  const std::vector<Tracklet>& tracklets;
  const std::vector<GroundTruthRow>* truth;
};

PlotLayout ComputePlotLayout(const PlotScene& input, const PlotOptions& options, PlotKind kind);

// Throws OptionError for bad options and FileError when the file cannot be written; the
// extension must be .png or .svg (OptionError otherwise). Empty `tracklets` still give a
// plot with landmarks and cameras.
void PlotTrajectories(const SceneConfig& scene, const std::vector<Camera>& cameras, const CameraPoses* offsets,
                      const std::vector<Tracklet>& tracklets, const std::vector<GroundTruthRow>* truth,
                      const PlotOptions& options, const std::filesystem::path& out_png_or_svg);
void PlotFinalPositions(const SceneConfig& scene, const std::vector<Camera>& cameras, const CameraPoses* offsets,
                        const std::vector<Tracklet>& tracklets, const std::vector<GroundTruthRow>* truth,
                        const PlotOptions& options, const std::filesystem::path& out_png_or_svg);

// Opacity of a path point with covariance `covariance_m2` (see PlotOptions).
double AlphaFromCovariance(const Eigen::Matrix3d& covariance_m2, const PlotOptions& options);

}  // namespace mvtrack
