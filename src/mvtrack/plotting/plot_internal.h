#pragma once
// Internal to the plotting module: the pieces both top-down plots share (layout helpers,
// legend, axes, landmarks, cameras, truth, label placement).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mvtrack/plotting/canvas.h"
#include "mvtrack/plotting/palette.h"
#include "mvtrack/plotting/trajectory_plot.h"

namespace mvtrack {

inline const Rgb kInk{0.13, 0.13, 0.13};
inline const Rgb kGridGrey{0.90, 0.90, 0.90};
inline const Rgb kFrameGrey{0.78, 0.78, 0.78};
inline const Rgb kLandmarkFill{0.945, 0.937, 0.918};
inline const Rgb kLandmarkEdge{0.45, 0.43, 0.40};
inline const Rgb kTruthGrey{0.42, 0.42, 0.42};
inline const Rgb kCameraInk{0.20, 0.20, 0.24};

struct LegendEntry {
  enum class Kind { kHeading, kLine, kMarker, kHollowMarker, kPatch, kCamera, kTruth, kCross, kText };
  Kind kind = Kind::kText;
  std::string text;
  Rgb colour = kInk;
  MarkerShape shape = MarkerShape::kCircle;
  double alpha = 1.0;
};

struct Legend {
  std::vector<LegendEntry> entries;
};

// Width and height in points of the legend laid out in as many columns as `max_height_pt` needs.
struct LegendSize {
  double width = 0.0;
  double height = 0.0;
  int rows_per_column = 1;
  std::vector<double> column_widths;
};
LegendSize MeasureLegend(const Legend& legend, const PlotOptions& options, double max_height_pt);
void DrawLegend(Canvas& canvas, const Legend& legend, const PlotLayout& layout, const PlotOptions& options);

// The legend of a plot kind: classes present (with counts), scene symbols, opacity key.
Legend BuildLegend(const PlotScene& input, const PlotOptions& options, PlotKind kind);

// A tracklet's end position; `alive` when it reaches the end of the trial (PlotOptions).
struct FinalPosition {
  const Tracklet* tracklet = nullptr;
  const TrajectoryPoint* point = nullptr;
  bool alive = true;
};
std::vector<FinalPosition> FinalPositions(const std::vector<Tracklet>& tracklets, const PlotOptions& options);
// Last frame of any tracklet (or truth row); -1 when there is none.
int LastFrame(const std::vector<Tracklet>& tracklets);

// A landmark point's floor position, shifted by its group's solved offset when given.
Eigen::Vector2d LandmarkXy(const LandmarkGroup& group, const LandmarkPoint& point, const CameraPoses* offsets);

// Picks label positions that avoid each other and the obstacles added (markers, other labels).
class LabelPlacer {
 public:
  explicit LabelPlacer(const PlotRect& bounds) : bounds_(bounds) {}
  void AddObstacle(const PlotRect& rect) { obstacles_.push_back(rect); }
  // A box of w×h near the anchor: the first free spot on rings of growing radius around it
  // (starting at `gap`), else the spot with the least overlap. The box becomes an obstacle.
  PlotRect Place(double anchor_x, double anchor_y, double w, double h, double gap);

 private:
  double OverlapArea(const PlotRect& rect) const;
  PlotRect bounds_;
  std::vector<PlotRect> obstacles_;
};

// A camera symbol at (x, y) in points: a wedge opening along `view_dir_page` (unit, page
// coordinates) or, when the camera looks (nearly) straight down, a ringed dot.
void DrawCameraIcon(Canvas& canvas, double x, double y, const std::optional<Eigen::Vector2d>& view_dir_page,
                    double size_pt);

void DrawTitle(Canvas& canvas, const PlotLayout& layout, const std::string& title, const std::string& subtitle,
               const PlotOptions& options);
void DrawGrid(Canvas& canvas, const PlotLayout& layout, const PlotOptions& options);
void DrawAxesFrame(Canvas& canvas, const PlotLayout& layout, const PlotOptions& options);
void DrawLandmarks(Canvas& canvas, const PlotLayout& layout, const PlotScene& input, const PlotOptions& options,
                   LabelPlacer* labels);
void DrawCameras(Canvas& canvas, const PlotLayout& layout, const PlotScene& input, const PlotOptions& options,
                 LabelPlacer* labels);
void DrawTruthPaths(Canvas& canvas, const PlotLayout& layout, const std::vector<GroundTruthRow>& truth,
                    const PlotOptions& options);
void ClipToAxes(Canvas& canvas, const PlotLayout& layout);

// Text style of the plots' body text scaled by `factor`.
TextStyle BodyText(const PlotOptions& options, double factor = 1.0, bool bold = false);

}  // namespace mvtrack

namespace mvtrack {

// Final positions against the truth, for the picture: each true object's last position
// matched to the nearest alive final position of its class (greedy on distance, one to one),
// drawn as a line with the median and largest distance in the legend. Whether an object
// "ends within r of its true final position" is a metric with one definition, the
// evaluation's (identity matching; evaluation/position_errors.h), which `mvtrack evaluate`
// and the demo report; the plot does not count it again.
struct FinalMatch {
  size_t final_index = 0;  // into FinalPositions()
  Eigen::Vector3d truth_in_world = Eigen::Vector3d::Zero();
  double error_m = 0.0;
};
struct FinalErrors {
  std::vector<FinalMatch> matches;
  std::vector<Eigen::Vector3d> true_final_in_world;  // every true object's last position
  std::vector<std::string> true_final_class;
  double median_m = 0.0;
  double max_m = 0.0;
};
FinalErrors ComputeFinalErrors(const std::vector<FinalPosition>& finals, const std::vector<GroundTruthRow>& truth,
                               const SceneConfig& scene);

}  // namespace mvtrack
