// Clicked landmarks of the mount calibration (mount_calibration.h, "Clicks"): the clicked
// frames as FrameData, their associations (known, no gate) and the start from the clicks alone.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "mvtrack/calibration/mount_calibration_internal.h"
#include "mvtrack/calibration/observations.h"
#include "mvtrack/calibration/pnp_initialization.h"
#include "mvtrack/util/error.h"

namespace mvtrack::mount_internal {

std::vector<FrameData> BuildClickFrames(const MountProblem& problem) {
  std::map<int, FrameData> by_frame;
  for (const MountClick& click : problem.clicks) {
    if (!click.point_in_world.allFinite() || !click.pixel.allFinite())
      throw DataError(fmt::format("mount calibration: click {} in frame {} is not finite", click.name, click.frame));
    FrameData& frame = by_frame[click.frame];
    frame.frame = click.frame;
    frame.t_trial_s = click.frame / problem.fps;
    const int i = static_cast<int>(frame.pixel.size());
    frame.pixel.push_back(click.pixel);
    frame.observation_class.push_back(-1);
    frame.candidates.push_back({i});
    frame.landmark_in_world.push_back(click.point_in_world);
    frame.landmark_covariance_m2.push_back(Eigen::Matrix3d::Zero());
    frame.landmark_class.push_back(-1);
    frame.landmark_object.push_back(-1 - click.frame);
  }
  std::vector<FrameData> frames;
  for (auto& [index, frame] : by_frame) frames.push_back(std::move(frame));
  return frames;
}

std::vector<Association> ClickAssociations(const std::vector<FrameData>& frames, size_t first_index,
                                           const MountState& state, const MountProblem& problem,
                                           const MountCalibrationOptions& options) {
  std::vector<Association> out;
  const double margin_s = 2.0 / problem.fps;
  for (size_t f = 0; f < frames.size(); ++f) {
    const double t_mocap_s = frames[f].t_trial_s + state.time_offset_s;
    if (!PoseAround(*problem.world_from_head, t_mocap_s, margin_s)) continue;
    for (size_t i = 0; i < frames[f].pixel.size(); ++i) {
      Association a;
      a.frame_index = static_cast<int>(first_index + f);
      a.observation = static_cast<int>(i);
      a.landmark = static_cast<int>(i);
      a.sqrt_information = Eigen::Matrix2d::Identity() / options.click_sigma_px;
      out.push_back(a);
    }
  }
  return out;
}

std::optional<MountState> StartFromClicks(const std::vector<FrameData>& click_frames, const MountProblem& problem,
                                          const MountCalibrationOptions& options, std::vector<std::string>* notes) {
  std::vector<size_t> order(click_frames.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return click_frames[a].pixel.size() > click_frames[b].pixel.size(); });
  CalibrationOptions pnp_options;
  for (const size_t index : order) {
    const FrameData& frame = click_frames[index];
    if (frame.pixel.size() < 4) break;
    std::vector<LandmarkObservation> points;
    for (size_t i = 0; i < frame.pixel.size(); ++i) {
      LandmarkObservation o;
      o.group = "click";
      o.point = std::to_string(i);
      o.nominal_point_in_world = frame.landmark_in_world[i];
      o.pixel = frame.pixel[i];
      points.push_back(o);
    }
    if (!DegeneracyReason(points, pnp_options).empty()) continue;
    const std::vector<PoseCandidate> candidates = PnpCandidates(problem.intrinsics, points, pnp_options);
    if (candidates.empty()) continue;
    const Rigid3d& world_from_cam = candidates.front().world_from_cam;
    const Projector projector(problem.intrinsics);
    const int steps = static_cast<int>(std::floor(options.time_offset_search_s * problem.fps));
    double best_cost = std::numeric_limits<double>::infinity();
    std::optional<MountState> best;
    for (int k = -steps; k <= steps; ++k) {
      // One clicked frame cannot tell offsets apart: keep the nominal.
      if (click_frames.size() == 1 && k != 0) continue;
      const double offset_s = problem.nominal_time_offset_s + k / problem.fps;
      const std::optional<Rigid3d> world_from_head = problem.world_from_head->At(frame.t_trial_s + offset_s);
      if (!world_from_head) continue;
      MountState state;
      state.knot_t_s = {0.0};
      const Rigid3d head_from_cam = world_from_head->Inverse() * world_from_cam;
      state.reference = {head_from_cam.rotation};
      state.delta_rad = {Eigen::Vector3d::Zero()};
      state.translation_m = {head_from_cam.translation};
      state.time_offset_s = offset_s;
      // Truncated at 50 px: a frame whose head pose the offset puts far off costs the same
      // whichever way it is off, and so does a click whose frame has no head pose there.
      constexpr double kCap = 2500.0;
      double cost = kCap * static_cast<double>(problem.clicks.size());
      for (const Association& a : ClickAssociations(click_frames, 0, state, problem, options)) {
        const std::optional<Eigen::Vector2d> r = PixelResidual(click_frames[a.frame_index], a, state, problem, projector);
        cost += (r ? std::min(r->squaredNorm(), kCap) : kCap) - kCap;
      }
      if (cost < best_cost || (cost == best_cost && k == 0)) best_cost = cost, best = state;
    }
    if (!best) continue;
    notes->push_back(fmt::format("start from the clicks: PnP of frame {} ({} clicks, {}), offset {:.4f} s", frame.frame,
                                 frame.pixel.size(), candidates.front().method, best->time_offset_s));
    return best;
  }
  return std::nullopt;
}

}  // namespace mvtrack::mount_internal
