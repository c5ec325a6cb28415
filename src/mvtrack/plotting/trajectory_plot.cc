// The `3dtrajetories` plot: every tracklet's path from above, opacity from its covariance.

#include "mvtrack/plotting/trajectory_plot.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "mvtrack/plotting/plot_internal.h"

namespace mvtrack {
namespace {

constexpr double kMinSegmentPt = 0.35;  // points closer than this on the page are merged
constexpr int kAlphaLevels = 12;        // runs of equal quantised opacity become one path

double QuantiseAlpha(double alpha, double min_alpha) {
  return std::max(min_alpha, std::round(alpha * kAlphaLevels) / kAlphaLevels);
}

// Draws one path as runs of constant opacity; a run shares its first point with the last
// point of the previous run so the line stays continuous.
void DrawTrackPath(Canvas& canvas, const PlotLayout& layout, const Tracklet& tracklet, const Rgb& colour,
                   const PlotOptions& options) {
  cairo_t* cr = canvas.cr();
  const auto& pts = tracklet.points;
  if (pts.size() < 2) return;
  std::vector<double> alpha(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) alpha[i] = AlphaFromCovariance(pts[i].covariance_m2, options);
  auto page = [&](size_t i) { return layout.PointFromWorld(pts[i].position_in_world.head<2>()); };

  double run_alpha = -1.0;
  Eigen::Vector2d last = page(0);
  cairo_new_path(cr);
  cairo_move_to(cr, last.x(), last.y());
  for (size_t i = 1; i < pts.size(); ++i) {
    const double a = QuantiseAlpha(0.5 * (alpha[i - 1] + alpha[i]), options.min_alpha);
    const Eigen::Vector2d p = page(i);
    if (a != run_alpha && run_alpha >= 0.0) {
      canvas.SetColour(colour, run_alpha);
      cairo_stroke(cr);
      cairo_move_to(cr, last.x(), last.y());
    }
    run_alpha = a;
    if ((p - last).norm() < kMinSegmentPt && i + 1 < pts.size()) continue;
    cairo_line_to(cr, p.x(), p.y());
    last = p;
  }
  canvas.SetColour(colour, std::max(run_alpha, options.min_alpha));
  cairo_stroke(cr);
}

std::string TrajectorySubtitle(const PlotScene& input, const PlotOptions& options) {
  std::set<std::string> classes;
  int first = -1, last = -1;
  for (const auto& t : input.tracklets) {
    classes.insert(t.class_name);
    if (t.points.empty()) continue;
    first = first < 0 ? t.points.front().frame : std::min(first, t.points.front().frame);
    last = std::max(last, t.points.back().frame);
  }
  std::string text = fmt::format("{} tracklets · {} classes", input.tracklets.size(), classes.size());
  if (last >= 0)
    text += fmt::format(" · frames {}–{} ({:.1f} s at {:g} fps)", first, last, (last - first + 1) / input.scene.fps,
                        input.scene.fps);
  text += " · view from above, paths fade where uncertain";
  if (options.show_truth && input.truth && !input.truth->empty()) text += " · dashed: ground truth";
  return text;
}

std::string Title(const PlotOptions& options, const char* what) {
  return options.trial_name.empty() ? std::string(what) : fmt::format("{} · {}", options.trial_name, what);
}

}  // namespace

void PlotTrajectories(const SceneConfig& scene, const std::vector<Camera>& cameras, const CameraPoses* offsets,
                      const std::vector<Tracklet>& tracklets, const std::vector<GroundTruthRow>* truth,
                      const PlotOptions& options, const std::filesystem::path& out_png_or_svg) {
  const PlotScene input{scene, cameras, offsets, tracklets, truth};
  const PlotLayout layout = ComputePlotLayout(input, options, PlotKind::kTrajectories);
  const Legend legend = BuildLegend(input, options, PlotKind::kTrajectories);
  const std::map<std::string, int> styles = ClassStyles(scene, tracklets);
  // Long tracklets first so short ones stay visible on top; then by class for stable output.
  std::vector<const Tracklet*> order;
  for (const auto& t : tracklets) order.push_back(&t);
  std::stable_sort(order.begin(), order.end(), [&](const Tracklet* a, const Tracklet* b) {
    if (a->points.size() != b->points.size()) return a->points.size() > b->points.size();
    return styles.at(a->class_name) < styles.at(b->class_name);
  });

  RenderFigure(out_png_or_svg, layout.width_pt, layout.height_pt, layout.scale, [&](Canvas& canvas) {
    cairo_t* cr = canvas.cr();
    DrawTitle(canvas, layout, Title(options, "3D trajectories"), TrajectorySubtitle(input, options), options);
    DrawGrid(canvas, layout, options);
    LabelPlacer labels(layout.axes_pt);
    cairo_save(cr);
    ClipToAxes(canvas, layout);
    DrawLandmarks(canvas, layout, input, options, &labels);
    if (options.show_truth && truth) DrawTruthPaths(canvas, layout, *truth, options);
    cairo_set_line_width(cr, options.line_width_pt);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    for (const Tracklet* t : order) DrawTrackPath(canvas, layout, *t, StyleColour(styles.at(t->class_name)), options);
    const double r = 0.3 * options.font_size_pt;
    for (const Tracklet* t : order) {
      if (t->points.empty()) continue;
      const int style = styles.at(t->class_name);
      const Eigen::Vector2d p = layout.PointFromWorld(t->points.back().position_in_world.head<2>());
      canvas.Marker(StyleMarker(style), p.x(), p.y(), r, StyleColour(style), 1.0, Darker(StyleColour(style), 0.5), 0.5);
    }
    DrawCameras(canvas, layout, input, options, &labels);
    cairo_restore(cr);
    DrawAxesFrame(canvas, layout, options);
    DrawLegend(canvas, legend, layout, options);
  });
}

}  // namespace mvtrack
