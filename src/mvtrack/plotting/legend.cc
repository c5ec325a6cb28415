// The legend beside the top-down plots: what it lists, its size, and how it is drawn.

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mvtrack/plotting/plot_internal.h"

namespace mvtrack {
namespace {

constexpr double kLegendPaddingPt = 6.0;
constexpr double kLegendColumnGapPt = 12.0;
constexpr double kLegendSwatchPt = 22.0;
constexpr double kRowFactor = 1.55;  // row height / font size

double RowHeight(const PlotOptions& options) { return options.font_size_pt * kRowFactor; }

}  // namespace

LegendSize MeasureLegend(const Legend& legend, const PlotOptions& options, double max_height_pt) {
  LegendSize size;
  if (legend.entries.empty()) return size;
  const double row = RowHeight(options);
  const int n = static_cast<int>(legend.entries.size());
  size.rows_per_column = std::max(1, std::min(n, static_cast<int>((max_height_pt - 2.0 * kLegendPaddingPt) / row)));
  const int columns = (n + size.rows_per_column - 1) / size.rows_per_column;
  size.width = 2.0 * kLegendPaddingPt + (columns - 1) * kLegendColumnGapPt;
  for (int c = 0; c < columns; ++c) {
    double column_width = 0.0;
    for (int i = c * size.rows_per_column; i < std::min(n, (c + 1) * size.rows_per_column); ++i) {
      const LegendEntry& e = legend.entries[static_cast<size_t>(i)];
      const bool heading = e.kind == LegendEntry::Kind::kHeading || e.kind == LegendEntry::Kind::kText;
      const double text = MeasureText(e.text, BodyText(options, 1.0, e.kind == LegendEntry::Kind::kHeading)).width;
      column_width = std::max(column_width, heading ? text : kLegendSwatchPt + 5.0 + text);
    }
    size.width += column_width;
    size.column_widths.push_back(column_width);
  }
  size.height = 2.0 * kLegendPaddingPt + std::min(n, size.rows_per_column) * row;
  return size;
}

Legend BuildLegend(const PlotScene& input, const PlotOptions& options, PlotKind kind) {
  using Kind = LegendEntry::Kind;
  Legend legend;
  const std::map<std::string, int> styles = ClassStyles(input.scene, input.tracklets);
  const std::vector<FinalPosition> finals = FinalPositions(input.tracklets, options);
  std::map<std::string, int> counts;
  int num_ended = 0;
  if (kind == PlotKind::kTrajectories) {
    for (const auto& t : input.tracklets) ++counts[t.class_name];
  } else {
    for (const auto& f : finals) {
      if (f.alive) ++counts[f.tracklet->class_name];
      else ++num_ended;
    }
  }
  std::vector<std::pair<int, std::string>> ordered;
  for (const auto& [name, count] : counts) ordered.emplace_back(styles.at(name), name);
  std::sort(ordered.begin(), ordered.end());
  const bool truth = options.show_truth && input.truth && !input.truth->empty();

  legend.entries.push_back({Kind::kHeading, kind == PlotKind::kTrajectories ? "class (tracklets)" : "class (objects)"});
  if (ordered.empty()) legend.entries.push_back({Kind::kText, "none"});
  for (const auto& [style, name] : ordered)
    legend.entries.push_back({kind == PlotKind::kTrajectories ? Kind::kLine : Kind::kMarker,
                              fmt::format("{} ({})", name, counts[name]), StyleColour(style), StyleMarker(style)});
  legend.entries.push_back({Kind::kHeading, "scene"});
  legend.entries.push_back({Kind::kPatch, "landmark group"});
  if (options.show_cameras && !input.cameras.empty()) legend.entries.push_back({Kind::kCamera, "camera (view direction)"});
  if (kind == PlotKind::kTrajectories) {
    if (truth) legend.entries.push_back({Kind::kTruth, "ground truth"});
    legend.entries.push_back({Kind::kMarker, "tracklet end", kInk});
    legend.entries.push_back({Kind::kHeading, "opacity: position σ"});
    const double mid = std::sqrt(options.sigma_opaque_m * options.sigma_faint_m);
    const PlotOptions& o = options;
    auto alpha = [&o](double sigma) { return AlphaFromCovariance(Eigen::Matrix3d::Identity() * sigma * sigma, o); };
    legend.entries.push_back({Kind::kLine, fmt::format("≤ {:.0f} cm", 100.0 * o.sigma_opaque_m), kInk,
                              MarkerShape::kCircle, alpha(o.sigma_opaque_m)});
    legend.entries.push_back({Kind::kLine, fmt::format("{:.0f} cm", 100.0 * mid), kInk, MarkerShape::kCircle, alpha(mid)});
    legend.entries.push_back({Kind::kLine, fmt::format("≥ {:.0f} cm", 100.0 * o.sigma_faint_m), kInk,
                              MarkerShape::kCircle, alpha(o.sigma_faint_m)});
  } else {
    if (num_ended > 0 && options.show_ended_tracklets)
      legend.entries.push_back({Kind::kHollowMarker, fmt::format("ended early ({})", num_ended), kInk});
    if (truth) legend.entries.push_back({Kind::kCross, "true final position"});
    if (options.ellipse_sigmas > 0.0)
      legend.entries.push_back({Kind::kText, fmt::format("ellipses: {:g}σ of x-y covariance", options.ellipse_sigmas)});
    if (truth) {
      const FinalErrors errors = ComputeFinalErrors(finals, *input.truth, input.scene);
      const size_t n_true = errors.true_final_in_world.size();
      legend.entries.push_back({Kind::kHeading, "final position error"});
      legend.entries.push_back({Kind::kText, fmt::format("matched {} of {} true objects", errors.matches.size(), n_true)});
      if (!errors.matches.empty()) {
        legend.entries.push_back({Kind::kText, fmt::format("median {:.1f} cm, max {:.1f} cm", 100.0 * errors.median_m,
                                                           100.0 * errors.max_m)});
      }
    }
  }
  return legend;
}

void DrawCameraIcon(Canvas& canvas, double x, double y, const std::optional<Eigen::Vector2d>& view_dir_page,
                    double size_pt) {
  cairo_t* cr = canvas.cr();
  cairo_new_path(cr);
  if (view_dir_page) {
    // A wedge with its apex at the camera, opening along the view direction.
    const double half_angle = 0.45;
    const double a = std::atan2(view_dir_page->y(), view_dir_page->x());
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + size_pt * std::cos(a - half_angle), y + size_pt * std::sin(a - half_angle));
    cairo_line_to(cr, x + size_pt * std::cos(a + half_angle), y + size_pt * std::sin(a + half_angle));
    cairo_close_path(cr);
    canvas.SetColour(kCameraInk, 0.85);
    cairo_fill(cr);
    cairo_arc(cr, x, y, 0.16 * size_pt, 0.0, 2.0 * M_PI);
    canvas.SetColour(kCameraInk);
    cairo_fill(cr);
  } else {
    // Looking down: a ring around a dot (the view "into the page").
    cairo_arc(cr, x, y, 0.42 * size_pt, 0.0, 2.0 * M_PI);
    canvas.SetColour({1.0, 1.0, 1.0}, 0.85);
    cairo_fill_preserve(cr);
    canvas.SetColour(kCameraInk);
    cairo_set_line_width(cr, 0.12 * size_pt);
    cairo_stroke(cr);
    cairo_arc(cr, x, y, 0.16 * size_pt, 0.0, 2.0 * M_PI);
    cairo_fill(cr);
  }
  cairo_new_path(cr);
}

void DrawLegend(Canvas& canvas, const Legend& legend, const PlotLayout& layout, const PlotOptions& options) {
  using Kind = LegendEntry::Kind;
  if (legend.entries.empty()) return;
  const LegendSize size = MeasureLegend(legend, options, layout.height_pt - options.margin_pt - layout.legend_pt.y0);
  cairo_t* cr = canvas.cr();
  const PlotRect& box = layout.legend_pt;
  cairo_rectangle(cr, box.x0, box.y0, box.width(), box.height());
  canvas.SetColour({1.0, 1.0, 1.0});
  cairo_fill_preserve(cr);
  canvas.SetColour(kFrameGrey);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);

  const double row = RowHeight(options);
  const double lw = options.line_width_pt;
  double column_x = box.x0 + kLegendPaddingPt;
  for (size_t i = 0; i < legend.entries.size(); ++i) {
    const size_t column = i / static_cast<size_t>(size.rows_per_column);
    const size_t row_index = i % static_cast<size_t>(size.rows_per_column);
    if (row_index == 0 && column > 0) column_x += size.column_widths[column - 1] + kLegendColumnGapPt;
    const LegendEntry& e = legend.entries[i];
    const double y = box.y0 + kLegendPaddingPt + (static_cast<double>(row_index) + 0.5) * row;
    const double sx0 = column_x, sx1 = column_x + kLegendSwatchPt, sxm = 0.5 * (sx0 + sx1);
    const double r = 0.36 * options.font_size_pt;
    switch (e.kind) {
      case Kind::kHeading:
      case Kind::kText:
        break;
      case Kind::kLine:
        cairo_move_to(cr, sx0, y);
        cairo_line_to(cr, sx1, y);
        canvas.SetColour(e.colour, e.alpha);
        cairo_set_line_width(cr, 1.8 * lw);
        cairo_stroke(cr);
        break;
      case Kind::kMarker:
        canvas.Marker(e.shape, sxm, y, r, e.colour, 1.0, Darker(e.colour), 0.6);
        break;
      case Kind::kHollowMarker:
        canvas.Marker(MarkerShape::kCircle, sxm, y, r, {1.0, 1.0, 1.0}, 1.0, e.colour, 0.8);
        break;
      case Kind::kPatch:
        cairo_rectangle(cr, sx0 + 2.0, y - 0.32 * row, kLegendSwatchPt - 4.0, 0.64 * row);
        canvas.SetColour(kLandmarkFill);
        cairo_fill_preserve(cr);
        canvas.SetColour(kLandmarkEdge);
        cairo_set_line_width(cr, 0.8);
        cairo_stroke(cr);
        break;
      case Kind::kCamera:
        DrawCameraIcon(canvas, sxm - 0.45 * row, y, Eigen::Vector2d(1.0, 0.0), 1.1 * row);
        break;
      case Kind::kTruth: {
        const double dash[] = {3.0, 2.0};
        cairo_set_dash(cr, dash, 2, 0.0);
        cairo_move_to(cr, sx0, y);
        cairo_line_to(cr, sx1, y);
        canvas.SetColour(kTruthGrey);
        cairo_set_line_width(cr, 0.8);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0.0);
        break;
      }
      case Kind::kCross:
        cairo_move_to(cr, sxm - r, y - r);
        cairo_line_to(cr, sxm + r, y + r);
        cairo_move_to(cr, sxm - r, y + r);
        cairo_line_to(cr, sxm + r, y - r);
        canvas.SetColour(kTruthGrey);
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        break;
    }
    const bool bare = e.kind == Kind::kHeading || e.kind == Kind::kText;
    canvas.Text(e.text, bare ? column_x : sx1 + 5.0, y, BodyText(options, 1.0, e.kind == Kind::kHeading), HAlign::kLeft,
                VAlign::kMiddle);
  }
}

}  // namespace mvtrack
