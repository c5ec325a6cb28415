#pragma once
// The picture of `mvtrack compare`: mvtrack's trajectories against a reference system's
// (motion capture), readable where the paper's overlay was not:
// - top-down (x-y, equal scale, landmark outlines for orientation) and side (x-z) views with
//   every compared body's tracker path solid and its reference path (offset removed) dashed,
//   in the body's class colour;
// - per body, the distance between the two over time, with the reference's dropouts shaded
//   grey, the tracker's gaps shaded orange and carried periods marked under the axis; the
//   title line gives the time offset and the body's RMSE.
// PNG or SVG by the extension, written atomically.

#include <filesystem>

#include "mvtrack/evaluation/reference_compare.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/plotting/plot_options.h"

namespace mvtrack {

// Throws OptionError for bad options or another extension than .png/.svg.
void PlotReferenceComparison(const CompareReport& report, const SceneConfig& scene, const PlotOptions& options,
                             const std::filesystem::path& out_png_or_svg);

}  // namespace mvtrack
