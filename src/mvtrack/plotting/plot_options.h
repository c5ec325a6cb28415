#pragma once
// Options of the top-down trajectory and final-position plots. Sizes of text and lines are
// in points (1/72 inch); `scale` is the number of PNG pixels per point, so the same figure
// renders sharp at any resolution and the SVG keeps the layout in points.

#include <string>

#include "mvtrack/util/error.h"

namespace mvtrack {

struct PlotOptions {
  static constexpr const char* kSection = "plotting";  // rig config section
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
  std::string trial_name;  // shown in the title ("s028t01"); empty: no name

  template <typename V>
  void VisitFields(V& v) {
    v("width_px", width_px, "PNG width [px]");
    v("height_px", height_px, "PNG height [px]");
    v("scale", scale, "PNG pixels per point (2 = retina)");
    v("margin_pt", margin_pt, "outer margin [pt]");
    v("font_size_pt", font_size_pt, "text size [pt]");
    v("line_width_pt", line_width_pt, "trajectory line width [pt]");
    v("sigma_opaque_m", sigma_opaque_m, "position sigma at or below which a path is opaque [m]");
    v("sigma_faint_m", sigma_faint_m, "position sigma at or above which a path is drawn with min_alpha [m]");
    v("min_alpha", min_alpha, "opacity of the most uncertain parts of a path (0..1]");
    v("extent_margin_m", extent_margin_m, "floor margin around landmarks, cameras and tracks [m]");
    v("show_truth", show_truth, "draw the ground-truth paths underneath, when the trial has them");
    v("show_cameras", show_cameras, "draw the cameras");
    v("alive_tolerance_frames", alive_tolerance_frames,
      "a tracklet ending within this many frames of the trial's end is alive [frames]");
    v("show_ended_tracklets", show_ended_tracklets, "draw tracklets that ended early as hollow markers");
    v("ellipse_sigmas", ellipse_sigmas, "final-position uncertainty ellipse at this many sigma (0: none)");
    v("trial_name", trial_name, "name shown in the title (empty: none)");
  }

  void Check() const {
    MVTRACK_CHECK_OPTION(width_px >= 200 && width_px <= 20000, "plotting.width_px must be in [200, 20000], got {}", width_px);
    MVTRACK_CHECK_OPTION(height_px >= 150 && height_px <= 20000, "plotting.height_px must be in [150, 20000], got {}", height_px);
    MVTRACK_CHECK_OPTION(scale > 0.1 && scale <= 20.0, "plotting.scale must be in (0.1, 20], got {}", scale);
    MVTRACK_CHECK_OPTION(margin_pt >= 0.0, "plotting.margin_pt must be >= 0, got {}", margin_pt);
    MVTRACK_CHECK_OPTION(font_size_pt > 1.0 && font_size_pt < 100.0, "plotting.font_size_pt must be in (1, 100), got {}", font_size_pt);
    MVTRACK_CHECK_OPTION(line_width_pt > 0.0, "plotting.line_width_pt must be > 0, got {}", line_width_pt);
    MVTRACK_CHECK_OPTION(sigma_opaque_m > 0.0 && sigma_faint_m > sigma_opaque_m,
                         "plotting.sigma_faint_m must exceed sigma_opaque_m > 0, got {} and {}", sigma_faint_m, sigma_opaque_m);
    MVTRACK_CHECK_OPTION(min_alpha > 0.0 && min_alpha <= 1.0, "plotting.min_alpha must be in (0, 1], got {}", min_alpha);
    MVTRACK_CHECK_OPTION(extent_margin_m >= 0.0, "plotting.extent_margin_m must be >= 0, got {}", extent_margin_m);
    MVTRACK_CHECK_OPTION(alive_tolerance_frames >= 0, "plotting.alive_tolerance_frames must be >= 0, got {}", alive_tolerance_frames);
    MVTRACK_CHECK_OPTION(ellipse_sigmas >= 0.0, "plotting.ellipse_sigmas must be >= 0, got {}", ellipse_sigmas);
  }
};

}  // namespace mvtrack
