#include "mvtrack/plotting/reference_compare_plot.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <fmt/format.h>

#include "mvtrack/plotting/canvas.h"
#include "mvtrack/plotting/palette.h"

namespace mvtrack {
namespace {

const Rgb kInkColour{0.13, 0.13, 0.13};
const Rgb kGrid{0.90, 0.90, 0.90};
const Rgb kOutline{0.60, 0.58, 0.55};
const Rgb kRefGap{0.55, 0.55, 0.55};
const Rgb kTrackerGap{0.98, 0.60, 0.20};
constexpr double kPanelGapPt = 34.0;
constexpr double kStripHeightPt = 62.0;

double NiceStep(double span, int target) {
  const double raw = std::max(span, 1e-9) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double nice : {1.0, 2.0, 2.5, 5.0})
    if (raw <= nice * magnitude) return nice * magnitude;
  return 10.0 * magnitude;
}

// A data rectangle with linear axes.
struct Panel {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;       // page rectangle (points, y down)
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;       // data range
  double X(double u) const { return x0 + (u - u0) / (u1 - u0) * (x1 - x0); }
  double Y(double v) const { return y1 - (v - v0) / (v1 - v0) * (y1 - y0); }
};

void DrawFrame(Canvas& canvas, const Panel& p, const std::string& x_label, const std::string& y_label, double font_pt) {
  cairo_t* cr = canvas.cr();
  const TextStyle tick{0.85 * font_pt, false, kInkColour, 1.0};
  const double sx = NiceStep(p.u1 - p.u0, 6), sy = NiceStep(p.v1 - p.v0, 4);
  cairo_set_line_width(cr, 0.5);
  for (double u = std::ceil(p.u0 / sx) * sx; u <= p.u1 + 1e-9; u += sx) {
    canvas.SetColour(kGrid);
    cairo_move_to(cr, p.X(u), p.y0);
    cairo_line_to(cr, p.X(u), p.y1);
    cairo_stroke(cr);
    canvas.Text(fmt::format("{:g}", std::abs(u) < 1e-9 ? 0.0 : u), p.X(u), p.y1 + 2.0, tick, HAlign::kCentre, VAlign::kTop);
  }
  for (double v = std::ceil(p.v0 / sy) * sy; v <= p.v1 + 1e-9; v += sy) {
    canvas.SetColour(kGrid);
    cairo_move_to(cr, p.x0, p.Y(v));
    cairo_line_to(cr, p.x1, p.Y(v));
    cairo_stroke(cr);
    canvas.Text(fmt::format("{:g}", std::abs(v) < 1e-9 ? 0.0 : v), p.x0 - 3.0, p.Y(v), tick, HAlign::kRight, VAlign::kMiddle);
  }
  canvas.SetColour(kInkColour);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, p.x0, p.y0, p.x1 - p.x0, p.y1 - p.y0);
  cairo_stroke(cr);
  canvas.Text(x_label, 0.5 * (p.x0 + p.x1), p.y1 + 3.0 + 1.1 * font_pt, tick, HAlign::kCentre, VAlign::kTop);
  canvas.Text(y_label, p.x0 - 26.0, 0.5 * (p.y0 + p.y1), tick, HAlign::kCentre, VAlign::kBottom, M_PI / 2);
}

// A polyline broken wherever `point` gives no value.
void DrawPath(Canvas& canvas, const Panel& p, size_t n, const std::function<bool(size_t, double*, double*)>& point,
              const Rgb& colour, double width, bool dashed) {
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, p.x0, p.y0, p.x1 - p.x0, p.y1 - p.y0);
  cairo_clip(cr);
  canvas.SetColour(colour, dashed ? 0.9 : 1.0);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const double dash[] = {3.0, 2.0};
  cairo_set_dash(cr, dashed ? dash : nullptr, dashed ? 2 : 0, 0.0);
  bool drawing = false;
  double u, v;
  for (size_t i = 0; i < n; ++i) {
    if (!point(i, &u, &v)) {
      drawing = false;
      continue;
    }
    if (drawing) cairo_line_to(cr, p.X(u), p.Y(v));
    else cairo_move_to(cr, p.X(u), p.Y(v));
    drawing = true;
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void Extend(double value, double* lo, double* hi) {
  if (!std::isfinite(value)) return;
  *lo = std::min(*lo, value);
  *hi = std::max(*hi, value);
}

}  // namespace

void PlotReferenceComparison(const CompareReport& report, const SceneConfig& scene, const PlotOptions& options,
                             const std::filesystem::path& out_png_or_svg) {
  options.Check();
  const double w = options.width_px / options.scale;
  const double font = options.font_size_pt;
  const double views_h = 0.42 * w;
  const double h = 2.0 * options.margin_pt + 2.6 * font + views_h + kPanelGapPt +
                   static_cast<double>(report.bodies.size()) * (kStripHeightPt + kPanelGapPt);
  double xlo = 1e9, xhi = -1e9, ylo = 1e9, yhi = -1e9, zlo = 1e9, zhi = -1e9;
  for (const auto& b : report.bodies)
    for (const auto& s : b.samples)
      for (const Eigen::Vector3d* q : {&s.tracker_in_world, &s.reference_in_world}) {
        Extend(q->x(), &xlo, &xhi);
        Extend(q->y(), &ylo, &yhi);
        Extend(q->z(), &zlo, &zhi);
      }
  for (const auto& g : scene.landmarks)
    for (const auto& pt : g.points) {
      Extend(pt.position_in_world.x(), &xlo, &xhi);
      Extend(pt.position_in_world.y(), &ylo, &yhi);
    }
  const double m = 0.15;
  xlo -= m, xhi += m, ylo -= m, yhi += m, zlo -= m, zhi += m;
  if (!(xhi > xlo)) xlo = -1, xhi = 1;
  if (!(yhi > ylo)) ylo = -1, yhi = 1;
  if (!(zhi > zlo)) zlo = 0, zhi = 1;

  RenderFigure(out_png_or_svg, w, h, options.scale, [&](Canvas& canvas) {
    cairo_t* cr = canvas.cr();
    const double left = options.margin_pt + 34.0, right = w - options.margin_pt;
    double y = options.margin_pt;
    canvas.Text(fmt::format("{}mvtrack vs reference", options.trial_name.empty() ? "" : options.trial_name + ": "), left, y,
                TextStyle{1.35 * font, true, kInkColour, 1.0}, HAlign::kLeft, VAlign::kTop);
    canvas.Text(fmt::format("time offset {:+.3f} s ± {:.3f} s; solid: mvtrack, dashed: reference minus its offset; "
                            "shaded: grey no reference, orange no tracker; bar: carried",
                            report.time_offset_s, report.time_offset_sigma_s),
                left, y + 1.6 * font, TextStyle{0.9 * font, false, {0.35, 0.35, 0.35}, 1.0}, HAlign::kLeft, VAlign::kTop);
    y += 2.6 * font + 8.0;
    // Top-down at equal scale, side view (x-z) beside it.
    const double avail_w = right - left - kPanelGapPt - 34.0;
    const double top_w = std::min(0.58 * avail_w, views_h * (xhi - xlo) / (yhi - ylo));
    Panel top{left, y, left + top_w, y + views_h, xlo, xhi, ylo, yhi};
    top.y1 = y + std::min(views_h, top_w * (yhi - ylo) / (xhi - xlo));
    Panel side{left + top_w + kPanelGapPt + 34.0, y, right, y + views_h * 0.6, xlo, xhi, zlo, zhi};
    DrawFrame(canvas, top, "x [m]", "y [m]", font);
    DrawFrame(canvas, side, "x [m]", "z [m]", font);
    canvas.Text("top-down", top.x0 + 4.0, top.y0 + 3.0, TextStyle{font, true, kInkColour, 1.0}, HAlign::kLeft, VAlign::kTop);
    canvas.Text("side (x-z)", side.x0 + 4.0, side.y0 + 3.0, TextStyle{font, true, kInkColour, 1.0}, HAlign::kLeft, VAlign::kTop);
    for (const auto& g : scene.landmarks) {
      if (g.outline.empty()) continue;
      cairo_set_line_width(cr, 0.7);
      canvas.SetColour(kOutline);
      for (size_t i = 0; i <= g.outline.size(); ++i) {
        const LandmarkPoint* pt = g.Find(g.outline[i % g.outline.size()]);
        if (!pt) continue;
        const double px = top.X(pt->position_in_world.x()), py = top.Y(pt->position_in_world.y());
        if (i == 0) cairo_move_to(cr, px, py);
        else cairo_line_to(cr, px, py);
      }
      cairo_stroke(cr);
    }
    double key_y = side.y1 + 2.4 * font + 8.0;
    for (const auto& b : report.bodies) {
      const Rgb colour = StyleColour(std::max(0, scene.TrackedClassIndex(b.class_name)));
      const size_t n = b.samples.size();
      for (const bool ref : {true, false}) {
        auto at = [&](size_t i) -> const Eigen::Vector3d& {
          return ref ? b.samples[i].reference_in_world : b.samples[i].tracker_in_world;
        };
        DrawPath(canvas, top, n, [&](size_t i, double* u, double* v) {
          *u = at(i).x(), *v = at(i).y();
          return at(i).allFinite();
        }, ref ? Darker(colour, 0.7) : colour, ref ? 1.0 : 1.3, ref);
        DrawPath(canvas, side, n, [&](size_t i, double* u, double* v) {
          *u = at(i).x(), *v = at(i).z();
          return at(i).allFinite();
        }, ref ? Darker(colour, 0.7) : colour, ref ? 1.0 : 1.3, ref);
      }
      // Key beside the views.
      canvas.SetColour(colour);
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, side.x0, key_y);
      cairo_line_to(cr, side.x0 + 16.0, key_y);
      cairo_stroke(cr);
      canvas.Text(fmt::format("{} ({}): RMSE {:.1f} cm, offset {:+.1f} {:+.1f} {:+.1f} cm", b.body, b.class_name,
                              100 * b.after.rmse_m, 100 * b.offset_m.x(), 100 * b.offset_m.y(), 100 * b.offset_m.z()),
                  side.x0 + 20.0, key_y, TextStyle{0.9 * font, false, kInkColour, 1.0}, HAlign::kLeft, VAlign::kMiddle);
      key_y += 1.5 * font;
    }
    y += views_h + kPanelGapPt;
    // Error over time per body.
    double t_lo = 1e9, t_hi = -1e9;
    for (const auto& b : report.bodies)
      if (!b.samples.empty()) Extend(b.samples.front().t_s, &t_lo, &t_hi), Extend(b.samples.back().t_s, &t_lo, &t_hi);
    if (!(t_hi > t_lo)) t_lo = 0, t_hi = 1;
    for (const auto& b : report.bodies) {
      double e_max = 0.02;
      std::vector<double> e(b.samples.size(), std::numeric_limits<double>::quiet_NaN());
      for (size_t i = 0; i < b.samples.size(); ++i) {
        const auto& s = b.samples[i];
        if (s.tracker_in_world.allFinite() && s.reference_in_world.allFinite()) {
          e[i] = 100.0 * (s.reference_in_world - s.tracker_in_world).norm();
          e_max = std::max(e_max, e[i] / 100.0);
        }
      }
      Panel strip{left, y, right, y + kStripHeightPt, t_lo, t_hi, 0.0, 100.0 * std::min(e_max * 1.1, 1.0)};
      // Shaded runs: 0 no reference, 1 no tracker, 2 carried (a bar under the axis).
      const double dt = b.samples.size() > 1 ? b.samples[1].t_s - b.samples[0].t_s : 0.0;
      for (int kind = 0; kind < 3; ++kind) {
        auto on = [&](const CompareSample& s) {
          if (kind == 0) return !s.reference_in_world.allFinite();
          if (kind == 1) return s.reference_in_world.allFinite() && !s.tracker_in_world.allFinite();
          return s.carried;
        };
        for (size_t i = 0; i < b.samples.size();) {
          if (!on(b.samples[i])) {
            ++i;
            continue;
          }
          size_t j = i;
          while (j + 1 < b.samples.size() && on(b.samples[j + 1])) ++j;
          const double u0 = strip.X(b.samples[i].t_s - 0.5 * dt), u1 = strip.X(b.samples[j].t_s + 0.5 * dt);
          if (kind == 2) {
            canvas.SetColour(kInkColour, 0.8);
            cairo_rectangle(cr, u0, strip.y1 + 0.5, std::max(0.3, u1 - u0), 2.0);
          } else {
            canvas.SetColour(kind == 0 ? kRefGap : kTrackerGap, 0.35);
            cairo_rectangle(cr, u0, strip.y0, std::max(0.3, u1 - u0), strip.y1 - strip.y0);
          }
          cairo_fill(cr);
          i = j + 1;
        }
      }
      DrawFrame(canvas, strip, "trial time [s]", "error [cm]", font);
      DrawPath(canvas, strip, e.size(), [&](size_t i, double* u, double* v) {
        *u = b.samples[i].t_s, *v = std::min(e[i], strip.v1);
        return std::isfinite(e[i]);
      }, StyleColour(std::max(0, scene.TrackedClassIndex(b.class_name))), 0.9, false);
      canvas.Text(fmt::format("{}: RMSE {:.2f} cm (resting {:.2f}, carried {}), reference data {:.0f}%, tracker {:.0f}%",
                              b.body, 100 * b.after.rmse_m, 100 * b.after_resting.rmse_m,
                              b.after_carried.count ? fmt::format("{:.2f}", 100 * b.after_carried.rmse_m) : "-",
                              100 * b.reference_share, 100 * b.tracker_share),
                  strip.x0, strip.y0 - 2.0, TextStyle{0.9 * font, true, kInkColour, 1.0}, HAlign::kLeft, VAlign::kBottom);
      y += kStripHeightPt + kPanelGapPt;
    }
  });
}

}  // namespace mvtrack
