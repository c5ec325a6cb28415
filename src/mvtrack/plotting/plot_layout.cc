// Layout of the top-down plots: floor extent, equal-scale axes, the legend beside them.

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mvtrack/plotting/plot_internal.h"

namespace mvtrack {
namespace {

constexpr double kLegendGapPt = 14.0;      // between the axes and the legend
// Track points this uncertain, or this far outside the scene, do not widen the view.
constexpr double kExtentMaxSigmaM = 1.0;
constexpr double kExtentSlackM = 2.0;

struct Extent {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  bool empty() const { return !(x0 <= x1); }
  void Add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x); x1 = std::max(x1, x);
    y0 = std::min(y0, y); y1 = std::max(y1, y);
  }
};

Extent FloorExtent(const PlotScene& input, const PlotOptions& options) {
  Extent core;
  for (const auto& group : input.scene.landmarks)
    for (const auto& point : group.points) {
      const Eigen::Vector2d xy = LandmarkXy(group, point, input.offsets);
      core.Add(xy.x(), xy.y());
    }
  if (options.show_cameras)
    for (const auto& camera : input.cameras) core.Add(camera.centre_in_world().x(), camera.centre_in_world().y());
  if (core.empty()) core.Add(0.0, 0.0);
  Extent all = core;
  auto add_clamped = [&](const Eigen::Vector3d& p) {
    all.Add(std::clamp(p.x(), core.x0 - kExtentSlackM, core.x1 + kExtentSlackM),
            std::clamp(p.y(), core.y0 - kExtentSlackM, core.y1 + kExtentSlackM));
  };
  for (const auto& t : input.tracklets)
    for (const auto& p : t.points)
      if (std::sqrt(std::max(0.0, p.covariance_m2.trace()) / 3.0) < kExtentMaxSigmaM) add_clamped(p.position_in_world);
  if (options.show_truth && input.truth)
    for (const auto& row : *input.truth) add_clamped(row.position_in_world);
  return all;
}

}  // namespace

Eigen::Vector2d LandmarkXy(const LandmarkGroup& group, const LandmarkPoint& point, const CameraPoses* offsets) {
  Eigen::Vector2d xy = point.position_in_world.head<2>();
  if (offsets && group.movable)
    if (const GroupOffset* offset = offsets->FindOffset(group.name)) xy += Eigen::Vector2d(offset->dx_m, offset->dy_m);
  return xy;
}

TextStyle BodyText(const PlotOptions& options, double factor, bool bold) {
  TextStyle style;
  style.size_pt = options.font_size_pt * factor;
  style.bold = bold;
  style.colour = kInk;
  return style;
}

int LastFrame(const std::vector<Tracklet>& tracklets) {
  int last = -1;
  for (const auto& t : tracklets)
    if (!t.points.empty()) last = std::max(last, t.points.back().frame);
  return last;
}

std::vector<FinalPosition> FinalPositions(const std::vector<Tracklet>& tracklets, const PlotOptions& options) {
  const int last = LastFrame(tracklets);
  std::vector<FinalPosition> finals;
  for (const auto& t : tracklets) {
    if (t.points.empty()) continue;
    const bool alive = t.points.back().frame >= last - options.alive_tolerance_frames;
    finals.push_back({&t, &t.points.back(), alive});
  }
  return finals;
}

PlotLayout ComputePlotLayout(const PlotScene& input, const PlotOptions& options, PlotKind kind) {
  options.Check();
  PlotLayout layout;
  layout.scale = options.scale;
  layout.width_pt = options.width_px / options.scale;
  layout.height_pt = options.height_px / options.scale;
  const double m = options.margin_pt;
  const double f = options.font_size_pt;

  const double title_h = 1.45 * f * 1.25 + f * 1.5 + 4.0;
  layout.title_pt = {m, m, layout.width_pt - m, m + title_h};
  const double top = layout.title_pt.y1 + 6.0;
  const double bottom = layout.height_pt - m - (f * 1.3 + f * 1.7 + 4.0);
  const double tick_label_w = MeasureText("−0.0", BodyText(options)).width;
  const double left = m + f * 1.7 + 4.0 + tick_label_w + 4.0;

  const Legend legend = BuildLegend(input, options, kind);
  const LegendSize legend_size = MeasureLegend(legend, options, layout.height_pt - m - top);
  const double right = layout.width_pt - m - legend_size.width - kLegendGapPt;
  // Keep a usable data area even for a huge legend (the legend then runs off the page
  // rather than over the data).
  const double axes_w = std::max(right - left, 0.25 * layout.width_pt);
  const double axes_h = std::max(bottom - top, 0.25 * layout.height_pt);
  layout.axes_pt = {left, top, left + axes_w, top + axes_h};
  layout.legend_pt = {layout.axes_pt.x1 + kLegendGapPt, top, layout.axes_pt.x1 + kLegendGapPt + legend_size.width,
                      top + legend_size.height};

  Extent extent = FloorExtent(input, options);
  const double dx = extent.x1 - extent.x0 + 2.0 * options.extent_margin_m;
  const double dy = extent.y1 - extent.y0 + 2.0 * options.extent_margin_m;
  layout.pt_per_m = std::min(axes_w / std::max(dx, 1e-3), axes_h / std::max(dy, 1e-3));
  // Equal scale: the axis with room to spare shows more floor, centred on the data.
  const double cx = 0.5 * (extent.x0 + extent.x1), cy = 0.5 * (extent.y0 + extent.y1);
  layout.x_min_m = cx - 0.5 * axes_w / layout.pt_per_m;
  layout.x_max_m = cx + 0.5 * axes_w / layout.pt_per_m;
  layout.y_min_m = cy - 0.5 * axes_h / layout.pt_per_m;
  layout.y_max_m = cy + 0.5 * axes_h / layout.pt_per_m;
  return layout;
}

double AlphaFromCovariance(const Eigen::Matrix3d& covariance_m2, const PlotOptions& options) {
  const double sigma = std::sqrt(std::max(0.0, covariance_m2.trace()) / 3.0);
  if (!std::isfinite(sigma)) return options.min_alpha;
  if (sigma <= options.sigma_opaque_m) return 1.0;
  if (sigma >= options.sigma_faint_m) return options.min_alpha;
  const double t = std::log(sigma / options.sigma_opaque_m) / std::log(options.sigma_faint_m / options.sigma_opaque_m);
  return 1.0 + t * (options.min_alpha - 1.0);
}

}  // namespace mvtrack
