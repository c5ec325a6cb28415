#include "mvtrack/plotting/dataset_plot.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "mvtrack/plotting/canvas.h"

namespace mvtrack {

namespace {

constexpr double kPanelHeightPt = 110.0;
constexpr double kLeftPt = 58.0;
constexpr double kRightPt = 16.0;
constexpr double kTopPt = 30.0;
constexpr double kBottomPt = 52.0;
constexpr double kGapPt = 14.0;
const Rgb kOkColour{0.26, 0.45, 0.70};
const Rgb kFailedColour{0.80, 0.20, 0.18};

// A "nice" upper axis limit above `v` (1, 2 or 5 times a power of ten).
double NiceMax(double v) {
  if (v <= 0) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= v) return m * p;
  return 10.0 * p;
}

void DrawPanel(Canvas& canvas, double top, double width, const std::string& label,
               const std::vector<DatasetTrialBar>& bars, const std::function<double(const DatasetTrialBar&)>& value) {
  cairo_t* cr = canvas.cr();
  double vmax = 0.0;
  for (const auto& b : bars) vmax = std::max(vmax, value(b));
  vmax = NiceMax(vmax * 1.05);
  const double plot_w = width - kLeftPt - kRightPt;
  const TextStyle small{7.0, false, {0.25, 0.25, 0.25}, 1.0};
  // Grid and axis labels.
  for (int i = 0; i <= 4; ++i) {
    const double y = top + kPanelHeightPt * (1.0 - i / 4.0);
    canvas.SetColour({0.85, 0.85, 0.85});
    cairo_set_line_width(cr, 0.5);
    cairo_move_to(cr, kLeftPt, y);
    cairo_line_to(cr, kLeftPt + plot_w, y);
    cairo_stroke(cr);
    canvas.Text(fmt::format("{:g}", vmax * i / 4.0), kLeftPt - 4, y, small, HAlign::kRight, VAlign::kMiddle);
  }
  canvas.Text(label, 12, top + kPanelHeightPt / 2, TextStyle{8.0, true, {0.1, 0.1, 0.1}, 1.0}, HAlign::kCentre,
              VAlign::kMiddle, M_PI / 2);
  const double slot = plot_w / std::max<size_t>(1, bars.size());
  for (size_t i = 0; i < bars.size(); ++i) {
    const double v = value(bars[i]);
    const double h = kPanelHeightPt * std::clamp(v / vmax, 0.0, 1.0);
    const double x = kLeftPt + slot * (static_cast<double>(i) + 0.15);
    canvas.SetColour(bars[i].ok ? kOkColour : kFailedColour);
    cairo_rectangle(cr, x, top + kPanelHeightPt - h, slot * 0.7, h);
    cairo_fill(cr);
    if (!bars[i].ok)
      canvas.Text("failed", x + slot * 0.35, top + kPanelHeightPt - 3, TextStyle{6.0, true, kFailedColour, 1.0},
                  HAlign::kLeft, VAlign::kMiddle, M_PI / 2);
  }
  canvas.SetColour({0.3, 0.3, 0.3});
  cairo_set_line_width(cr, 0.8);
  cairo_move_to(cr, kLeftPt, top + kPanelHeightPt);
  cairo_line_to(cr, kLeftPt + plot_w, top + kPanelHeightPt);
  cairo_stroke(cr);
}

}  // namespace

void PlotDatasetSummary(const std::vector<DatasetTrialBar>& bars, const std::string& title,
                        const std::filesystem::path& out_png_or_svg) {
  const double width = std::max(360.0, kLeftPt + kRightPt + 14.0 * static_cast<double>(bars.size()));
  const double height = kTopPt + 3 * kPanelHeightPt + 2 * kGapPt + kBottomPt;
  int failed = 0;
  for (const auto& b : bars) failed += b.ok ? 0 : 1;
  RenderFigure(out_png_or_svg, width, height, 2.0, [&](Canvas& canvas) {
    canvas.Text(fmt::format("{}: {} trials, {} failed", title, bars.size(), failed), kLeftPt, 18,
                TextStyle{10.0, true, {0.1, 0.1, 0.1}, 1.0});
    DrawPanel(canvas, kTopPt, width, "calib. RMS [px]", bars, [](const DatasetTrialBar& b) { return b.calibration_rms_px; });
    DrawPanel(canvas, kTopPt + kPanelHeightPt + kGapPt, width, "tracklets", bars,
              [](const DatasetTrialBar& b) { return static_cast<double>(b.tracklets); });
    DrawPanel(canvas, kTopPt + 2 * (kPanelHeightPt + kGapPt), width, "time [s]", bars,
              [](const DatasetTrialBar& b) { return b.seconds; });
    const double plot_w = width - kLeftPt - kRightPt;
    const double slot = plot_w / std::max<size_t>(1, bars.size());
    const double base = kTopPt + 3 * kPanelHeightPt + 2 * kGapPt + 4;
    for (size_t i = 0; i < bars.size(); ++i)
      canvas.Text(bars[i].label, kLeftPt + slot * (static_cast<double>(i) + 0.5), base,
                  TextStyle{6.5, false, {0.2, 0.2, 0.2}, 1.0}, HAlign::kRight, VAlign::kMiddle, M_PI / 2);
  });
}

}  // namespace mvtrack
