#include "mvtrack/plotting/bar_chart.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mvtrack/plotting/canvas.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr double kFontPt = 8.5;
constexpr double kMarginPt = 10.0;
const Rgb kRmsColour{0.122, 0.467, 0.706};  // tab10 blue
const Rgb kMaxColour{0.682, 0.780, 0.910};  // its light partner
const Rgb kInkColour{0.13, 0.13, 0.13};

double NiceCeil(double value) {
  if (!(value > 0.0)) return 1.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(value)));
  for (const double nice : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (value <= nice * magnitude) return nice * magnitude;
  return 10.0 * magnitude;
}

}  // namespace

void PlotCalibrationResiduals(const std::vector<CameraResidualBar>& bars, double threshold_px,
                              const std::string& title, int width_px, int height_px, double scale,
                              const std::filesystem::path& out_png_or_svg) {
  MVTRACK_CHECK_OPTION(width_px >= 200 && height_px >= 150 && scale > 0.1, "residual chart: bad size {}x{} at scale {}",
                       width_px, height_px, scale);
  const double w = width_px / scale, h = height_px / scale;
  double y_max = std::max(threshold_px, 0.0);
  for (const auto& b : bars) y_max = std::max({y_max, b.rms_px, b.max_px});
  y_max = NiceCeil(1.1 * y_max);
  RenderFigure(out_png_or_svg, w, h, scale, [&](Canvas& canvas) {
    cairo_t* cr = canvas.cr();
    TextStyle body{kFontPt, false, kInkColour, 1.0};
    canvas.Text(title, kMarginPt, kMarginPt, TextStyle{1.35 * kFontPt, true, kInkColour, 1.0}, HAlign::kLeft, VAlign::kTop);
    const double x0 = kMarginPt + 40.0, x1 = w - kMarginPt, y0 = kMarginPt + 3.0 * kFontPt, y1 = h - kMarginPt - 3.2 * kFontPt;
    auto to_y = [&](double px) { return y1 - (y1 - y0) * px / y_max; };
    const double step = NiceCeil(y_max / 6.0);
    cairo_set_line_width(cr, 0.5);
    for (double t = 0.0; t <= y_max + 1e-9; t += step) {
      canvas.SetColour({0.9, 0.9, 0.9});
      cairo_move_to(cr, x0, to_y(t));
      cairo_line_to(cr, x1, to_y(t));
      cairo_stroke(cr);
      canvas.Text(fmt::format("{:g}", t), x0 - 4.0, to_y(t), body, HAlign::kRight, VAlign::kMiddle);
    }
    canvas.Text("reprojection error (px)", kMarginPt, 0.5 * (y0 + y1), body, HAlign::kCentre, VAlign::kTop, M_PI / 2);
    const double slot = (x1 - x0) / std::max<size_t>(1, bars.size());
    for (size_t i = 0; i < bars.size(); ++i) {
      const double cx = x0 + (i + 0.5) * slot, bw = 0.3 * slot;
      cairo_rectangle(cr, cx - bw, to_y(bars[i].rms_px), bw, y1 - to_y(bars[i].rms_px));
      canvas.SetColour(kRmsColour);
      cairo_fill(cr);
      cairo_rectangle(cr, cx, to_y(bars[i].max_px), bw, y1 - to_y(bars[i].max_px));
      canvas.SetColour(kMaxColour);
      cairo_fill(cr);
      canvas.Text(fmt::format("{:.2f}", bars[i].rms_px), cx - 0.5 * bw, to_y(bars[i].rms_px) - 2.0,
                  TextStyle{0.85 * kFontPt, false, kInkColour, 1.0}, HAlign::kCentre, VAlign::kBottom);
      canvas.Text(bars[i].camera, cx, y1 + 3.0, body, HAlign::kCentre, VAlign::kTop);
      canvas.Text(fmt::format("{} points", bars[i].num_points), cx, y1 + 4.0 + 1.2 * kFontPt,
                  TextStyle{0.8 * kFontPt, false, {0.4, 0.4, 0.4}, 1.0}, HAlign::kCentre, VAlign::kTop);
    }
    if (threshold_px > 0.0) {
      const double dash[] = {4.0, 2.5};
      cairo_set_dash(cr, dash, 2, 0.0);
      canvas.SetColour({0.84, 0.15, 0.16});
      cairo_set_line_width(cr, 0.9);
      cairo_move_to(cr, x0, to_y(threshold_px));
      cairo_line_to(cr, x1, to_y(threshold_px));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
      canvas.Text(fmt::format("threshold {:g} px", threshold_px), x1, to_y(threshold_px) - 2.0,
                  TextStyle{kFontPt, false, {0.84, 0.15, 0.16}, 1.0}, HAlign::kRight, VAlign::kBottom);
    }
    canvas.SetColour(kInkColour);
    cairo_set_line_width(cr, 0.8);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x0, y1);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
    // Key: RMS (dark) and max (light) bars.
    const double ky = y0 - 1.2 * kFontPt;
    cairo_rectangle(cr, x1 - 120.0, ky - 4.0, 8.0, 8.0);
    canvas.SetColour(kRmsColour);
    cairo_fill(cr);
    canvas.Text("RMS", x1 - 108.0, ky, body, HAlign::kLeft, VAlign::kMiddle);
    cairo_rectangle(cr, x1 - 70.0, ky - 4.0, 8.0, 8.0);
    canvas.SetColour(kMaxColour);
    cairo_fill(cr);
    canvas.Text("max", x1 - 58.0, ky, body, HAlign::kLeft, VAlign::kMiddle);
  });
}

}  // namespace mvtrack
