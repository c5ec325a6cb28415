// Mount calibration (mount_calibration.h): the data per frame, the stages in order and the
// report. The grid search (steps 1, 2) is in mount_calibration_search.cc, the association and
// Ceres solves (steps 3 to 5) in mount_calibration_refine.cc, the clicked landmarks in
// mount_calibration_clicks.cc, the cost functors in mount_cost_functions.h.

#include "mvtrack/calibration/mount_calibration.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "mvtrack/calibration/mount_calibration_internal.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

using mount_internal::Association;
using mount_internal::Covariances;
using mount_internal::FrameData;
using mount_internal::Gate;
using mount_internal::MountState;
using mount_internal::Projector;
using mount_internal::BuildClickFrames;
using mount_internal::ClickAssociations;
using mount_internal::StartFromClicks;

void MountCalibrationOptions::Check() const {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  MVTRACK_CHECK_OPTION(positive(time_offset_search_s), "calibration.mount.time_offset_search_s must be > 0, got {}",
                       time_offset_search_s);
  MVTRACK_CHECK_OPTION(std::isfinite(drift_knot_spacing_s) && drift_knot_spacing_s >= 0.0,
                       "calibration.mount.drift_knot_spacing_s must be >= 0 (0: no drift), got {}", drift_knot_spacing_s);
  MVTRACK_CHECK_OPTION(positive(drift_rate_m_per_min), "calibration.mount.drift_rate_m_per_min must be > 0, got {}",
                       drift_rate_m_per_min);
  MVTRACK_CHECK_OPTION(positive(drift_rate_deg_per_min), "calibration.mount.drift_rate_deg_per_min must be > 0, got {}",
                       drift_rate_deg_per_min);
  MVTRACK_CHECK_OPTION(positive(pixel_sigma_px), "calibration.mount.pixel_sigma_px must be > 0, got {}", pixel_sigma_px);
  MVTRACK_CHECK_OPTION(positive(max_rotation_error_deg) && max_rotation_error_deg <= 90.0,
                       "calibration.mount.max_rotation_error_deg must be in (0, 90], got {}", max_rotation_error_deg);
  MVTRACK_CHECK_OPTION(positive(max_translation_error_m), "calibration.mount.max_translation_error_m must be > 0, got {}",
                       max_translation_error_m);
  MVTRACK_CHECK_OPTION(min_confidence >= 0.0 && min_confidence <= 1.0,
                       "calibration.mount.min_confidence must be in [0, 1], got {}", min_confidence);
  MVTRACK_CHECK_OPTION(search_frames >= 10, "calibration.mount.search_frames must be >= 10, got {}", search_frames);
  MVTRACK_CHECK_OPTION(positive(coarse_rotation_step_deg) && coarse_rotation_step_deg <= 30.0,
                       "calibration.mount.coarse_rotation_step_deg must be in (0, 30], got {}", coarse_rotation_step_deg);
  MVTRACK_CHECK_OPTION(positive(coarse_time_step_s), "calibration.mount.coarse_time_step_s must be > 0, got {}",
                       coarse_time_step_s);
  MVTRACK_CHECK_OPTION(max_refine_frames >= 10, "calibration.mount.max_refine_frames must be >= 10, got {}",
                       max_refine_frames);
  MVTRACK_CHECK_OPTION(positive(inlier_gate_sigmas), "calibration.mount.inlier_gate_sigmas must be > 0, got {}",
                       inlier_gate_sigmas);
  MVTRACK_CHECK_OPTION(positive(robust_loss_sigmas), "calibration.mount.robust_loss_sigmas must be > 0, got {}",
                       robust_loss_sigmas);
  MVTRACK_CHECK_OPTION(positive(click_sigma_px), "calibration.mount.click_sigma_px must be > 0, got {}", click_sigma_px);
  MVTRACK_CHECK_OPTION(min_inliers >= 7, "calibration.mount.min_inliers must be >= 7 (7 unknowns), got {}",
                       min_inliers);
}

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

namespace {

// Observations and landmarks per frame, for the frames with at least one detection that has a
// landmark of its class. Throws DataError when no frame has both a head pose (at the nominal
// offset) and landmarks.
std::vector<FrameData> BuildFrames(const MountProblem& problem, const MountCalibrationOptions& options,
                                   int* num_observations) {
  std::map<int, FrameData> by_frame;
  for (const MountLandmark& landmark : problem.landmarks) {
    if (!landmark.position_in_world.allFinite() || !landmark.covariance_m2.allFinite())
      throw DataError(fmt::format("mount calibration: landmark of object {} in frame {} is not finite",
                                  landmark.object_id, landmark.frame));
    FrameData& frame = by_frame[landmark.frame];
    frame.landmark_in_world.push_back(landmark.position_in_world);
    frame.landmark_covariance_m2.push_back(landmark.covariance_m2);
    frame.landmark_class.push_back(landmark.class_index);
    frame.landmark_object.push_back(landmark.object_id);
  }
  int frames_with_pose_and_landmarks = 0;
  for (auto& [index, frame] : by_frame) {
    frame.frame = index;
    frame.t_trial_s = index / problem.fps;
    if (problem.world_from_head->At(frame.t_trial_s + problem.nominal_time_offset_s)) ++frames_with_pose_and_landmarks;
  }
  if (frames_with_pose_and_landmarks == 0 && problem.clicks.empty())
    throw DataError(fmt::format(
        "mount calibration: no video frame has both a head pose (mocap samples {:.2f} .. {:.2f} s at nominal clock "
        "offset {:.3f} s) and landmarks ({} landmarks given)",
        problem.world_from_head->first_s(), problem.world_from_head->last_s(), problem.nominal_time_offset_s,
        problem.landmarks.size()));
  *num_observations = 0;
  for (const MountObservation& observation : problem.observations) {
    if (observation.confidence < options.min_confidence || !observation.pixel.allFinite()) continue;
    ++*num_observations;
    auto it = by_frame.find(observation.frame);
    if (it == by_frame.end()) continue;
    FrameData& frame = it->second;
    std::vector<int> candidates;
    for (size_t j = 0; j < frame.landmark_class.size(); ++j)
      if (frame.landmark_class[j] == observation.class_index) candidates.push_back(static_cast<int>(j));
    if (candidates.empty()) continue;
    frame.pixel.push_back(observation.pixel);
    frame.observation_class.push_back(observation.class_index);
    frame.candidates.push_back(std::move(candidates));
  }
  std::vector<FrameData> frames;
  for (auto& [index, frame] : by_frame)
    if (!frame.pixel.empty()) frames.push_back(std::move(frame));
  return frames;
}

// At most `max_count` of `frames`, evenly spread.
std::vector<FrameData> Subsample(const std::vector<FrameData>& frames, int max_count) {
  if (static_cast<int>(frames.size()) <= max_count) return frames;
  std::vector<FrameData> subset;
  subset.reserve(static_cast<size_t>(max_count));
  for (int i = 0; i < max_count; ++i)
    subset.push_back(frames[static_cast<size_t>((i + 0.5) * static_cast<double>(frames.size()) / max_count)]);
  return subset;
}

}  // namespace

MountCalibration CalibrateMount(const MountProblem& problem, const MountCalibrationOptions& options) {
  const Timer timer;
  options.Check();
  problem.intrinsics.Check();
  if (problem.world_from_head == nullptr) throw DataError("mount calibration: no head pose series (world_from_head)");
  if (!(std::isfinite(problem.fps) && problem.fps > 0.0))
    throw DataError(fmt::format("mount calibration: fps must be > 0, got {}", problem.fps));
  MountCalibration result;
  std::vector<FrameData> frames;
  if (options.use_detections) frames = BuildFrames(problem, options, &result.num_observations);
  const std::vector<FrameData> click_frames = BuildClickFrames(problem);
  if (frames.empty() && click_frames.empty())
    throw DataError(options.use_detections
                        ? "mount calibration: no PoV detection has a landmark of its class in its frame, and no PoV "
                          "frame has clicked landmarks"
                        : "mount calibration: calibration.mount.use_detections is false and no PoV frame has clicked "
                          "landmarks (mvtrack annotate)");
  const std::vector<FrameData> search_frames = Subsample(frames, options.search_frames);
  const std::vector<FrameData> refine_frames = Subsample(frames, options.max_refine_frames);
  // Solves see the detections' frames, then the clicked frames (associations index this).
  std::vector<FrameData> solve_frames = refine_frames;
  solve_frames.insert(solve_frames.end(), click_frames.begin(), click_frames.end());

  // Start: steps 1, 2 (grid search) with detections, whose one-frame offset grid over the
  // whole window also tells an offset outside it; from the clicks alone otherwise.
  const Projector projector(problem.intrinsics);
  MountState state;
  double first_gate_px = 0.0;
  std::optional<MountState> start;
  if (frames.empty()) start = StartFromClicks(click_frames, problem, options, &result.notes);
  if (start) {
    state = *start;
    first_gate_px = 40.0;  // no detections to gate: only the clicks, which need no association
  } else if (!frames.empty()) {
    const mount_internal::SearchResult search =
        mount_internal::SearchMount(search_frames, refine_frames, problem, options, &result.notes);
    state.knot_t_s = {0.0};
    state.reference = {search.head_from_cam_rotation};
    state.delta_rad = {Eigen::Vector3d::Zero()};
    state.translation_m = {problem.nominal_head_from_cam.translation};
    state.time_offset_s = search.time_offset_s;
    first_gate_px = 2.0 * search.truncation_px;
  } else {
    throw DataError(fmt::format(
        "mount calibration: no clicked PoV frame has 4 landmark points that determine the camera's pose ({} frames "
        "clicked, at most {} points in one), and no detections to search from",
        click_frames.size(),
        std::max_element(click_frames.begin(), click_frames.end(), [](const FrameData& a, const FrameData& b) {
          return a.pixel.size() < b.pixel.size();
        })->pixel.size()));
  }
  if (frames.empty()) state.offset_prior_sigma_s = options.time_offset_search_s;
  const auto associate_all = [&](const MountState& s, const Gate& gate) {
    std::vector<Association> a = Associate(refine_frames, s, problem, options, projector, gate);
    const std::vector<Association> clicks = ClickAssociations(click_frames, refine_frames.size(), s, problem, options);
    a.insert(a.end(), clicks.begin(), clicks.end());
    return a;
  };
  const int required = click_frames.empty() ? options.min_inliers : 7;  // 7 unknowns of a constant mount

  // Step 3: the constant mount and the offset, re-associated under a shrinking gate.
  const int last_frame = std::max(frames.empty() ? 0 : frames.back().frame,
                                  click_frames.empty() ? 0 : click_frames.back().frame);
  const double trial_s = (problem.num_frames > 0 ? problem.num_frames : last_frame + 1) / problem.fps;
  const int num_knots = options.drift_knot_spacing_s > 0.0
                            ? 1 + static_cast<int>(std::lround(trial_s / options.drift_knot_spacing_s))
                            : 1;
  std::vector<Gate> gates = {{false, first_gate_px}, {false, 0.5 * first_gate_px},
                             {true, options.inlier_gate_sigmas}, {true, options.inlier_gate_sigmas}};
  const size_t constant_rounds = gates.size();
  if (num_knots > 1) gates.insert(gates.end(), 2, Gate{true, options.inlier_gate_sigmas});

  // Every detection pays its squared Mahalanobis distance to its landmark, at most the gate's:
  // comparable between states, whatever each associates.
  size_t num_refine_observations = 0;
  for (const FrameData& f : solve_frames) num_refine_observations += f.pixel.size();
  const auto truncated_cost = [&](const MountState& s, const Gate& gate) {
    const double cap = gate.value * gate.value;
    double cost = 0.0;
    size_t counted = 0;
    for (const Association& a : associate_all(s, gate)) {
      const std::optional<Eigen::Vector2d> r = PixelResidual(solve_frames[a.frame_index], a, s, problem, projector);
      if (!r) continue;
      cost += std::min(cap, (a.sqrt_information * *r).squaredNorm());
      ++counted;
    }
    return cost + cap * static_cast<double>(num_refine_observations - std::min(counted, num_refine_observations));
  };

  std::vector<Association> associations;
  Covariances covariance;
  for (size_t round = 0; round < gates.size(); ++round) {
    if (round + 1 == gates.size() && num_knots > 1) {
      // The one-frame offset grid ran with one constant mount; with the mount drifting, its best
      // can sit a frame off, in a local minimum the drift solve keeps. Re-solve from offsets a
      // frame apart around it and keep the lowest cost.
      MountState best = state;
      double best_cost = truncated_cost(state, gates[round]);
      const double start_s = state.time_offset_s;
      for (int dk = -2; dk <= 2; ++dk) {
        if (dk == 0) continue;
        MountState candidate = state;
        candidate.time_offset_s = start_s + dk / problem.fps;
        if (std::abs(candidate.time_offset_s - problem.nominal_time_offset_s) > options.time_offset_search_s) continue;
        const std::vector<Association> a = associate_all(candidate, gates[round]);
        if (static_cast<int>(a.size()) < required) continue;
        Solve(solve_frames, a, problem, options, 15, &candidate, nullptr);
        candidate.Recentre();
        const double cost = truncated_cost(candidate, gates[round]);
        if (cost < best_cost) best = candidate, best_cost = cost;
      }
      result.notes.push_back(fmt::format("offset re-solved from +-2 frames around {:.4f} s with the drift: {:.4f} s",
                                         start_s, best.time_offset_s));
      state = best;
    }
    if (round == constant_rounds) {
      // Step 4: drift knots, evenly over the trial, starting from the constant mount.
      const Eigen::Quaterniond rotation = state.Rotation(0);
      const Eigen::Vector3d translation = state.translation_m[0];
      state.knot_t_s.clear();
      for (int k = 0; k < num_knots; ++k) state.knot_t_s.push_back(trial_s * k / (num_knots - 1));
      state.reference.assign(num_knots, rotation);
      state.delta_rad.assign(num_knots, Eigen::Vector3d::Zero());
      state.translation_m.assign(num_knots, translation);
    }
    associations = associate_all(state, gates[round]);
    if (static_cast<int>(associations.size()) < required)
      throw DataError(fmt::format(
          "mount calibration: too few inliers: {} PoV detections and clicks associated with a landmark (gate {:.1f} "
          "{}), need {}{}: check the nominal mount, the intrinsics, the landmarks' classes",
          associations.size(), gates[round].value, gates[round].mahalanobis ? "sigma" : "px", required,
          click_frames.empty() ? " (calibration.mount.min_inliers)" : ""));
    const bool last = round + 1 == gates.size();
    // Early rounds only need to bring the estimate within the next gate.
    const int max_iterations = gates[round].mahalanobis ? 30 : 10;
    Solve(solve_frames, associations, problem, options, max_iterations, &state, last ? &covariance : nullptr);
    result.notes.push_back(fmt::format("refine round {} ({} knots, gate {:.1f} {}): {} associations, offset {:.4f} s",
                                       round + 1, state.size(), gates[round].value,
                                       gates[round].mahalanobis ? "sigma" : "px", associations.size(),
                                       state.time_offset_s));
    if (!last) state.Recentre();
  }
  // Step 5 happened in the last solve; the offset must not sit at the window's edge.
  if (std::abs(state.time_offset_s - problem.nominal_time_offset_s) > options.time_offset_search_s - 0.5 / problem.fps)
    mount_internal::ThrowOffsetAtEdge(state.time_offset_s, problem, options);

  std::set<int> frames_used, clicked_frames_used;
  double sum2 = 0.0, click_sum2 = 0.0;
  int count = 0, clicks = 0;
  for (const Association& a : associations) {
    const std::optional<Eigen::Vector2d> r = PixelResidual(solve_frames[a.frame_index], a, state, problem, projector);
    if (!r) continue;
    if (static_cast<size_t>(a.frame_index) >= refine_frames.size()) {
      click_sum2 += r->squaredNorm();
      ++clicks;
      clicked_frames_used.insert(a.frame_index);
      continue;
    }
    sum2 += r->squaredNorm();
    ++count;
    frames_used.insert(a.frame_index);
  }
  result.num_inliers = count;
  result.num_frames_used = static_cast<int>(frames_used.size());
  result.rms_px = count > 0 ? std::sqrt(sum2 / count) : 0.0;
  result.num_clicks = clicks;
  result.num_clicked_frames = static_cast<int>(clicked_frames_used.size());
  result.click_rms_px = clicks > 0 ? std::sqrt(click_sum2 / clicks) : 0.0;
  // Clicks that do not fit: the mount and offset explain the clicked frames no better than
  // a wrong clock offset or a mis-clicked point would (without detections nothing else tells).
  if (clicks > 0 && result.click_rms_px > 5.0 * options.click_sigma_px)
    throw DataError(fmt::format(
        "mount calibration: the clicked PoV landmarks do not fit one mount: RMS {:.1f} px over {} clicks in {} frames "
        "(expected about calibration.mount.click_sigma_px = {:.1f} px): check the clicked points and the mocap clock "
        "offset (the true one may lie outside nominal {:.3f} +- {:.3f} s, calibration.mount.time_offset_search_s)",
        result.click_rms_px, clicks, clicked_frames_used.size(), options.click_sigma_px, problem.nominal_time_offset_s,
        options.time_offset_search_s));
  if (!click_frames.empty() && result.num_clicked_frames < static_cast<int>(click_frames.size()))
    result.notes.push_back(fmt::format("{} of {} clicked frames used (the others lack a head pose at the offset)",
                                       result.num_clicked_frames, click_frames.size()));
  result.time_offset_s = state.time_offset_s;
  // Interpolating between noisy mocap samples pulls the offset towards placing the video frames
  // midway between samples (the interpolated pose is least noisy there), by up to half a sample
  // spacing whatever the number of detections: the offset is resolved only to the mocap's sample
  // spacing, whose quantisation variance spacing^2 / 12 is added to the statistical one.
  const PoseSeries& series = *problem.world_from_head;
  double mocap_spacing_s = 0.0;  // mean spacing of the samples, dropouts left out
  {
    const std::vector<PoseSeries::Gap> gaps = series.Gaps(0.0);
    double span_s = series.last_s() - series.first_s();
    for (const PoseSeries::Gap& gap : gaps) span_s -= gap.length_s();
    const int intervals = series.NumValid() - 1 - static_cast<int>(gaps.size());
    if (intervals > 0) mocap_spacing_s = span_s / intervals;
  }
  result.time_offset_sigma_s = std::sqrt(covariance.time_offset_sigma_s * covariance.time_offset_sigma_s +
                                         mocap_spacing_s * mocap_spacing_s / 12.0);
  for (size_t k = 0; k < state.size(); ++k) {
    MountKnot knot;
    knot.t_s = state.knot_t_s[k];
    knot.body_from_cam = state.Knot(k);
    knot.rotation_sigma_rad = covariance.rotation_sigma_rad[k];
    knot.translation_sigma_m = covariance.translation_sigma_m[k];
    result.knots.push_back(knot);
  }
  result.notes.push_back(fmt::format("offset sigma {:.2f} ms statistical, {:.2f} ms with the mocap sample spacing ({:.1f} ms)",
                                     1e3 * covariance.time_offset_sigma_s, 1e3 * result.time_offset_sigma_s,
                                     1e3 * mocap_spacing_s));
  result.notes.push_back(fmt::format("variance factor {:.2f}{}", covariance.variance_factor,
                                     covariance.rank_deficient ? " (rank-deficient: unobservable directions dropped)" : ""));
  const Rigid3d& nominal = problem.nominal_head_from_cam;
  result.notes.push_back(fmt::format("mount {:.1f} cm and {:.1f} deg from the nominal",
                                     100.0 * (result.knots.front().body_from_cam.translation - nominal.translation).norm(),
                                     result.knots.front().body_from_cam.rotation.angularDistance(nominal.rotation) / kDegToRad));
  result.seconds = timer.ElapsedSeconds();
  MVTRACK_LOG_INFO("mount calibration: offset {:.4f} s, {} inliers, rms {:.2f} px, {} clicks in {} frames, rms {:.2f} "
                   "px, {:.1f} s", result.time_offset_s, result.num_inliers, result.rms_px, result.num_clicks,
                   result.num_clicked_frames, result.click_rms_px, result.seconds);
  return result;
}

}  // namespace mvtrack
