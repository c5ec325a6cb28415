#include "mvtrack/simulation/video_renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {
namespace {

// Colours of the static scene (BGR): a light wall-like backdrop, a grey floor, wooden tops.
const cv::Scalar kBackdropTop(214, 206, 200);
const cv::Scalar kBackdropBottom(150, 146, 142);
const cv::Scalar kGridColour(128, 124, 120);
const cv::Scalar kTableTop(96, 140, 190);
const cv::Scalar kCounterTop(150, 160, 172);
const cv::Scalar kPersonColour(70, 60, 52);
// A side face is drawn at this fraction of the top's brightness.
constexpr double kSideShade = 0.6;
// Points per metre when sampling a straight world line, so distortion bends it as in the image.
constexpr double kSamplesPerMetre = 40.0;
constexpr int kCylinderSides = 24;
// Fixed-point bits of the polygon vertices (sub-pixel anti-aliased drawing).
constexpr int kShift = 4;
constexpr double kShiftScale = 1 << kShift;

using Polygon = std::vector<Eigen::Vector3d>;

// Pixels (scaled, fixed point) of world points; false when one cannot be projected.
bool ProjectAll(const Camera& camera, const std::vector<Eigen::Vector3d>& points, double scale,
                std::vector<cv::Point>* pixels) {
  pixels->clear();
  for (const auto& p : points) {
    const auto px = camera.ProjectWorld(p);
    if (!px) return false;
    pixels->emplace_back(static_cast<int>(std::lround(px->x() * scale * kShiftScale)),
                         static_cast<int>(std::lround(px->y() * scale * kShiftScale)));
  }
  return true;
}

// The closed polygon's edges sampled densely (distortion curves straight edges).
std::vector<Eigen::Vector3d> Densify(const Polygon& corners) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector3d& a = corners[i];
    const Eigen::Vector3d& b = corners[(i + 1) % corners.size()];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() * kSamplesPerMetre)));
    for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return out;
}

void FillWorldPolygon(cv::Mat& img, const Camera& camera, const Polygon& corners, double scale,
                      const cv::Scalar& colour) {
  std::vector<cv::Point> px;
  if (!ProjectAll(camera, Densify(corners), scale, &px)) return;
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{px}, colour, cv::LINE_AA, kShift);
}

// The silhouette of a set of world points: the convex hull of their pixels, filled.
void FillHull(cv::Mat& img, const Camera& camera, const std::vector<Eigen::Vector3d>& points, double scale,
              const cv::Scalar& colour, const cv::Scalar* outline) {
  std::vector<cv::Point> px, hull;
  if (!ProjectAll(camera, points, scale, &px)) return;
  cv::convexHull(px, hull);
  cv::fillConvexPoly(img, hull, colour, cv::LINE_AA, kShift);
  if (outline) cv::polylines(img, hull, true, *outline, 1, cv::LINE_AA, kShift);
}

std::vector<Eigen::Vector3d> BoxCorners(const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(centre + 0.5 * Eigen::Vector3d((i & 1) ? size.x() : -size.x(), (i & 2) ? size.y() : -size.y(),
                                                     (i & 4) ? size.z() : -size.z()));
  return corners;
}

cv::Scalar Shade(const cv::Scalar& c, double f) { return cv::Scalar(c[0] * f, c[1] * f, c[2] * f); }

// A surface as a slab: its four sides (darker) then its top.
void DrawSurface(cv::Mat& img, const Camera& camera, const Surface& s, double thickness_m, double scale,
                 const cv::Scalar& colour) {
  const double z0 = s.z_m - thickness_m;
  const double z1 = s.z_m;
  const Eigen::Vector2d lo = s.min_xy, hi = s.max_xy;
  const std::array<Eigen::Vector2d, 4> xy = {lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = xy[i];
    const Eigen::Vector2d& b = xy[(i + 1) % 4];
    FillWorldPolygon(img, camera,
                     {Eigen::Vector3d(a.x(), a.y(), z0), Eigen::Vector3d(b.x(), b.y(), z0),
                      Eigen::Vector3d(b.x(), b.y(), z1), Eigen::Vector3d(a.x(), a.y(), z1)},
                     scale, Shade(colour, kSideShade));
  }
  Polygon top;
  for (const auto& p : xy) top.emplace_back(p.x(), p.y(), z1);
  FillWorldPolygon(img, camera, top, scale, colour);
}

void DrawFloorGrid(cv::Mat& img, const Camera& camera, const SimulatedScene& scene, double spacing_m, double scale) {
  if (spacing_m <= 0.0) return;
  // A grid around both surfaces, a few metres wide: far enough to fill the view.
  Eigen::Vector2d lo = scene.start_surface.min_xy.cwiseMin(scene.end_surface.min_xy).array() - 3.0;
  Eigen::Vector2d hi = scene.start_surface.max_xy.cwiseMax(scene.end_surface.max_xy).array() + 3.0;
  lo = (lo / spacing_m).array().floor() * spacing_m;
  for (int axis = 0; axis < 2; ++axis) {
    for (double c = lo[axis]; c <= hi[axis]; c += spacing_m) {
      std::vector<cv::Point> run;
      const double from = lo[1 - axis], to = hi[1 - axis];
      const int n = static_cast<int>(std::ceil((to - from) * kSamplesPerMetre));
      auto flush = [&] {
        if (run.size() >= 2) cv::polylines(img, run, false, kGridColour, 1, cv::LINE_AA, kShift);
        run.clear();
      };
      for (int k = 0; k <= n; ++k) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        p[axis] = c;
        p[1 - axis] = from + (to - from) * k / n;
        const auto px = camera.ProjectWorld(p);
        // Lines are cut where they leave the region the camera can image.
        if (!px || camera.Depth(p) < 0.1 || px->x() < -camera.intrinsics().width_px ||
            px->x() > 2 * camera.intrinsics().width_px) {
          flush();
          continue;
        }
        run.emplace_back(static_cast<int>(std::lround(px->x() * scale * kShiftScale)),
                         static_cast<int>(std::lround(px->y() * scale * kShiftScale)));
      }
      flush();
    }
  }
}

cv::Mat ToMat(const ImageBgr8& f) {
  return cv::Mat(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.bgr.data()));
}

}  // namespace

void VideoRenderOptions::Check() const {
  MVTRACK_CHECK_OPTION(std::isfinite(scale) && scale > 0.0 && scale <= 4.0,
                       "simulation.video.scale must be in (0, 4], got {}", scale);
  MVTRACK_CHECK_OPTION(fourcc.size() == 4, "simulation.video.fourcc must have 4 characters, got '{}'", fourcc);
  MVTRACK_CHECK_OPTION(floor_grid_m >= 0.0 && surface_thickness_m >= 0.0,
                       "simulation.video floor_grid_m and surface_thickness_m must be >= 0");
  MVTRACK_CHECK_OPTION(person_opacity >= 0.0 && person_opacity <= 1.0,
                       "simulation.video.person_opacity must be in [0, 1], got {}", person_opacity);
}

void RenderedVideoSize(const Camera& camera, const VideoRenderOptions& options, int* width, int* height) {
  *width = std::max(2, 2 * static_cast<int>(std::lround(camera.intrinsics().width_px * options.scale / 2.0)));
  *height = std::max(2, 2 * static_cast<int>(std::lround(camera.intrinsics().height_px * options.scale / 2.0)));
}

std::array<std::uint8_t, 3> SyntheticClassColourBgr(int class_index) {
  constexpr double kGoldenAngleDeg = 137.508;
  const double hue = std::fmod(std::max(0, class_index) * kGoldenAngleDeg, 360.0);
  // OpenCV's 8-bit HSV has hue in [0, 180).
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue / 2.0, 200, 230)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {c[0], c[1], c[2]};
}

ClassColourBgr SyntheticClassColours(const SceneConfig& scene) {
  return [scene](const std::string& class_name) { return SyntheticClassColourBgr(scene.TrackedClassIndex(class_name)); };
}

namespace {

// The static part of a camera's picture: backdrop, floor grid, counter and table.
ImageBgr8 DrawBackground(const Camera& camera, const SimulatedScene& scene, const VideoRenderOptions& options) {
  ImageBgr8 f;
  RenderedVideoSize(camera, options, &f.width, &f.height);
  f.bgr.resize(static_cast<size_t>(f.width) * f.height * 3);
  cv::Mat img = ToMat(f);
  for (int y = 0; y < f.height; ++y) {
    const double t = static_cast<double>(y) / std::max(1, f.height - 1);
    img.row(y).setTo(kBackdropTop * (1.0 - t) + kBackdropBottom * t);
  }
  // The image is drawn at the camera's full size times the video's own scale per axis.
  const double scale = static_cast<double>(f.width) / camera.intrinsics().width_px;
  DrawFloorGrid(img, camera, scene, options.floor_grid_m, scale);
  const Surface* surfaces[2] = {&scene.start_surface, &scene.end_surface};
  // The farther surface first, so the nearer one covers it.
  if (camera.Depth(Eigen::Vector3d(surfaces[0]->Centre().x(), surfaces[0]->Centre().y(), surfaces[0]->z_m)) <
      camera.Depth(Eigen::Vector3d(surfaces[1]->Centre().x(), surfaces[1]->Centre().y(), surfaces[1]->z_m)))
    std::swap(surfaces[0], surfaces[1]);
  for (const Surface* s : surfaces)
    DrawSurface(img, camera, *s, options.surface_thickness_m, scale, s == &scene.end_surface ? kTableTop : kCounterTop);
  return f;
}

// The moving camera's true path when `camera` is one (the head camera), else null.
const PovTruth* MovingTruth(const SimulatedTrial& trial, const std::string& camera) {
  for (const PovTruth& p : trial.pov)
    if (p.camera == camera) return &p;
  return nullptr;
}

}  // namespace

SimulatedVideoRenderer::SimulatedVideoRenderer(const SimulatedTrial& trial, const ClassColourBgr& class_colour,
                                               const VideoRenderOptions& options)
    : trial_(trial), options_(options) {
  options_.Check();
  for (const SimulatedObject& o : trial.scene.objects) object_bgr_.push_back(class_colour(o.class_name));
  // A moving camera's background is drawn per frame (Render); its slot here is the first frame's.
  for (const Camera& camera : trial.cameras) backgrounds_.push_back(DrawBackground(camera, trial.scene, options_));
}

ImageBgr8 SimulatedVideoRenderer::Render(int camera_index, int frame) const {
  MVTRACK_CHECK(camera_index >= 0 && camera_index < num_cameras());
  MVTRACK_CHECK(frame >= 0 && frame < trial_.motion.num_frames);
  // A head camera moves with the head at every frame and does not see the body it sits on.
  const PovTruth* moving = MovingTruth(trial_, trial_.cameras[static_cast<size_t>(camera_index)].name());
  Camera camera = trial_.cameras[static_cast<size_t>(camera_index)];
  if (moving) camera.SetPose(moving->world_from_cam.at(static_cast<size_t>(frame)));
  ImageBgr8 out = moving ? DrawBackground(camera, trial_.scene, options_) : backgrounds_[static_cast<size_t>(camera_index)];
  cv::Mat img = ToMat(out);
  const double scale = static_cast<double>(out.width) / camera.intrinsics().width_px;

  // Things of this frame, drawn far to near: objects (index >= 0) and the person (-1).
  const int num_objects = static_cast<int>(trial_.scene.objects.size());
  std::vector<std::pair<double, int>> order;
  for (int i = 0; i < num_objects; ++i) order.emplace_back(camera.Depth(trial_.motion.ObjectPosition(frame, i)), i);
  const Eigen::Vector2d person_xy = trial_.motion.person_xy[static_cast<size_t>(frame)];
  const double person_height = trial_.options.person_height_m;
  if (!moving) order.emplace_back(camera.Depth(Eigen::Vector3d(person_xy.x(), person_xy.y(), 0.5 * person_height)), -1);
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });

  for (const auto& [depth, index] : order) {
    if (depth <= 0.0) continue;
    if (index < 0) {
      std::vector<Eigen::Vector3d> cylinder;
      for (int k = 0; k < kCylinderSides; ++k) {
        const double a = 2.0 * M_PI * k / kCylinderSides;
        const Eigen::Vector2d xy = person_xy + trial_.options.person_radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
        cylinder.emplace_back(xy.x(), xy.y(), 0.0);
        cylinder.emplace_back(xy.x(), xy.y(), person_height);
      }
      cv::Mat layer = img.clone();
      FillHull(layer, camera, cylinder, scale, kPersonColour, nullptr);
      cv::addWeighted(layer, options_.person_opacity, img, 1.0 - options_.person_opacity, 0.0, img);
      continue;
    }
    const SimulatedObject& o = trial_.scene.objects[static_cast<size_t>(index)];
    const auto& c = object_bgr_[static_cast<size_t>(index)];
    const cv::Scalar colour(c[0], c[1], c[2]);
    const cv::Scalar outline = Shade(colour, kSideShade);
    FillHull(img, camera, BoxCorners(trial_.motion.ObjectPosition(frame, index), o.size_m), scale, colour, &outline);
  }
  return out;
}

VideoRenderReport RenderSimulatedVideos(const SimulatedTrial& trial, const ClassColourBgr& class_colour,
                                        const TrialFiles& layout, const VideoRenderOptions& options) {
  const Timer timer;
  const SimulatedVideoRenderer renderer(trial, class_colour, options);
  std::error_code ec;
  std::filesystem::create_directories(layout.dir, ec);
  if (ec) throw FileError(fmt::format("{}: cannot create folder: {}", layout.dir.string(), ec.message()));

  VideoRenderReport report;
  report.num_frames = trial.motion.num_frames;
  for (const Camera& camera : trial.cameras) report.videos.push_back(layout.VideoPath(camera.name()));
  if (!trial.cameras.empty()) RenderedVideoSize(trial.cameras.front(), options, &report.width, &report.height);

  const int num_cameras = renderer.num_cameras();
  const int64_t total = static_cast<int64_t>(num_cameras) * report.num_frames;
  ProgressReporter progress("rendering videos", total);
  std::mutex mutex;  // guards progress, done and error
  int64_t done = 0;
  std::exception_ptr error;
  std::atomic<int> next_camera{0};
  auto work = [&] {
    for (int cam = next_camera++; cam < num_cameras; cam = next_camera++) {
      try {
        const std::filesystem::path& path = report.videos[static_cast<size_t>(cam)];
        // The temporary name keeps the .mp4 ending: FFmpeg picks the container from it.
        const std::filesystem::path tmp = path.parent_path() / (".tmp." + path.filename().string());
        int w = 0, h = 0;
        RenderedVideoSize(trial.cameras[static_cast<size_t>(cam)], options, &w, &h);
        const auto& f = options.fourcc;
        cv::VideoWriter writer(tmp.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]),
                               trial.fps, cv::Size(w, h));
        if (!writer.isOpened())
          throw FileError(fmt::format("{}: OpenCV cannot write a '{}' video here", tmp.string(), f));
        for (int frame = 0; frame < report.num_frames; ++frame) {
          writer.write(ToMat(renderer.Render(cam, frame)));
          if (frame % 64 == 63 || frame + 1 == report.num_frames) {
            const std::lock_guard<std::mutex> lock(mutex);
            done += frame % 64 + 1;
            progress.Update(done);
          }
        }
        writer.release();
        std::filesystem::rename(tmp, path, ec);
        if (ec) {
          std::filesystem::remove(tmp);
          throw FileError(fmt::format("{}: cannot rename the rendered video: {}", path.string(), ec.message()));
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  const int num_threads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, std::max(1, num_cameras));
  std::vector<std::thread> threads;
  for (int i = 0; i < num_threads; ++i) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  progress.Finish();
  report.seconds = timer.ElapsedSeconds();
  return report;
}

}  // namespace mvtrack
