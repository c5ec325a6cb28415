#pragma once
// Options of the top-down trajectory and final-position plots. Sizes of text and lines are
// in points (1/72 inch); `scale` is the number of PNG pixels per point, so the same figure
// renders sharp at any resolution and the SVG keeps the layout in points.

#include <string>

#include "mvtrack/util/error.h"

namespace mvtrack {

struct PlotOptions {
  int width_px = 1600;   // PNG size; the SVG is width_px / scale points wide
  int height_px = 1200;
  double scale = 2.0;    // PNG pixels per point (2 = "retina")
  double margin_pt = 10.0;
  double font_size_pt = 8.5;
  double line_width_pt = 1.1;
  // Opacity from the position covariance: σ = sqrt(trace(Σ)/3). σ at or below
  // sigma_opaque_m draws opaque, at or above sigma_faint_m draws with min_alpha, log-linear
  // in between, so uncertain parts of a path fade.
  double sigma_opaque_m = 0.02;
  double sigma_faint_m = 0.25;
  double min_alpha = 0.12;
  // Floor margin around landmarks, cameras and tracks (metres).
  double extent_margin_m = 0.35;
  bool show_truth = true;        // ground-truth paths, when given
  bool show_cameras = true;
  // Final positions: a tracklet is "alive at the end" when its last frame is within this many
  // frames of the last frame of the trial; others are drawn as hollow markers.
  int alive_tolerance_frames = 150;
  bool show_ended_tracklets = true;
  // Final positions: uncertainty ellipse at this many σ of the x-y covariance (0: none).
  double ellipse_sigmas = 2.0;
  // A final position within this distance of the true final position counts as correct in
  // the error summary (5 cm, as evaluation.final_position_radius_m).
  double final_error_threshold_m = 0.05;
  std::string trial_name;  // shown in the title ("s028t01"); empty: no name

  template <typename V>
  void VisitFields(V& v) {
    v("width_px", width_px);
    v("height_px", height_px);
    v("scale", scale);
    v("margin_pt", margin_pt);
    v("font_size_pt", font_size_pt);
    v("line_width_pt", line_width_pt);
    v("sigma_opaque_m", sigma_opaque_m);
    v("sigma_faint_m", sigma_faint_m);
    v("min_alpha", min_alpha);
    v("extent_margin_m", extent_margin_m);
    v("show_truth", show_truth);
    v("show_cameras", show_cameras);
    v("alive_tolerance_frames", alive_tolerance_frames);
    v("show_ended_tracklets", show_ended_tracklets);
    v("ellipse_sigmas", ellipse_sigmas);
    v("final_error_threshold_m", final_error_threshold_m);
    v("trial_name", trial_name);
  }

  void Check() const {
    MVTRACK_CHECK_OPTION(width_px >= 200 && width_px <= 20000, "plot.width_px must be in [200, 20000], got {}", width_px);
    MVTRACK_CHECK_OPTION(height_px >= 150 && height_px <= 20000, "plot.height_px must be in [150, 20000], got {}", height_px);
    MVTRACK_CHECK_OPTION(scale > 0.1 && scale <= 20.0, "plot.scale must be in (0.1, 20], got {}", scale);
    MVTRACK_CHECK_OPTION(margin_pt >= 0.0, "plot.margin_pt must be >= 0, got {}", margin_pt);
    MVTRACK_CHECK_OPTION(font_size_pt > 1.0 && font_size_pt < 100.0, "plot.font_size_pt must be in (1, 100), got {}", font_size_pt);
    MVTRACK_CHECK_OPTION(line_width_pt > 0.0, "plot.line_width_pt must be > 0, got {}", line_width_pt);
    MVTRACK_CHECK_OPTION(sigma_opaque_m > 0.0 && sigma_faint_m > sigma_opaque_m,
                         "plot: need 0 < sigma_opaque_m < sigma_faint_m, got {} and {}", sigma_opaque_m, sigma_faint_m);
    MVTRACK_CHECK_OPTION(min_alpha > 0.0 && min_alpha <= 1.0, "plot.min_alpha must be in (0, 1], got {}", min_alpha);
    MVTRACK_CHECK_OPTION(extent_margin_m >= 0.0, "plot.extent_margin_m must be >= 0, got {}", extent_margin_m);
    MVTRACK_CHECK_OPTION(alive_tolerance_frames >= 0, "plot.alive_tolerance_frames must be >= 0, got {}", alive_tolerance_frames);
    MVTRACK_CHECK_OPTION(ellipse_sigmas >= 0.0, "plot.ellipse_sigmas must be >= 0, got {}", ellipse_sigmas);
    MVTRACK_CHECK_OPTION(final_error_threshold_m > 0.0, "plot.final_error_threshold_m must be > 0, got {}", final_error_threshold_m);
  }
};

}  // namespace mvtrack
