// Scene pieces both top-down plots draw: title, grid and axes, landmarks, cameras, truth,
// and the label placer.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "mvtrack/plotting/plot_internal.h"

namespace mvtrack {
namespace {

constexpr double kTickLengthPt = 3.5;
constexpr int kTargetTicks = 9;         // along the longer axis
constexpr double kCameraIconPt = 11.0;
// A camera whose optical axis is within ~15° of straight down gets the "looking down" symbol.
constexpr double kLookingDownHorizontal = 0.26;
constexpr double kMinSegmentPt = 0.4;   // truth paths are decimated to this spacing

double NiceStep(double range) {
  const double raw = range / kTargetTicks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double nice : {1.0, 2.0, 5.0, 10.0})
    if (raw <= nice * magnitude) return nice * magnitude;
  return 10.0 * magnitude;
}

// "−1.5" with a typographic minus; decimals enough for the step.
std::string TickLabel(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::string text = fmt::format("{:.{}f}", std::abs(value) < 0.5 * step * 1e-6 ? 0.0 : value, decimals);
  if (!text.empty() && text[0] == '-') text = "−" + text.substr(1);
  return text;
}

std::vector<double> Ticks(double lo, double hi, double step) {
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9; t += step) ticks.push_back(std::abs(t) < 1e-12 ? 0.0 : t);
  return ticks;
}

double Step(const PlotLayout& layout) {
  return NiceStep(std::max(layout.x_max_m - layout.x_min_m, layout.y_max_m - layout.y_min_m));
}

}  // namespace

double LabelPlacer::OverlapArea(const PlotRect& rect) const {
  double area = 0.0;
  for (const auto& o : obstacles_) {
    const double w = std::min(rect.x1, o.x1) - std::max(rect.x0, o.x0);
    const double h = std::min(rect.y1, o.y1) - std::max(rect.y0, o.y0);
    if (w > 0.0 && h > 0.0) area += w * h;
  }
  return area;
}

PlotRect LabelPlacer::Place(double ax, double ay, double w, double h, double gap) {
  // Right, left, above, below first (labels read best beside their mark), then diagonals,
  // on rings of growing distance.
  static constexpr std::array<std::array<double, 2>, 16> kDirections = {{
      {1, 0}, {-1, 0}, {0, -1}, {0, 1}, {1, -1}, {-1, -1}, {1, 1}, {-1, 1},
      {1, -0.5}, {-1, -0.5}, {1, 0.5}, {-1, 0.5}, {0.5, -1}, {-0.5, -1}, {0.5, 1}, {-0.5, 1}}};
  constexpr int kRings = 10;
  PlotRect best{ax + gap, ay - h / 2, ax + gap + w, ay + h / 2};
  double best_cost = std::numeric_limits<double>::infinity();
  for (int ring = 0; ring < kRings; ++ring) {
    const double r = gap + ring * 0.9 * h;
    for (const auto& d : kDirections) {
      const double cx = ax + d[0] * (r + w / 2), cy = ay + d[1] * (r + h / 2);
      const PlotRect rect{cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2};
      const bool inside = rect.x0 >= bounds_.x0 && rect.x1 <= bounds_.x1 && rect.y0 >= bounds_.y0 && rect.y1 <= bounds_.y1;
      const double cost = OverlapArea(rect) + (inside ? 0.0 : 1e6) + 1e-3 * r;
      if (inside && OverlapArea(rect) == 0.0) {
        obstacles_.push_back(rect);
        return rect;
      }
      if (cost < best_cost) { best_cost = cost; best = rect; }
    }
  }
  obstacles_.push_back(best);
  return best;
}

void ClipToAxes(Canvas& canvas, const PlotLayout& layout) {
  cairo_rectangle(canvas.cr(), layout.axes_pt.x0, layout.axes_pt.y0, layout.axes_pt.width(), layout.axes_pt.height());
  cairo_clip(canvas.cr());
}

void DrawTitle(Canvas& canvas, const PlotLayout& layout, const std::string& title, const std::string& subtitle,
               const PlotOptions& options) {
  const TextStyle title_style = BodyText(options, 1.45, true);
  const double baseline = layout.title_pt.y0 + MeasureText(title, title_style).ascent;
  canvas.Text(title, layout.axes_pt.x0, baseline, title_style);
  TextStyle sub = BodyText(options, 1.0);
  sub.colour = {0.35, 0.35, 0.35};
  canvas.Text(subtitle, layout.axes_pt.x0, baseline + 1.5 * options.font_size_pt + 2.0, sub);
}

void DrawGrid(Canvas& canvas, const PlotLayout& layout, const PlotOptions& /*options*/) {
  cairo_t* cr = canvas.cr();
  const double step = Step(layout);
  cairo_set_line_width(cr, 0.5);
  canvas.SetColour(kGridGrey);
  for (const double x : Ticks(layout.x_min_m, layout.x_max_m, step)) {
    const double px = layout.PointFromWorld({x, 0.0}).x();
    cairo_move_to(cr, px, layout.axes_pt.y0);
    cairo_line_to(cr, px, layout.axes_pt.y1);
  }
  for (const double y : Ticks(layout.y_min_m, layout.y_max_m, step)) {
    const double py = layout.PointFromWorld({0.0, y}).y();
    cairo_move_to(cr, layout.axes_pt.x0, py);
    cairo_line_to(cr, layout.axes_pt.x1, py);
  }
  cairo_stroke(cr);
}

void DrawAxesFrame(Canvas& canvas, const PlotLayout& layout, const PlotOptions& options) {
  cairo_t* cr = canvas.cr();
  const PlotRect& a = layout.axes_pt;
  canvas.SetColour(kInk);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, a.x0, a.y0, a.width(), a.height());
  cairo_stroke(cr);
  const double step = Step(layout);
  const TextStyle style = BodyText(options);
  cairo_set_line_width(cr, 0.7);
  for (const double x : Ticks(layout.x_min_m, layout.x_max_m, step)) {
    const double px = layout.PointFromWorld({x, 0.0}).x();
    cairo_move_to(cr, px, a.y1);
    cairo_line_to(cr, px, a.y1 + kTickLengthPt);
    cairo_stroke(cr);
    canvas.Text(TickLabel(x, step), px, a.y1 + kTickLengthPt + 1.5, style, HAlign::kCentre, VAlign::kTop);
  }
  for (const double y : Ticks(layout.y_min_m, layout.y_max_m, step)) {
    const double py = layout.PointFromWorld({0.0, y}).y();
    cairo_move_to(cr, a.x0, py);
    cairo_line_to(cr, a.x0 - kTickLengthPt, py);
    cairo_stroke(cr);
    canvas.Text(TickLabel(y, step), a.x0 - kTickLengthPt - 2.0, py, style, HAlign::kRight, VAlign::kMiddle);
  }
  const double f = options.font_size_pt;
  canvas.Text("x (m)", 0.5 * (a.x0 + a.x1), a.y1 + kTickLengthPt + 1.5 + 1.3 * f + 2.0, style, HAlign::kCentre,
              VAlign::kTop);
  const double tick_label_w = MeasureText("−0.0", style).width;
  canvas.Text("y (m)", a.x0 - kTickLengthPt - 4.0 - tick_label_w - 4.0, 0.5 * (a.y0 + a.y1), style, HAlign::kCentre,
              VAlign::kBottom, M_PI / 2.0);
}

void DrawLandmarks(Canvas& canvas, const PlotLayout& layout, const PlotScene& input, const PlotOptions& options,
                   LabelPlacer* labels) {
  cairo_t* cr = canvas.cr();
  TextStyle style = BodyText(options, 0.95);
  style.colour = Darker(kLandmarkEdge, 0.8);
  for (const auto& group : input.scene.landmarks) {
    std::vector<Eigen::Vector2d> outline;
    for (const auto& name : group.outline)
      if (const LandmarkPoint* p = group.Find(name)) outline.push_back(layout.PointFromWorld(LandmarkXy(group, *p, input.offsets)));
    if (outline.size() >= 2) {
      cairo_new_path(cr);
      for (const auto& p : outline) cairo_line_to(cr, p.x(), p.y());
      cairo_close_path(cr);
      canvas.SetColour(kLandmarkFill);
      cairo_fill_preserve(cr);
      canvas.SetColour(kLandmarkEdge);
      cairo_set_line_width(cr, 0.9);
      cairo_stroke(cr);
      // The name sits just above the outline, centred, so it never hides data inside it.
      double x0 = outline[0].x(), x1 = x0, y0 = outline[0].y();
      for (const auto& p : outline) { x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x()); y0 = std::min(y0, p.y()); }
      const TextSize size = MeasureText(group.name, style);
      const double cx = 0.5 * (x0 + x1), baseline = y0 - 3.0 - size.descent;
      canvas.Text(group.name, cx, baseline, style, HAlign::kCentre, VAlign::kBaseline);
      labels->AddObstacle({cx - size.width / 2, baseline - size.ascent, cx + size.width / 2, baseline + size.descent});
      continue;
    }
    // Groups without an outline (e.g. the origin marker): a cross per point.
    for (const auto& point : group.points) {
      const Eigen::Vector2d p = layout.PointFromWorld(LandmarkXy(group, point, input.offsets));
      const double r = 3.5;
      cairo_move_to(cr, p.x() - r, p.y());
      cairo_line_to(cr, p.x() + r, p.y());
      cairo_move_to(cr, p.x(), p.y() - r);
      cairo_line_to(cr, p.x(), p.y() + r);
      canvas.SetColour(kLandmarkEdge);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
      labels->AddObstacle({p.x() - r, p.y() - r, p.x() + r, p.y() + r});
      const std::string text = group.points.size() == 1 ? group.name : group.name + " " + point.name;
      const TextSize size = MeasureText(text, style);
      const PlotRect box = labels->Place(p.x(), p.y(), size.width, size.height(), 3.0);
      canvas.Text(text, box.x0, box.y0 + size.ascent, style);
    }
  }
}

void DrawCameras(Canvas& canvas, const PlotLayout& layout, const PlotScene& input, const PlotOptions& options,
                 LabelPlacer* labels) {
  if (!options.show_cameras) return;
  TextStyle style = BodyText(options, 0.95);
  style.colour = kCameraInk;
  std::vector<Eigen::Vector2d> centres;
  // Icons first, so every label avoids every icon.
  for (const auto& camera : input.cameras) {
    const Eigen::Vector2d c = layout.PointFromWorld(camera.centre_in_world().head<2>());
    const Eigen::Vector3d axis = camera.world_from_cam().rotation * Eigen::Vector3d::UnitZ();
    std::optional<Eigen::Vector2d> dir;
    if (axis.head<2>().norm() > kLookingDownHorizontal) dir = Eigen::Vector2d(axis.x(), -axis.y()).normalized();
    DrawCameraIcon(canvas, c.x(), c.y(), dir, kCameraIconPt);
    labels->AddObstacle({c.x() - 0.5 * kCameraIconPt, c.y() - 0.5 * kCameraIconPt, c.x() + 0.5 * kCameraIconPt,
                         c.y() + 0.5 * kCameraIconPt});
    if (dir) {
      const Eigen::Vector2d tip = c + 0.8 * kCameraIconPt * *dir;
      labels->AddObstacle({tip.x() - 3, tip.y() - 3, tip.x() + 3, tip.y() + 3});
    }
    centres.push_back(c);
  }
  for (size_t i = 0; i < input.cameras.size(); ++i) {
    const TextSize size = MeasureText(input.cameras[i].name(), style);
    const PlotRect box = labels->Place(centres[i].x(), centres[i].y(), size.width, size.height(), 0.6 * kCameraIconPt);
    canvas.Text(input.cameras[i].name(), box.x0, box.y0 + size.ascent, style);
  }
}

void DrawTruthPaths(Canvas& canvas, const PlotLayout& layout, const std::vector<GroundTruthRow>& truth,
                    const PlotOptions& options) {
  std::map<int, std::vector<const GroundTruthRow*>> by_object;
  for (const auto& row : truth) by_object[row.object_id].push_back(&row);
  cairo_t* cr = canvas.cr();
  const double dash[] = {3.0, 2.0};
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_set_line_width(cr, 0.7 * options.line_width_pt);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  canvas.SetColour(kTruthGrey, 0.9);
  for (auto& [id, rows] : by_object) {
    std::stable_sort(rows.begin(), rows.end(), [](const auto* a, const auto* b) { return a->frame < b->frame; });
    cairo_new_path(cr);
    Eigen::Vector2d last(1e300, 1e300);
    for (const auto* row : rows) {
      const Eigen::Vector2d p = layout.PointFromWorld(row->position_in_world.head<2>());
      if ((p - last).norm() < kMinSegmentPt) continue;
      cairo_line_to(cr, p.x(), p.y());
      last = p;
    }
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

}  // namespace mvtrack
