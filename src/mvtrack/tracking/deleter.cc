#include "mvtrack/tracking/deleter.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "mvtrack/util/error.h"

namespace mvtrack {

bool EndingOptions::Has(EndRule rule) const { return std::find(rules.begin(), rules.end(), rule) != rules.end(); }

void EndingOptions::Check() const {
  MVTRACK_CHECK_OPTION(max_missed_s > 0.0, "tracking.ending.max_missed_s must be > 0, got {}", max_missed_s);
  MVTRACK_CHECK_OPTION(max_single_camera_s > 0.0, "tracking.ending.max_single_camera_s must be > 0, got {}",
                       max_single_camera_s);
  MVTRACK_CHECK_OPTION(max_cameras_missing_at_rest >= -1,
                       "tracking.ending.max_cameras_missing_at_rest must be >= -1 (-1: the clock never stops), got {}",
                       max_cameras_missing_at_rest);
  MVTRACK_CHECK_OPTION(max_position_sigma_m > 0.0, "tracking.ending.max_position_sigma_m must be > 0, got {}",
                       max_position_sigma_m);
  MVTRACK_CHECK_OPTION(min_measured_s >= 0.0, "tracking.ending.min_measured_s must be >= 0, got {}", min_measured_s);
  MVTRACK_CHECK_OPTION(min_measured_cameras == 1 || min_measured_cameras == 2,
                       "tracking.ending.min_measured_cameras must be 1 or 2, got {}", min_measured_cameras);
  // A track nothing can end would coast forever on its prediction.
  MVTRACK_CHECK_OPTION(Has(EndRule::kMissed), "tracking.ending.rules must include 'missed': a track no camera "
                                              "sees any more would otherwise never end");
}

Deleter::Deleter(const EndingOptions& options, double fps)
    : options_(options), missed_(options.Has(EndRule::kMissed)), single_camera_(options.Has(EndRule::kSingleCamera)),
      outside_volume_(options.Has(EndRule::kOutsideVolume)), uncertain_(options.Has(EndRule::kUncertain)),
      behind_camera_(options.Has(EndRule::kBehindCamera)),
      max_missed_frames_(FramesIn(options.max_missed_s, fps)),
      max_single_camera_frames_(FramesIn(options.max_single_camera_s, fps)),
      min_measured_frames_(FramesIn(options.min_measured_s, fps)) {}

void Deleter::AfterUpdate(const Camera& camera, Track* t) {
  // Whatever the motion model: a point behind a camera that measured it is a geometric fact,
  // not a property of the filter. Its good part ends before this frame.
  if (!behind_camera_ || t->ended()) return;
  if (camera.Depth(t->state.CombinedPosition().mean) <= 0.0) {
    t->keep_until_frame = std::max(0, t->steps.back().frame - 1);
    ++counts_.behind_camera;
  }
}

void Deleter::ClockSingleCamera(std::span<const Camera> cameras, uint64_t working_cameras, Track* t) const {
  const int measured_by = t->steps.back().num_cameras;
  if (measured_by > 1) {
    t->single_camera_clock_stopped_frames = 0;
    return;
  }
  // A one-model filter has no resting model (its slot 0 is whatever the model is).
  const bool rests = t->state.num_models > 1 && MostProbableModel(t->state) == kRestModel;
  if (!single_camera_ || options_.max_cameras_missing_at_rest < 0 || measured_by != 1 || !rests) return;
  const uint64_t missing =
      CamerasInView(cameras, t->state.CombinedPosition().mean, working_cameras & ~t->cameras_this_frame);
  if (std::popcount(missing) <= options_.max_cameras_missing_at_rest) ++t->single_camera_clock_stopped_frames;
}

void Deleter::EndInvalid(int frame, const TrackingVolume& volume, std::vector<Track>* tracks) {
  if (!outside_volume_ && !uncertain_) return;
  const double max_var = options_.max_position_sigma_m * options_.max_position_sigma_m;
  for (Track& t : *tracks) {
    if (t.ended()) continue;
    const Gaussian3 g = t.state.CombinedPosition();
    const bool outside = outside_volume_ && volume.HasLeft(g.mean);
    const bool uncertain = uncertain_ && !(g.cov.trace() <= max_var);
    if (!outside && !uncertain) continue;
    t.keep_until_frame = std::max(0, frame - 1);
    ++(outside ? counts_.outside_volume : counts_.uncertain);
  }
}

void Deleter::EndLost(int frame, std::vector<Track>* tracks) {
  for (Track& t : *tracks) {
    if (missed_ && !t.ended() && frame - t.last_measurement_frame >= max_missed_frames_) {
      t.keep_until_frame = t.last_measurement_frame;
      ++counts_.missed;
    }
    const int single_camera_frames = frame - t.last_multi_camera_frame - t.single_camera_clock_stopped_frames;
    if (single_camera_ && !t.ended() && single_camera_frames >= max_single_camera_frames_) {
      t.keep_until_frame = t.last_measurement_frame;
      ++counts_.single_camera;
    }
  }
}

bool Deleter::LongEnough(const Track& track) {
  const int measured = options_.min_measured_cameras >= 2 ? track.num_multi_camera_frames : track.num_measurements;
  if (measured >= min_measured_frames_) return true;
  ++counts_.too_short;
  return false;
}

}  // namespace mvtrack
