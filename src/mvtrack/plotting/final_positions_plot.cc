// The `finalpositions` plot: where every object is at the end of the trial.

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "mvtrack/plotting/plot_internal.h"
#include "mvtrack/plotting/trajectory_plot.h"

namespace mvtrack {
namespace {

constexpr double kLeaderMinPt = 4.0;  // a label moved further than this gets a leader line

// Ellipse of `sigmas` standard deviations of the x-y covariance, as a closed path.
void EllipsePath(cairo_t* cr, const Eigen::Vector2d& centre_pt, const Eigen::Matrix3d& covariance_m2, double sigmas,
                 double pt_per_m) {
  Eigen::Matrix2d cov = covariance_m2.topLeftCorner<2, 2>();
  cov(1, 0) = cov(0, 1) = 0.5 * (cov(0, 1) + cov(1, 0));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d ev = eig.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  const double a = sigmas * std::sqrt(ev(1)) * pt_per_m, b = sigmas * std::sqrt(ev(0)) * pt_per_m;
  if (!(a > 0.0) || !std::isfinite(a)) return;
  cairo_save(cr);
  cairo_translate(cr, centre_pt.x(), centre_pt.y());
  cairo_rotate(cr, std::atan2(-major.y(), major.x()));  // page y points down
  cairo_scale(cr, a, std::max(b, 1e-3));
  cairo_new_path(cr);
  cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * M_PI);
  cairo_restore(cr);
}

// The point of `box` nearest to (x, y): where a leader line meets its label.
Eigen::Vector2d NearestOnBox(const PlotRect& box, double x, double y) {
  return {std::clamp(x, box.x0, box.x1), std::clamp(y, box.y0, box.y1)};
}

}  // namespace

FinalErrors ComputeFinalErrors(const std::vector<FinalPosition>& finals, const std::vector<GroundTruthRow>& truth,
                               const SceneConfig& scene) {
  FinalErrors errors;
  std::map<int, const GroundTruthRow*> last_row;
  for (const auto& row : truth) {
    auto& slot = last_row[row.object_id];
    if (!slot || row.frame >= slot->frame) slot = &row;
  }
  for (const auto& [id, row] : last_row) {
    errors.true_final_in_world.push_back(row->position_in_world);
    // The truth holds true (unmerged) classes; tracks carry merged ones ("salt" → "salt/sugar").
    errors.true_final_class.push_back(scene.MergedClassName(row->class_name));
  }
  struct Pair {
    double distance_m;
    size_t truth_index, final_index;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < errors.true_final_in_world.size(); ++t)
    for (size_t f = 0; f < finals.size(); ++f)
      if (finals[f].alive && finals[f].tracklet->class_name == errors.true_final_class[t])
        pairs.push_back({(finals[f].point->position_in_world - errors.true_final_in_world[t]).norm(), t, f});
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return std::tie(a.distance_m, a.truth_index, a.final_index) < std::tie(b.distance_m, b.truth_index, b.final_index);
  });
  std::vector<bool> truth_used(errors.true_final_in_world.size(), false), final_used(finals.size(), false);
  std::vector<double> distances;
  for (const auto& p : pairs) {
    if (truth_used[p.truth_index] || final_used[p.final_index]) continue;
    truth_used[p.truth_index] = final_used[p.final_index] = true;
    errors.matches.push_back({p.final_index, errors.true_final_in_world[p.truth_index], p.distance_m});
    distances.push_back(p.distance_m);
  }
  if (!distances.empty()) {
    std::sort(distances.begin(), distances.end());
    const size_t n = distances.size();
    errors.median_m = n % 2 ? distances[n / 2] : 0.5 * (distances[n / 2 - 1] + distances[n / 2]);
    errors.max_m = distances.back();
  }
  return errors;
}

void PlotFinalPositions(const SceneConfig& scene, const std::vector<Camera>& cameras, const CameraPoses* offsets,
                        const std::vector<Tracklet>& tracklets, const std::vector<GroundTruthRow>* truth,
                        const PlotOptions& options, const std::filesystem::path& out_png_or_svg) {
  const PlotScene input{scene, cameras, offsets, tracklets, truth};
  const PlotLayout layout = ComputePlotLayout(input, options, PlotKind::kFinalPositions);
  const Legend legend = BuildLegend(input, options, PlotKind::kFinalPositions);
  const std::map<std::string, int> styles = ClassStyles(scene, tracklets);
  const std::vector<FinalPosition> finals = FinalPositions(tracklets, options);
  const bool show_truth = options.show_truth && truth && !truth->empty();
  const FinalErrors errors = show_truth ? ComputeFinalErrors(finals, *truth, scene) : FinalErrors{};
  int num_alive = 0;
  for (const auto& f : finals) num_alive += f.alive ? 1 : 0;
  const int last_frame = LastFrame(tracklets);

  std::string title = options.trial_name.empty() ? "final positions" : options.trial_name + " · final positions";
  std::string subtitle = fmt::format("{} objects tracked to the end", num_alive);
  if (last_frame >= 0) subtitle += fmt::format(" (frame {}, {:.1f} s)", last_frame, last_frame / scene.fps);
  if (static_cast<size_t>(num_alive) < finals.size())
    subtitle += fmt::format(" · {} tracklets ended earlier{}", finals.size() - static_cast<size_t>(num_alive),
                            options.show_ended_tracklets ? " (hollow)" : " (not shown)");
  if (show_truth) subtitle += " · ×: true final position";

  RenderFigure(out_png_or_svg, layout.width_pt, layout.height_pt, layout.scale, [&](Canvas& canvas) {
    cairo_t* cr = canvas.cr();
    DrawTitle(canvas, layout, title, subtitle, options);
    DrawGrid(canvas, layout, options);
    LabelPlacer labels(layout.axes_pt);
    const double r = 0.42 * options.font_size_pt;
    cairo_save(cr);
    ClipToAxes(canvas, layout);
    DrawLandmarks(canvas, layout, input, options, &labels);
    if (options.ellipse_sigmas > 0.0)
      for (const auto& f : finals) {
        if (!f.alive) continue;
        const Rgb colour = StyleColour(styles.at(f.tracklet->class_name));
        EllipsePath(cr, layout.PointFromWorld(f.point->position_in_world.head<2>()), f.point->covariance_m2,
                    options.ellipse_sigmas, layout.pt_per_m);
        canvas.SetColour(colour, 0.15);
        cairo_fill_preserve(cr);
        canvas.SetColour(colour, 0.7);
        cairo_set_line_width(cr, 0.5);
        cairo_stroke(cr);
      }
    if (show_truth) {
      canvas.SetColour(kTruthGrey);
      cairo_set_line_width(cr, 0.6);
      for (const auto& m : errors.matches) {
        const Eigen::Vector2d a = layout.PointFromWorld(m.truth_in_world.head<2>());
        const Eigen::Vector2d b = layout.PointFromWorld(finals[m.final_index].point->position_in_world.head<2>());
        cairo_move_to(cr, a.x(), a.y());
        cairo_line_to(cr, b.x(), b.y());
      }
      cairo_stroke(cr);
      cairo_set_line_width(cr, 1.0);
      for (const auto& t : errors.true_final_in_world) {
        const Eigen::Vector2d p = layout.PointFromWorld(t.head<2>());
        const double c = 0.8 * r;
        cairo_move_to(cr, p.x() - c, p.y() - c);
        cairo_line_to(cr, p.x() + c, p.y() + c);
        cairo_move_to(cr, p.x() - c, p.y() + c);
        cairo_line_to(cr, p.x() + c, p.y() - c);
      }
      cairo_stroke(cr);
    }
    std::vector<std::pair<Eigen::Vector2d, const FinalPosition*>> marks;
    for (const auto& f : finals) {
      if (!f.alive && !options.show_ended_tracklets) continue;
      const int style = styles.at(f.tracklet->class_name);
      const Rgb colour = StyleColour(style);
      const Eigen::Vector2d p = layout.PointFromWorld(f.point->position_in_world.head<2>());
      if (f.alive) {
        canvas.Marker(StyleMarker(style), p.x(), p.y(), r, colour, 1.0, Darker(colour, 0.5), 0.6);
        labels.AddObstacle({p.x() - r, p.y() - r, p.x() + r, p.y() + r});
        marks.emplace_back(p, &f);
      } else {
        canvas.Marker(StyleMarker(style), p.x(), p.y(), 0.75 * r, {1.0, 1.0, 1.0}, 0.0, colour, 0.8);
      }
    }
    DrawCameras(canvas, layout, input, options, &labels);
    // Labels top to bottom, left to right, so the placement is deterministic and tidy.
    std::sort(marks.begin(), marks.end(), [](const auto& a, const auto& b) {
      return std::tie(a.first.y(), a.first.x()) < std::tie(b.first.y(), b.first.x());
    });
    TextStyle style = BodyText(options, 0.9);
    for (const auto& [p, f] : marks) {
      const std::string& text = f->tracklet->class_name;
      const TextSize size = MeasureText(text, style);
      const PlotRect box = labels.Place(p.x(), p.y(), size.width + 2.0, size.height(), r + 1.5);
      const Eigen::Vector2d end = NearestOnBox(box, p.x(), p.y());
      if ((end - p).norm() > r + kLeaderMinPt) {
        const Eigen::Vector2d start = p + r * (end - p).normalized();
        cairo_move_to(cr, start.x(), start.y());
        cairo_line_to(cr, end.x(), end.y());
        canvas.SetColour({0.55, 0.55, 0.55});
        cairo_set_line_width(cr, 0.5);
        cairo_stroke(cr);
      }
      // A white halo keeps labels legible over grid, outlines and ellipses.
      cairo_rectangle(cr, box.x0, box.y0, box.width(), box.height());
      canvas.SetColour({1.0, 1.0, 1.0}, 0.75);
      cairo_fill(cr);
      canvas.Text(text, box.x0 + 1.0, box.y0 + size.ascent, style);
    }
    cairo_restore(cr);
    DrawAxesFrame(canvas, layout, options);
    DrawLegend(canvas, legend, layout, options);
  });
}

}  // namespace mvtrack
