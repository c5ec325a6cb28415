#include "mvtrack/ui/viewer_data.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>

#include <fmt/format.h>

#include "mvtrack/plotting/palette.h"
#include "mvtrack/ui/viewer_projection.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

std::string HexColour(const Rgb& c) {
  auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(c.r), byte(c.g), byte(c.b));
}

bool NearImage(const Camera& camera, const Eigen::Vector2d& px, double margin) {
  const double mx = margin * camera.intrinsics().width_px, my = margin * camera.intrinsics().height_px;
  return px.x() >= -mx && px.y() >= -my && px.x() <= camera.intrinsics().width_px + mx &&
         px.y() <= camera.intrinsics().height_px + my;
}

// A finite number for JSON (NaN/inf would make the document invalid).
double Finite(double v) { return std::isfinite(v) ? v : 0.0; }

// Points per metre along a landmark outline's edges, so distortion bends them as in the image.
constexpr double kOutlineSamplesPerMetre = 20.0;

// Each group's outline in the camera's image as a polyline (closed; broken where a point does
// not project), [[u, v], …] per piece.
Json ProjectedOutlines(const Camera& camera, const std::vector<LandmarkGroup>& groups,
                       double samples_per_metre = kOutlineSamplesPerMetre) {
  Json out = Json::array();
  for (const LandmarkGroup& g : groups) {
    std::vector<Eigen::Vector3d> corners;
    for (const std::string& name : g.outline)
      if (const LandmarkPoint* p = g.Find(name)) corners.push_back(p->position_in_world);
    if (corners.size() < 2) continue;
    Json piece = Json::array();
    for (size_t i = 0; i <= corners.size(); ++i) {
      const Eigen::Vector3d& a = corners[i % corners.size()];
      const Eigen::Vector3d& b = corners[(i + 1) % corners.size()];
      const int n = i == corners.size() ? 1 : std::max(1, static_cast<int>((b - a).norm() * samples_per_metre));
      for (int k = 0; k < n; ++k) {
        const auto px = camera.ProjectWorld(a + (b - a) * (static_cast<double>(k) / n));
        if (!px) {
          if (piece.size() >= 2) out.push_back(std::move(piece));
          piece = Json::array();
          continue;
        }
        piece.push_back({std::round(px->x() * 10) / 10, std::round(px->y() * 10) / 10});
      }
    }
    if (piece.size() >= 2) out.push_back(std::move(piece));
  }
  return out;
}

// Outline samples per metre in a moving camera's per-frame outlines (the picture moves with
// the head, so every frame has its own; coarser than the stationary cameras' to keep frames small).
constexpr double kMovingOutlineSamplesPerMetre = 5.0;

// The rays through the image corners in the world frame at unit depth, from the pinhole part
// of the intrinsics (a sketch of the field of view for the map; distortion left out).
Json Corners(const Camera& camera) {
  const Intrinsics& k = camera.intrinsics();
  const double w = k.width_px, h = k.height_px;
  Json out = Json::array();
  for (const auto& [u, v] : {std::pair{0.0, 0.0}, std::pair{w, 0.0}, std::pair{w, h}, std::pair{0.0, h}}) {
    const Eigen::Vector3d d = camera.world_from_cam().rotation * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
    out.push_back({std::round(d.x() * 1e4) / 1e4, std::round(d.y() * 1e4) / 1e4, std::round(d.z() * 1e4) / 1e4});
  }
  return out;
}

struct PointRef {
  int tracklet = 0;
  int point = 0;
};

}  // namespace

void ViewerOptions::Check() const {
  MVTRACK_CHECK_OPTION(std::isfinite(ellipse_sigma) && ellipse_sigma > 0.0, "viewer.ellipse_sigma must be > 0");
  MVTRACK_CHECK_OPTION(image_margin >= 0.0, "viewer.image_margin must be >= 0");
  MVTRACK_CHECK_OPTION(map_path_step_frames >= 1, "viewer.map_path_step_frames must be >= 1");
  MVTRACK_CHECK_OPTION(max_range_frames >= 1, "viewer.max_range_frames must be >= 1");
  frames.Check();
  server.Check();
}

ViewerData::ViewerData(const SceneConfig& scene, ViewerInputs inputs, const ViewerOptions& options)
    : inputs_(std::move(inputs)), options_(options) {
  options_.Check();
  MVTRACK_CHECK(inputs_.detections.size() == inputs_.cameras.size());
  MVTRACK_CHECK(inputs_.camera_paths.empty() || inputs_.camera_paths.size() == inputs_.cameras.size());
  inputs_.camera_path_sources.resize(inputs_.camera_paths.size());
  // Classes: every name that occurs, in the config's tracked order, unknown ones after by name.
  std::set<std::string> names;
  for (const auto& d : inputs_.detections) names.insert(d.class_names.begin(), d.class_names.end());
  for (const auto& t : inputs_.tracklets) names.insert(t.class_name);
  for (const auto& r : inputs_.truth) names.insert(r.class_name);
  class_names_.assign(names.begin(), names.end());
  const int num_tracked = static_cast<int>(scene.TrackedClasses().size());
  auto style = [&](const std::string& name) {
    const int i = scene.TrackedClassIndex(name);
    return i >= 0 ? i : num_tracked + static_cast<int>(std::distance(names.begin(), names.find(name)));
  };
  std::stable_sort(class_names_.begin(), class_names_.end(),
                   [&](const std::string& a, const std::string& b) { return style(a) < style(b); });
  for (size_t i = 0; i < class_names_.size(); ++i) class_index_[class_names_[i]] = static_cast<int>(i);
  BuildFrames(scene);
  BuildSummary();
  // Styles are kept in the summary only.
  Json& classes = summary_["classes"];
  for (const std::string& name : class_names_)
    classes.push_back({{"name", name}, {"tracked", scene.MergedClassName(name)}, {"colour", HexColour(StyleColour(style(name)))}});
}

int ViewerData::ClassIndex(const std::string& name) const {
  const auto it = class_index_.find(name);
  MVTRACK_CHECK(it != class_index_.end());
  return it->second;
}

bool ViewerData::IsMoving(size_t camera) const {
  return camera < inputs_.camera_paths.size() && !inputs_.camera_paths[camera].empty();
}

void ViewerData::BuildFrames(const SceneConfig& scene) {
  // A moving camera takes its pose of each frame below; a frame without one projects nothing.
  std::vector<Camera> cameras = inputs_.cameras;
  const size_t num_cameras = cameras.size();
  std::vector<size_t> moving;
  for (size_t c = 0; c < num_cameras; ++c)
    if (IsMoving(c)) moving.push_back(c);
  std::vector<bool> posed(num_cameras, true);
  int num_frames = inputs_.num_video_frames;
  for (const auto& d : inputs_.detections) num_frames = std::max(num_frames, static_cast<int>(d.frames.size()));
  for (const auto& t : inputs_.tracklets)
    if (!t.points.empty()) num_frames = std::max(num_frames, t.points.back().frame + 1);
  for (const auto& r : inputs_.truth) num_frames = std::max(num_frames, r.frame + 1);
  for (const size_t c : moving) num_frames = std::max(num_frames, static_cast<int>(inputs_.camera_paths[c].size()));

  std::vector<std::vector<PointRef>> track_points(static_cast<size_t>(num_frames));
  for (size_t t = 0; t < inputs_.tracklets.size(); ++t)
    for (size_t p = 0; p < inputs_.tracklets[t].points.size(); ++p) {
      const int f = inputs_.tracklets[t].points[p].frame;
      if (f >= 0) track_points[static_cast<size_t>(f)].push_back({static_cast<int>(t), static_cast<int>(p)});
    }
  std::vector<std::vector<const GroundTruthRow*>> truth_rows(static_cast<size_t>(num_frames));
  for (const auto& r : inputs_.truth)
    if (r.frame >= 0) truth_rows[static_cast<size_t>(r.frame)].push_back(&r);
  // Class index per camera's own class ids, and merged names for the "seen by" test.
  std::vector<std::vector<int>> det_class(num_cameras);
  std::vector<std::vector<std::string>> det_merged(num_cameras);
  for (size_t c = 0; c < num_cameras; ++c)
    for (const std::string& name : inputs_.detections[c].class_names) {
      det_class[c].push_back(ClassIndex(name));
      det_merged[c].push_back(scene.MergedClassName(name));
    }

  tracks_.clear();
  for (const Tracklet& t : inputs_.tracklets) {
    ViewerTrackSummary s;
    s.id = t.id;
    s.class_name = t.class_name;
    s.first_frame = t.points.empty() ? 0 : t.points.front().frame;
    s.last_frame = t.points.empty() ? 0 : t.points.back().frame;
    tracks_.push_back(s);
  }
  std::vector<std::vector<int>> seen(inputs_.tracklets.size(), std::vector<int>(num_cameras, 0));

  frames_.assign(static_cast<size_t>(num_frames), std::string());
  for (int f = 0; f < num_frames; ++f) {
    for (const size_t c : moving) {
      const auto& path = inputs_.camera_paths[c];
      posed[c] = static_cast<size_t>(f) < path.size() && path[static_cast<size_t>(f)].has_value();
      if (posed[c]) cameras[c].SetPose(*path[static_cast<size_t>(f)]);
    }
    std::string& s = frames_[static_cast<size_t>(f)];
    auto out = std::back_inserter(s);
    fmt::format_to(out, "{{\"f\":{},\"det\":[", f);
    for (size_t c = 0; c < num_cameras; ++c) {
      s += c ? ",[" : "[";
      const auto& frames = inputs_.detections[c].frames;
      if (static_cast<size_t>(f) < frames.size()) {
        bool first = true;
        for (const Detection& d : frames[static_cast<size_t>(f)]) {
          fmt::format_to(out, "{}[{},{:.1f},{:.1f},{:.1f},{:.1f},{:.2f}]", first ? "" : ",",
                         det_class[c][static_cast<size_t>(d.class_id)], Finite(d.x_centre_px), Finite(d.y_centre_px),
                         Finite(d.width_px), Finite(d.height_px), Finite(d.confidence));
          first = false;
        }
      }
      s += "]";
    }
    s += "],\"trk\":[";
    bool first_track = true;
    for (const PointRef& ref : track_points[static_cast<size_t>(f)]) {
      const Tracklet& t = inputs_.tracklets[static_cast<size_t>(ref.tracklet)];
      const TrajectoryPoint& p = t.points[static_cast<size_t>(ref.point)];
      const Eigen::Vector3d& x = p.position_in_world;
      fmt::format_to(out, "{}[{},{:.4f},{:.4f},{:.4f},{},[", first_track ? "" : ",", t.id, Finite(x.x()),
                     Finite(x.y()), Finite(x.z()), p.num_cameras);
      first_track = false;
      for (size_t c = 0; c < num_cameras; ++c) {
        if (c) s += ",";
        const auto e = posed[c] ? ProjectWithUncertainty(cameras[c], x, p.covariance_m2, options_.ellipse_sigma)
                                : std::nullopt;
        if (!e || !NearImage(cameras[c], e->centre_px, options_.image_margin)) {
          s += "null";
          continue;
        }
        fmt::format_to(out, "[{:.1f},{:.1f},{:.1f},{:.1f},{:.3f}]", e->centre_px.x(), e->centre_px.y(),
                       Finite(e->semi_major_px), Finite(e->semi_minor_px), e->angle_rad);
        const auto& frames = inputs_.detections[c].frames;
        if (static_cast<size_t>(f) >= frames.size()) continue;
        for (const Detection& d : frames[static_cast<size_t>(f)])
          if (det_merged[c][static_cast<size_t>(d.class_id)] == t.class_name &&
              std::abs(e->centre_px.x() - d.x_centre_px) <= 0.5 * d.width_px &&
              std::abs(e->centre_px.y() - d.y_centre_px) <= 0.5 * d.height_px) {
            ++seen[static_cast<size_t>(ref.tracklet)][c];
            break;
          }
      }
      s += "]]";
    }
    s += "],\"gt\":[";
    bool first_truth = true;
    for (const GroundTruthRow* r : truth_rows[static_cast<size_t>(f)]) {
      const Eigen::Vector3d& x = r->position_in_world;
      fmt::format_to(out, "{}[{},{:.4f},{:.4f},{:.4f},[", first_truth ? "" : ",", r->object_id, x.x(), x.y(), x.z());
      first_truth = false;
      for (size_t c = 0; c < num_cameras; ++c) {
        if (c) s += ",";
        const auto px = posed[c] ? cameras[c].ProjectWorld(x) : std::nullopt;
        if (!px || !NearImage(cameras[c], *px, options_.image_margin)) {
          s += "null";
          continue;
        }
        fmt::format_to(out, "[{:.1f},{:.1f}]", px->x(), px->y());
      }
      s += "]]";
    }
    s += "],\"mov\":[";
    bool first_moving = true;
    for (const size_t c : moving) {
      if (!posed[c]) continue;
      const Eigen::Vector3d centre = cameras[c].centre_in_world();
      const Json pose = {{"c", c},
                         {"centre", {centre.x(), centre.y(), centre.z()}},
                         {"corners", Corners(cameras[c])},
                         {"landmarks", ProjectedOutlines(cameras[c], inputs_.landmarks_in_world,
                                                         kMovingOutlineSamplesPerMetre)}};
      s += first_moving ? "" : ",";
      s += pose.dump();
      first_moving = false;
    }
    s += "]}";
  }
  for (size_t t = 0; t < tracks_.size(); ++t)
    for (size_t c = 0; c < num_cameras; ++c)
      if (seen[t][c] > 0) tracks_[t].camera_frames.emplace_back(cameras[c].name(), seen[t][c]);
}

void ViewerData::BuildSummary() {
  summary_ = Json::object();
  summary_["name"] = inputs_.name;
  summary_["fps"] = inputs_.fps;
  summary_["num_frames"] = num_frames();
  summary_["ellipse_sigma"] = options_.ellipse_sigma;
  summary_["poses_source"] = inputs_.poses_source;
  summary_["trajectories_source"] = inputs_.trajectories_source;
  summary_["has_truth"] = !inputs_.truth.empty();
  summary_["classes"] = Json::array();
  Json cameras = Json::array();
  const int step = options_.map_path_step_frames;
  auto rounded = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  for (size_t i = 0; i < inputs_.cameras.size(); ++i) {
    const Camera& c = inputs_.cameras[i];
    const Eigen::Vector3d centre = c.centre_in_world();
    const Eigen::Vector3d forward = c.world_from_cam().rotation * Eigen::Vector3d::UnitZ();
    Json camera = {{"name", c.name()},
                   {"width", c.intrinsics().width_px},
                   {"height", c.intrinsics().height_px},
                   {"centre", {centre.x(), centre.y(), centre.z()}},
                   {"forward", {forward.x(), forward.y(), forward.z()}},
                   {"corners", Corners(c)},
                   {"moving", IsMoving(i)}};
    if (IsMoving(i)) {
      // Its outlines come with each frame ("mov"); the map draws its top-down path.
      camera["landmarks"] = Json::array();
      camera["poses_source"] = inputs_.camera_path_sources[i];
      Json path = Json::array();
      const auto& poses = inputs_.camera_paths[i];
      for (size_t f = 0; f < poses.size(); f += static_cast<size_t>(step))
        if (poses[f]) path.push_back({f, rounded(poses[f]->translation.x()), rounded(poses[f]->translation.y())});
      camera["path"] = std::move(path);
    } else {
      camera["landmarks"] = ProjectedOutlines(c, inputs_.landmarks_in_world);
    }
    cameras.push_back(std::move(camera));
  }
  summary_["cameras"] = std::move(cameras);
  Json tracks = Json::array();
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const ViewerTrackSummary& s = tracks_[i];
    const Tracklet& t = inputs_.tracklets[i];
    Json path = Json::array();
    for (size_t p = 0; p < t.points.size(); ++p)
      if (p % static_cast<size_t>(step) == 0 || p + 1 == t.points.size())
        path.push_back({t.points[p].frame, rounded(t.points[p].position_in_world.x()),
                        rounded(t.points[p].position_in_world.y())});
    Json seen = Json::array();
    for (const auto& [camera, count] : s.camera_frames) seen.push_back({camera, count});
    tracks.push_back({{"id", s.id}, {"class", ClassIndex(s.class_name)}, {"first", s.first_frame},
                      {"last", s.last_frame}, {"cameras", std::move(seen)}, {"path", std::move(path)}});
  }
  summary_["tracks"] = std::move(tracks);
  // Truth: one path per object (rows come per frame, objects interleaved).
  std::map<int, Json> truth_paths;
  std::map<int, std::string> truth_class;
  std::map<int, int> truth_count;
  for (const GroundTruthRow& r : inputs_.truth) {
    truth_class[r.object_id] = r.class_name;
    if (truth_count[r.object_id]++ % step == 0)
      truth_paths[r.object_id].push_back({r.frame, rounded(r.position_in_world.x()), rounded(r.position_in_world.y())});
  }
  Json truth = Json::array();
  for (auto& [id, path] : truth_paths)
    truth.push_back({{"id", id}, {"class", ClassIndex(truth_class[id])}, {"path", std::move(path)}});
  summary_["truth"] = std::move(truth);
  // Reference bodies (motion capture): top-down paths at about the tracks' time step.
  Json reference = Json::array();
  for (const ReferenceBody& b : inputs_.reference) {
    const double span_s = b.t_s.size() > 1 ? b.t_s.back() - b.t_s.front() : 0.0;
    const double rate_hz = span_s > 0.0 ? (b.t_s.size() - 1) / span_s : inputs_.fps;
    const auto every = static_cast<size_t>(std::max(1.0, std::round(step * rate_hz / inputs_.fps)));
    Json path = Json::array();
    for (size_t i = 0; i < b.t_s.size(); i += every)
      if (b.position_in_world[i].allFinite())
        path.push_back({rounded(b.t_s[i]), rounded(b.position_in_world[i].x()), rounded(b.position_in_world[i].y())});
    reference.push_back({{"name", b.name}, {"path", std::move(path)}});
  }
  summary_["reference"] = std::move(reference);
  summary_["reference_source"] = inputs_.reference_source;
  Json landmarks = Json::array();
  for (const LandmarkGroup& g : inputs_.landmarks_in_world) {
    Json outline = Json::array();
    for (const std::string& name : g.outline)
      if (const LandmarkPoint* p = g.Find(name)) outline.push_back({p->position_in_world.x(), p->position_in_world.y()});
    Json points = Json::array();
    for (const LandmarkPoint& p : g.points)
      points.push_back({p.position_in_world.x(), p.position_in_world.y(), p.position_in_world.z()});
    landmarks.push_back({{"name", g.name}, {"outline", std::move(outline)}, {"points", std::move(points)}});
  }
  summary_["landmarks"] = std::move(landmarks);
}

std::string ViewerData::FramesJson(int from, int to) const {
  if (from > to) throw InputError(fmt::format("frames: from ({}) is after to ({})", from, to));
  if (static_cast<int64_t>(to) - from + 1 > options_.max_range_frames)
    throw InputError(fmt::format("frames: at most {} frames per request, asked for {}", options_.max_range_frames,
                                 static_cast<int64_t>(to) - from + 1));
  std::string out = "[";
  bool first = true;
  for (int f = std::max(0, from); f <= std::min(to, num_frames() - 1); ++f) {
    if (!first) out += ",";
    out += frames_[static_cast<size_t>(f)];
    first = false;
  }
  out += "]";
  return out;
}

}  // namespace mvtrack
