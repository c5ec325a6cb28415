#pragma once
// The part of the world where tracked objects can be (issue 14): a prism over a floor polygon
// between two heights. By default it is derived from the rig: the floor polygon is the x, y
// bounding box of the landmarks and camera centres grown by a margin, from the floor (the
// lowest landmark, at most z = 0) to a ceiling a little above the highest camera. A config
// may give a box or a floor polygon with heights instead. A track that leaves it is ended;
// a detection whose ray never enters it cannot start a track.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

// The `tracking: volume:` section.
struct TrackingVolumeOptions {
  bool enabled = true;
  // Explicit extent. Empty: derived. min_m / max_m: [x, y, z] corners of a box; when
  // floor_polygon_m is given its x, y replace the box's (z from min_m/max_m or derived).
  std::vector<double> min_m;
  std::vector<double> max_m;
  std::vector<double> floor_polygon_m;  // x0, y0, x1, y1, ... (>= 3 corners, any winding)
  // Derived extent: margin around landmarks and cameras, and the ceiling's height above the
  // highest camera.
  double margin_m = 0.5;
  double ceiling_above_cameras_m = 0.5;
  // A track ends once its position is further than this outside the volume: the volume says
  // where objects are born; an object measured at its edge keeps its track until it has
  // clearly left (0: at the boundary).
  double end_margin_m = 0.0;

  template <typename V>
  void VisitFields(V& v) {
    v("enabled", enabled, "end tracks that leave the volume; ignore rays that miss it");
    v("min_m", min_m, "box corner [x, y, z] (empty: derived from landmarks and cameras) [m]");
    v("max_m", max_m, "box corner [x, y, z] (empty: derived) [m]");
    v("floor_polygon_m", floor_polygon_m, "floor outline x0, y0, x1, y1, ... replacing the box's x, y (empty: none) [m]");
    v("margin_m", margin_m, "derived volume: margin around the landmarks and camera centres [m]");
    v("ceiling_above_cameras_m", ceiling_above_cameras_m, "derived volume: ceiling above the highest camera [m]");
    v("end_margin_m", end_margin_m, "a track ends once it is further than this outside the volume (0: at its boundary) [m]");
  }
  void Check() const;
};

class TrackingVolume {
 public:
  // Everything (a disabled volume).
  TrackingVolume() = default;
  // A prism over `floor_polygon` (x, y corners) from min_z to max_z.
  TrackingVolume(std::vector<Eigen::Vector2d> floor_polygon, double min_z_m, double max_z_m);

  // From the options, the scene's landmarks and the cameras' centres.
  static TrackingVolume FromOptions(const TrackingVolumeOptions& options, const SceneConfig& scene,
                                    const std::vector<Camera>& cameras);

  bool bounded() const { return !polygon_.empty(); }
  bool Contains(const Eigen::Vector3d& point_in_world) const;
  // How far the point is outside: 0 inside, else its distance to the volume's surface (to
  // the floor polygon's edges, the floor or the ceiling) [m]. +infinity for a non-finite point.
  double DistanceOutside(const Eigen::Vector3d& point_in_world) const;
  // The ray's parameter range [t_enter, t_exit] (metres, t > 0: in front of its origin)
  // inside the volume, or nullopt when it never enters it. Convex or not, the range spans
  // the first entry to the last exit.
  std::optional<std::pair<double, double>> RayInterval(const Ray& ray) const;
  bool RayMeets(const Ray& ray) const { return RayInterval(ray).has_value(); }
  // Whether a track at the point has left the volume: it is further outside than the
  // options' end_margin_m (0 for a volume not made from options).
  bool HasLeft(const Eigen::Vector3d& point_in_world) const { return DistanceOutside(point_in_world) > end_margin_m_; }

  const std::vector<Eigen::Vector2d>& floor_polygon() const { return polygon_; }
  double min_z_m() const { return min_z_; }
  double max_z_m() const { return max_z_; }

 private:
  bool ContainsXy(const Eigen::Vector2d& xy) const;

  std::vector<Eigen::Vector2d> polygon_;  // empty: unbounded
  double min_z_ = 0.0, max_z_ = 0.0;
  double end_margin_m_ = 0.0;
};

}  // namespace mvtrack
