#include "mvtrack/evaluation/reference_compare.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "mvtrack/evaluation/reference_series.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Median distance between a tracklet and a reference body at time offset tau; +inf when
// they share fewer than min_count frames.
double MedianDistance(const ReferenceSeries& ref, const Tracklet& t, double fps, double tau, int min_count) {
  std::vector<double> d;
  d.reserve(t.points.size());
  Eigen::Vector3d p;
  for (const auto& point : t.points)
    if (ref.At(point.frame / fps + tau, &p)) d.push_back((p - point.position_in_world).norm());
  if (static_cast<int>(d.size()) < std::max(1, min_count)) return kInf;
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

// A matched body while it is estimated.
struct Matched {
  size_t body = 0;
  std::unique_ptr<ReferenceSeries> series;
  std::string class_name;
  std::vector<const Tracklet*> tracklets;
  std::vector<Eigen::Vector3d> tracker;  // per trial frame
  std::vector<int> frames;               // frames with a tracker position
};

// Mean over bodies of the residual variance about each body's mean, at offset tau.
double OffsetCost(const std::vector<Matched>& matched, double fps, double tau, int* count) {
  double total = 0.0;
  int n_total = 0;
  Eigen::Vector3d p;
  for (const auto& m : matched) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double sum_sq = 0.0;
    int n = 0;
    for (const int f : m.frames) {
      if (!m.series->At(f / fps + tau, &p)) continue;
      const Eigen::Vector3d r = p - m.tracker[static_cast<size_t>(f)];
      sum += r;
      sum_sq += r.squaredNorm();
      ++n;
    }
    if (n == 0) continue;
    total += sum_sq - sum.squaredNorm() / n;
    n_total += n;
  }
  *count = n_total;
  return n_total > 0 ? total / n_total : kInf;
}

// Lag-1 autocorrelation of a residual sequence with gaps (pairs of consecutive frames only),
// clamped to [0, 0.99]; and the matching variance inflation (1+ρ)/(1−ρ).
double Inflation(const std::vector<std::pair<int, double>>& series) {
  double mean = 0.0;
  for (const auto& [f, v] : series) mean += v;
  if (series.size() < 3) return 1.0;
  mean /= static_cast<double>(series.size());
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < series.size(); ++i) {
    den += (series[i].second - mean) * (series[i].second - mean);
    if (i > 0 && series[i].first == series[i - 1].first + 1)
      num += (series[i].second - mean) * (series[i - 1].second - mean);
  }
  const double rho = den > 0.0 ? std::clamp(num / den, 0.0, 0.99) : 0.0;
  return (1.0 + rho) / (1.0 - rho);
}

void Accumulate(ErrorStats* s, const Eigen::Vector3d& r, double* sum_sq) {
  ++s->count;
  s->bias_m += r;
  *sum_sq += r.squaredNorm();
}
void Finish(ErrorStats* s, double sum_sq) {
  if (s->count == 0) return;
  s->bias_m /= s->count;
  s->rmse_m = std::sqrt(sum_sq / s->count);
}

std::vector<Matched> MatchBodies(const ReferenceTrajectories& reference, const std::vector<Tracklet>& tracklets,
                                 const CompareRequest& request, const CompareOptions& options,
                                 std::vector<std::string>* unmatched) {
  const int min_count = static_cast<int>(std::ceil(options.min_match_overlap_s * request.fps));
  std::vector<Matched> candidates;
  // Body → class, and the median distance of every tracklet of that class.
  std::vector<std::vector<double>> distance;  // [candidate][tracklet]
  for (size_t b = 0; b < reference.bodies.size(); ++b) {
    const ReferenceBody& body = reference.bodies[b];
    const auto mapped = request.body_class.find(body.name);
    if (!request.body_class.empty() && mapped == request.body_class.end()) continue;
    Matched m;
    m.body = b;
    m.series = std::make_unique<ReferenceSeries>(body, options.max_interpolation_gap_s);
    std::vector<double> d(tracklets.size(), kInf);
    std::map<std::string, double> best_per_class;
    for (size_t k = 0; k < tracklets.size(); ++k) {
      if (mapped != request.body_class.end() && tracklets[k].class_name != mapped->second) continue;
      d[k] = MedianDistance(*m.series, tracklets[k], request.fps, options.initial_time_offset_s, min_count);
      auto [it, inserted] = best_per_class.emplace(tracklets[k].class_name, d[k]);
      if (!inserted) it->second = std::min(it->second, d[k]);
    }
    double best = kInf;
    for (const auto& [c, v] : best_per_class)
      if (v < best) {
        best = v;
        m.class_name = c;
      }
    if (!(best <= options.max_match_distance_m)) {
      unmatched->push_back(fmt::format("{}: no tracklet{} within {:.2f} m (median distance{})", body.name,
                                       mapped != request.body_class.end() ? " of class '" + mapped->second + "'" : "",
                                       options.max_match_distance_m,
                                       std::isfinite(best) ? fmt::format(" of the nearest {:.2f} m", best) : ": no overlap"));
      continue;
    }
    for (size_t k = 0; k < tracklets.size(); ++k)
      if (tracklets[k].class_name != m.class_name) d[k] = kInf;
    distance.push_back(std::move(d));
    candidates.push_back(std::move(m));
  }
  // Each tracklet goes to the nearest body of its class.
  for (size_t k = 0; k < tracklets.size(); ++k) {
    size_t best = candidates.size();
    for (size_t c = 0; c < candidates.size(); ++c)
      if (distance[c][k] <= options.max_match_distance_m && (best == candidates.size() || distance[c][k] < distance[best][k]))
        best = c;
    if (best < candidates.size()) candidates[best].tracklets.push_back(&tracklets[k]);
  }
  return candidates;
}

}  // namespace

void CompareOptions::Check() const {
  reference.Check();
  MVTRACK_CHECK_OPTION(std::isfinite(initial_time_offset_s), "compare.initial_time_offset_s must be finite");
  MVTRACK_CHECK_OPTION(time_offset_search_s >= 0.0, "compare.time_offset_search_s must be >= 0, got {}", time_offset_search_s);
  MVTRACK_CHECK_OPTION(time_offset_step_s > 0.0, "compare.time_offset_step_s must be > 0, got {}", time_offset_step_s);
  MVTRACK_CHECK_OPTION(time_offset_search_s / time_offset_step_s <= 1e5,
                       "compare: time_offset_search_s / time_offset_step_s is above 1e5 grid points");
  MVTRACK_CHECK_OPTION(max_match_distance_m > 0.0, "compare.max_match_distance_m must be > 0, got {}", max_match_distance_m);
  MVTRACK_CHECK_OPTION(min_match_overlap_s >= 0.0, "compare.min_match_overlap_s must be >= 0, got {}", min_match_overlap_s);
  MVTRACK_CHECK_OPTION(max_interpolation_gap_s > 0.0, "compare.max_interpolation_gap_s must be > 0");
  MVTRACK_CHECK_OPTION(carried_speed_m_s > 0.0, "compare.carried_speed_m_s must be > 0, got {}", carried_speed_m_s);
  MVTRACK_CHECK_OPTION(speed_window_s > 0.0, "compare.speed_window_s must be > 0, got {}", speed_window_s);
  MVTRACK_CHECK_OPTION(measured_tolerance_m > 0.0, "compare.measured_tolerance_m must be > 0");
}

CompareReport CompareWithReference(const ReferenceTrajectories& reference, const std::vector<Tracklet>& tracklets,
                                   const CompareRequest& request, const CompareOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  MVTRACK_CHECK_OPTION(request.fps > 0.0, "compare: the trial frame rate must be > 0");
  for (const auto& [name, cls] : request.body_class)
    if (!reference.Find(name))
      throw OptionError(fmt::format("compare --match {}={}: {} has no body '{}'", name, cls, reference.source, name));
  for (const auto& [name, p] : request.measured_final_in_world)
    if (!reference.Find(name))
      throw OptionError(fmt::format("compare --measured {}: {} has no body '{}'", name, reference.source, name));
  int num_frames = request.num_frames;
  for (const auto& t : tracklets)
    if (!t.points.empty()) num_frames = std::max(num_frames, t.points.back().frame + 1);

  CompareReport report;
  report.reference_source = reference.source;
  report.reference_format = reference.format;
  report.reference_rate_hz = reference.rate_hz;
  report.measured_tolerance_m = options.measured_tolerance_m;
  std::vector<Matched> matched = MatchBodies(reference, tracklets, request, options, &report.unmatched_bodies);
  if (matched.empty())
    throw DataError(fmt::format("compare: no reference body of {} matches a tracklet ({})", reference.source,
                                report.unmatched_bodies.empty() ? "none selected" : report.unmatched_bodies.front()));
  for (auto& m : matched) {
    m.tracker = TrackerOnFrames(m.tracklets, num_frames);
    for (int f = 0; f < num_frames; ++f)
      if (m.tracker[static_cast<size_t>(f)].allFinite()) m.frames.push_back(f);
  }

  // Time offset: a coarse grid over the window (5 steps apart), a fine grid at the step
  // around its best point, then a parabola through the best three.
  const double fps = request.fps;
  const double step = options.time_offset_step_s, coarse = 5.0 * step;
  auto cost_at = [&](double t) {
    int n = 0;
    return OffsetCost(matched, fps, t, &n);
  };
  const int coarse_steps = static_cast<int>(std::floor(options.time_offset_search_s / coarse));
  int best_coarse = 0;
  double best_cost = kInf;
  for (int i = -coarse_steps; i <= coarse_steps; ++i) {
    const double c = cost_at(options.initial_time_offset_s + i * coarse);
    if (c < best_cost) best_cost = c, best_coarse = i;
  }
  report.time_offset_at_window_edge = coarse_steps > 0 && std::abs(best_coarse) == coarse_steps;
  const double centre = options.initial_time_offset_s + best_coarse * coarse;
  std::vector<double> cost;
  int best = 0;
  for (int i = -5; i <= 5; ++i) {
    cost.push_back(cost_at(centre + i * step));
    if (cost.back() < cost[static_cast<size_t>(best)]) best = i + 5;
  }
  double tau = centre + (best - 5) * step;
  if (best > 0 && best < 10) {
    const double a = cost[static_cast<size_t>(best - 1)], b = cost[static_cast<size_t>(best)], c = cost[static_cast<size_t>(best + 1)];
    const double denom = a - 2.0 * b + c;
    if (denom > 0.0) tau += std::clamp(0.5 * (a - c) / denom, -0.5, 0.5) * step;
  }
  report.time_offset_s = tau;

  // σ of the offset: Gauss-Newton information of the residuals' dependence on tau.
  const double h = 0.5 * options.speed_window_s;
  double info = 0.0, sum_sq = 0.0;
  int dof = 0;
  std::vector<std::pair<int, double>> residual_series;
  Eigen::Vector3d p, pa, pb;
  for (auto& m : matched) {
    std::vector<Eigen::Vector3d> r, v;
    std::vector<int> frames;
    for (const int f : m.frames) {
      const double t = f / fps + tau;
      if (!m.series->At(t, &p)) continue;
      r.push_back(p - m.tracker[static_cast<size_t>(f)]);
      frames.push_back(f);
      // Only motion informs the offset: below the carried speed the difference is mostly the
      // reference's noise, which would fake information.
      Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
      if (m.series->At(t - h, &pa) && m.series->At(t + h, &pb)) velocity = (pb - pa) / (2.0 * h);
      v.push_back(velocity.norm() > options.carried_speed_m_s ? velocity : Eigen::Vector3d::Zero());
    }
    if (r.empty()) continue;
    Eigen::Vector3d r_mean = Eigen::Vector3d::Zero(), v_mean = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < r.size(); ++i) {
      r_mean += r[i];
      v_mean += v[i];
    }
    r_mean /= static_cast<double>(r.size());
    v_mean /= static_cast<double>(r.size());
    for (size_t i = 0; i < r.size(); ++i) {
      sum_sq += (r[i] - r_mean).squaredNorm();
      info += (v[i] - v_mean).squaredNorm();
      residual_series.emplace_back(frames[i], (r[i] - r_mean).norm());
    }
    dof += 3 * static_cast<int>(r.size()) - 3;
    report.num_time_samples += static_cast<int>(r.size());
  }
  const double s2 = dof > 1 ? sum_sq / (dof - 1) : kNaN;
  report.time_offset_sigma_s = info > 0.0 ? std::sqrt(Inflation(residual_series) * s2 / info) : kInf;

  for (auto& m : matched) {
    const ReferenceBody& body = reference.bodies[m.body];
    BodyComparison bc;
    bc.body = body.name;
    bc.class_name = m.class_name;
    for (const Tracklet* t : m.tracklets) bc.tracklet_ids.push_back(t->id);
    // Frames of the span, raw reference positions and the carried flag.
    const int f0 = std::max(0, static_cast<int>(std::ceil((m.series->front_s() - tau) * fps)));
    const int f1 = std::min(num_frames - 1, static_cast<int>(std::floor((m.series->back_s() - tau) * fps)));
    std::vector<Eigen::Vector3d> raw;
    std::vector<std::pair<int, double>> ax[3];
    Eigen::Vector3d rest_sum = Eigen::Vector3d::Zero(), all_sum = Eigen::Vector3d::Zero();
    int rest_n = 0, all_n = 0, n_ref = 0, n_trk = 0, n_both = 0;
    for (int f = f0; f <= f1; ++f) {
      CompareSample s;
      s.t_s = f / fps;
      s.tracker_in_world = m.tracker[static_cast<size_t>(f)];
      const bool has_ref = m.series->At(s.t_s + tau, &p);
      raw.push_back(has_ref ? p : Eigen::Vector3d::Constant(kNaN));
      if (m.series->At(s.t_s + tau - h, &pa) && m.series->At(s.t_s + tau + h, &pb))
        s.carried = (pb - pa).norm() / (2.0 * h) > options.carried_speed_m_s;
      const bool has_trk = s.tracker_in_world.allFinite();
      n_ref += has_ref;
      n_trk += has_trk;
      if (has_ref && has_trk) {
        ++n_both;
        const Eigen::Vector3d r = p - s.tracker_in_world;
        all_sum += r;
        ++all_n;
        if (!s.carried) {
          rest_sum += r;
          ++rest_n;
          for (int a = 0; a < 3; ++a) ax[a].emplace_back(f, r[a]);
        }
      }
      bc.samples.push_back(s);
    }
    if (n_both == 0) {
      report.unmatched_bodies.push_back(fmt::format("{}: no frame where both systems have data", body.name));
      continue;
    }
    bc.offset_m = rest_n > 0 ? Eigen::Vector3d(rest_sum / rest_n) : Eigen::Vector3d(all_sum / all_n);
    for (int a = 0; a < 3; ++a) {
      double var = 0.0;
      for (const auto& [f, v] : ax[a]) var += (v - bc.offset_m[a]) * (v - bc.offset_m[a]);
      const double n = static_cast<double>(std::max<size_t>(ax[a].size(), 1));
      bc.offset_sigma_m[a] = ax[a].size() > 1 ? std::sqrt(Inflation(ax[a]) * var / (n - 1.0) / n) : kNaN;
    }
    double ss_before = 0.0, ss_after = 0.0, ss_rest = 0.0, ss_carried = 0.0;
    bool have_final_ref = false;
    for (size_t i = 0; i < bc.samples.size(); ++i) {
      CompareSample& s = bc.samples[i];
      if (!raw[i].allFinite()) continue;
      s.reference_in_world = raw[i] - bc.offset_m;
      bc.final_reference_in_world = s.reference_in_world;
      have_final_ref = true;
      if (!s.tracker_in_world.allFinite()) continue;
      Accumulate(&bc.before, raw[i] - s.tracker_in_world, &ss_before);
      const Eigen::Vector3d r = s.reference_in_world - s.tracker_in_world;
      Accumulate(&bc.after, r, &ss_after);
      if (s.carried) Accumulate(&bc.after_carried, r, &ss_carried);
      else Accumulate(&bc.after_resting, r, &ss_rest);
    }
    Finish(&bc.before, ss_before);
    Finish(&bc.after, ss_after);
    Finish(&bc.after_resting, ss_rest);
    Finish(&bc.after_carried, ss_carried);
    const int span_frames = f1 - f0 + 1;
    bc.span_s = span_frames / fps;
    bc.reference_share = static_cast<double>(n_ref) / span_frames;
    bc.tracker_share = static_cast<double>(n_trk) / span_frames;
    bc.both_share = static_cast<double>(n_both) / span_frames;
    bc.final_tracker_in_world = m.tracker[static_cast<size_t>(m.frames.back())];
    bc.final_difference_m = have_final_ref ? (bc.final_reference_in_world - bc.final_tracker_in_world).norm() : kNaN;
    const auto measured = request.measured_final_in_world.find(body.name);
    if (measured != request.measured_final_in_world.end()) {
      bc.has_measured = true;
      bc.measured_in_world = measured->second;
      bc.measured_vs_reference_m = (measured->second - bc.final_reference_in_world).norm();
      bc.measured_vs_tracker_m = (measured->second - bc.final_tracker_in_world).norm();
    }
    report.bodies.push_back(std::move(bc));
  }
  if (report.bodies.empty())
    throw DataError(fmt::format("compare: no reference body of {} shares a frame with its tracklets", reference.source));
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  MVTRACK_LOG_INFO("compare: {} bodies, time offset {:.3f} s in {:.2f} s", report.bodies.size(), tau, report.seconds);
  return report;
}

}  // namespace mvtrack
