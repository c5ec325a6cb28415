#include "mvtrack/tracking/sequence_statistics.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mvtrack/util/error.h"

namespace mvtrack {

void Histogram::Add(double value) {
  if (!std::isfinite(value)) return;
  const int bin = static_cast<int>(std::floor((value - min_) / (max_ - min_) * kBins));
  ++bins_[std::clamp(bin, 0, kBins - 1)];
  ++count_;
}

double Histogram::Quantile(double q) const {
  MVTRACK_CHECK(q >= 0.0 && q <= 1.0);
  if (count_ == 0) return 0.0;
  // The value of rank q * count: the bin holding it, and where in the bin by linear interpolation.
  const double rank = q * static_cast<double>(count_);
  double below = 0.0;
  const double width = (max_ - min_) / kBins;
  for (int b = 0; b < kBins; ++b) {
    const double n = static_cast<double>(bins_[b]);
    if (n > 0.0 && below + n >= rank) return min_ + width * (b + std::clamp((rank - below) / n, 0.0, 1.0));
    below += n;
  }
  return max_;
}

void WilsonInterval(int64_t successes, int64_t trials, double* low, double* high) {
  MVTRACK_CHECK(trials > 0 && successes >= 0 && successes <= trials);
  constexpr double z = 1.959963984540054;
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
  const double half = z / (1.0 + z * z / n) * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n));
  *low = std::max(0.0, centre - half);
  *high = std::min(1.0, centre + half);
}

SequenceStatistics::SequenceStatistics(int num_cameras, bool velocity_modelled, double fps)
    : cameras_(static_cast<size_t>(num_cameras)), velocity_modelled_(velocity_modelled),
      working_window_frames_(FramesIn(1.0, fps)) {}

void SequenceStatistics::AddFrame(int frame, std::span<const Camera> cameras, uint64_t working_cameras,
                                  const std::vector<PixelObservation>& observations, const std::vector<char>& used,
                                  const std::vector<Track>& tracks, const Deleter& deleter) {
  MVTRACK_CHECK(cameras.size() == cameras_.size() && used.size() == observations.size());
  for (size_t i = 0; i < observations.size(); ++i)
    if (!used[i]) ++cameras_[observations[i].camera].unexplained;
  uint64_t recently_working = 0;
  for (size_t c = 0; c < cameras.size(); ++c) {
    const uint64_t bit = CameraBit(static_cast<int>(c));
    if (working_cameras & bit) {
      ++cameras_[c].working_frames;
      cameras_[c].last_working_frame = frame;
    }
    if (cameras_[c].last_working_frame >= 0 && frame - cameras_[c].last_working_frame < working_window_frames_)
      recently_working |= bit;
  }
  for (const Track& t : tracks) {
    if (t.ended() || !deleter.Established(t)) continue;
    const uint64_t in_view = CamerasInView(cameras, t.state.CombinedPosition().mean, recently_working);
    for (size_t c = 0; c < cameras.size(); ++c) {
      const uint64_t bit = CameraBit(static_cast<int>(c));
      if (!(in_view & bit)) continue;
      ++cameras_[c].in_view;
      if (t.cameras_this_frame & bit) ++cameras_[c].measured;
    }
    if (!velocity_modelled_) continue;
    if (t.state.num_models > 1 && MostProbableModel(t.state) != kMoveModel) continue;
    const int model = t.state.num_models > 1 ? kMoveModel : 0;
    speed_m_per_s_.Add(t.state.models[model].mean.tail<3>().norm());
  }
}

void SequenceStatistics::AddBoxHeight(double box_height_px, double predicted_height_px) {
  if (box_height_px > 0.0 && predicted_height_px > 0.0) box_height_log_.Add(std::log(box_height_px / predicted_height_px));
}

SequenceEstimates SequenceStatistics::Estimates(const std::vector<std::string>& camera_names) const {
  MVTRACK_CHECK(camera_names.size() == cameras_.size());
  SequenceEstimates e;
  for (size_t c = 0; c < cameras_.size(); ++c) {
    const PerCamera& k = cameras_[c];
    CameraEstimates& out = e.cameras.emplace_back();
    out.camera = camera_names[c];
    out.track_frames_in_view = k.in_view;
    out.track_frames_measured = k.measured;
    if (k.in_view > 0) {
      out.detection_probability = static_cast<double>(k.measured) / static_cast<double>(k.in_view);
      WilsonInterval(k.measured, k.in_view, &out.detection_probability_low, &out.detection_probability_high);
    }
    out.working_frames = k.working_frames;
    out.unexplained_detections = k.unexplained;
    if (k.working_frames > 0) {
      const double frames = static_cast<double>(k.working_frames);
      out.unexplained_per_frame = static_cast<double>(k.unexplained) / frames;
      out.unexplained_per_frame_sigma = std::sqrt(static_cast<double>(k.unexplained)) / frames;
    }
  }
  e.box_heights = box_height_log_.count();
  if (e.box_heights > 0) {
    e.box_height_log_median = box_height_log_.Quantile(0.5);
    e.box_height_log_sigma = (box_height_log_.Quantile(0.75) - box_height_log_.Quantile(0.25)) / 1.349;
  }
  e.moving_track_frames = speed_m_per_s_.count();
  if (e.moving_track_frames > 0) {
    e.speed_median_m_per_s = speed_m_per_s_.Quantile(0.5);
    e.speed_p95_m_per_s = speed_m_per_s_.Quantile(0.95);
  }
  return e;
}

bool ScoreWithEstimates(const SequenceEstimates& e, int num_classes, HypothesesOptions* options) {
  int64_t in_view = 0, measured = 0, working = 0, unexplained = 0;
  for (const CameraEstimates& c : e.cameras) {
    in_view += c.track_frames_in_view;
    measured += c.track_frames_measured;
    working += c.working_frames;
    unexplained += c.unexplained_detections;
  }
  if (in_view < 100 || working == 0 || num_classes < 1) return false;
  // Within the open interval HypothesesOptions::Check asks for: a camera never (or always)
  // detecting would make a miss (or a detection) infinitely costly.
  options->detection_probability =
      std::clamp(static_cast<double>(measured) / static_cast<double>(in_view), 0.01, 0.99);
  options->clutter_per_image =
      std::max(0.01, static_cast<double>(unexplained) / static_cast<double>(working) / num_classes);
  return true;
}

std::vector<std::string> FormatEstimates(const SequenceEstimates& e, double configured_detection_probability,
                                         double configured_clutter_per_image, double configured_box_height_log_sigma) {
  std::vector<std::string> lines;
  size_t width = 6;
  bool any = false;
  for (const CameraEstimates& c : e.cameras) {
    width = std::max(width, c.camera.size());
    any = any || c.track_frames_in_view > 0;
  }
  if (!any && e.box_heights == 0 && e.moving_track_frames == 0) return lines;
  lines.push_back("estimated from this sequence on its established tracks (the config's value in brackets):");
  if (any) {
    lines.push_back(fmt::format("  {:<{}}  {:<51}  boxes no track took, per frame", "camera", width,
                                "detected when in view (95 % interval, track-frames)"));
    for (const CameraEstimates& c : e.cameras) {
      const std::string detected =
          c.track_frames_in_view > 0 ? fmt::format("{:.3f} ({:.3f}-{:.3f}, {})", c.detection_probability,
                                                   c.detection_probability_low, c.detection_probability_high,
                                                   c.track_frames_in_view)
                                     : "no track in view";
      lines.push_back(fmt::format("  {:<{}}  {:<51}  {:.2f} +- {:.2f}", c.camera, width, detected, c.unexplained_per_frame,
                                  c.unexplained_per_frame_sigma));
    }
    lines.push_back(fmt::format("  [tracking.hypotheses.detection_probability {:g}, clutter_per_image {:g}]",
                                configured_detection_probability, configured_clutter_per_image));
  }
  if (e.box_heights > 0)
    lines.push_back(fmt::format("  box height / predicted: median x {:.3f}, log-ratio sigma {:.3f} ({} boxes)  "
                                "[tracking.measurement.box_height_log_sigma {:g}]",
                                std::exp(e.box_height_log_median), e.box_height_log_sigma, e.box_heights,
                                configured_box_height_log_sigma));
  if (e.moving_track_frames > 0)
    lines.push_back(fmt::format("  speed while moving: median {:.2f} m/s, 95th percentile {:.2f} m/s ({} track-frames)",
                                e.speed_median_m_per_s, e.speed_p95_m_per_s, e.moving_track_frames));
  return lines;
}

}  // namespace mvtrack
