#include <algorithm>

#include "mvtrack/tracking/rts_smoother.h"
#include "mvtrack/tracking/tracker_internal.h"
#include "mvtrack/util/timer.h"

namespace mvtrack::tracker_internal {

// Tracks that left the volume, whose position is no longer determined, or that a camera
// measured behind itself, end; their good part runs to the frame before.
void Tracker::EndInvalidTracks(int frame) {
  const double max_var = options_.max_position_sigma_m * options_.max_position_sigma_m;
  for (Track& t : alive_) {
    if (t.ended()) continue;
    const Gaussian3 g = t.state.CombinedPosition();
    const bool outside = volume_.DistanceOutside(g.mean) > options_.volume.end_margin_m;
    const bool uncertain = !(g.cov.trace() <= max_var);
    if (!outside && !uncertain) continue;
    t.keep_until_frame = std::max(0, frame - 1);
    ++(outside ? report_.tracks_ended_outside_volume : report_.tracks_ended_uncertain);
  }
}

namespace {

// The filtered position of `t` at `frame` (its birth position before it was born).
Eigen::Vector3d FilteredPositionAt(const Track& t, int frame) {
  if (t.steps.empty()) return t.state.CombinedPosition().mean;
  const size_t k = static_cast<size_t>(std::clamp(frame - t.birth_frame, 0, static_cast<int>(t.steps.size()) - 1));
  const std::array<double, 6>& mean = t.steps[k].filtered.mean;
  return Eigen::Vector3d(mean[0], mean[1], mean[2]);
}

}  // namespace

// Two tracks of one class closer than the class's duplicate distance: a young one (born
// within young_track_s) is deleted at once; tracks of any age that stay that close for
// merge_after_s are one object. Which one ends, keeping its part before they met: the one
// that came there, when one of them moved by more than the duplicate distance beyond the
// other's movement in the merge_after_s before they met and since (a carried object's track
// that slid onto a resting object of its class must not take the resting one's identity);
// otherwise the one measured by two cameras in fewer frames.
void Tracker::MergeDuplicates(int frame) {
  std::vector<Eigen::Vector3d>& positions = positions_;
  positions.clear();
  for (const Track& t : alive_) positions.push_back(t.state.CombinedPosition().mean);
  std::vector<char>& remove = remove_;
  remove.assign(alive_.size(), 0);
  for (size_t i = 0; i < alive_.size(); ++i) {
    Track& a = alive_[i];
    if (a.ended()) continue;
    const double limit = classes_[a.class_index].unique ? options_.unique_merge_distance_m : options_.merge_distance_m;
    int nearest = -1;
    double nearest_m = limit;
    // alive_ is in birth order: j < i is older (or born in the same frame, found earlier).
    for (size_t j = 0; j < alive_.size(); ++j) {
      if (j == i || remove[j] || alive_[j].ended() || alive_[j].class_index != a.class_index) continue;
      const double d = (positions[j] - positions[i]).norm();
      if (d < nearest_m) nearest_m = d, nearest = static_cast<int>(j);
    }
    if (nearest < 0) {
      a.close_to_id = -1;
      continue;
    }
    Track& b = alive_[nearest];
    if (nearest < static_cast<int>(i) && frame - a.birth_frame < young_track_frames_) {
      remove[i] = 1;
      continue;
    }
    if (a.close_to_id != b.id) {
      a.close_to_id = b.id;
      a.close_since_frame = frame;
      continue;
    }
    if (frame - a.close_since_frame < merge_after_frames_) continue;
    const int since = a.close_since_frame - merge_after_frames_;
    const double moved_a = (positions[i] - FilteredPositionAt(a, since)).norm();
    const double moved_b = (positions[nearest] - FilteredPositionAt(b, since)).norm();
    const bool a_arrived = moved_a > moved_b + limit, b_arrived = moved_b > moved_a + limit;
    Track& loser = a_arrived ? a
                   : b_arrived ? b
                   : (a.num_multi_camera_frames < b.num_multi_camera_frames ||
                      (a.num_multi_camera_frames == b.num_multi_camera_frames && a.id > b.id))
                       ? a
                       : b;
    loser.keep_until_frame = std::max(loser.birth_frame, a.close_since_frame - 1);
    ++report_.tracks_merged;
  }
  size_t keep = 0;
  for (size_t i = 0; i < alive_.size(); ++i) {
    if (remove[i]) {
      ++report_.tracks_deleted_as_duplicates;
      continue;
    }
    if (keep != i) alive_[keep] = std::move(alive_[i]);
    ++keep;
  }
  alive_.resize(keep);
}

void Tracker::EndLostTracks(int frame) {
  size_t keep = 0;
  for (size_t i = 0; i < alive_.size(); ++i) {
    Track& t = alive_[i];
    if (!t.ended() && frame - t.last_measurement_frame >= max_missed_frames_) {
      t.keep_until_frame = t.last_measurement_frame;
      ++report_.tracks_ended_missed;
    }
    // Depth is observed only by two cameras: a track one camera has kept alive this long
    // has no position along that camera's ray any more.
    if (!t.ended() && !options_.paper_mode && frame - t.last_multi_camera_frame >= max_single_camera_frames_) {
      t.keep_until_frame = t.last_measurement_frame;
      ++report_.tracks_ended_single_camera;
    }
    if (t.ended()) {
      Finish(std::move(t));
      continue;
    }
    if (keep != i) alive_[keep] = std::move(alive_[i]);
    ++keep;
  }
  alive_.resize(keep);
}

void Tracker::Finish(Track&& track) {
  // Paper mode counts every measured frame, as the paper did; otherwise only the frames in
  // which two or more cameras fixed the track's depth.
  const int measured = options_.paper_mode ? track.num_measurements : track.num_multi_camera_frames;
  if (measured < min_measured_frames_) {
    ++report_.tracks_too_short;
    return;
  }
  // Frames after the last measurement are extrapolation only, frames after an ended track's
  // good part are not trusted: neither is written.
  const int last = track.ended() ? std::min(track.keep_until_frame, track.last_measurement_frame)
                                 : track.last_measurement_frame;
  while (!track.steps.empty() && track.steps.back().frame > last) track.steps.pop_back();
  if (track.steps.empty()) return;
  finished_.push_back(std::move(track));
}


void Tracker::FinishAll() {
  for (Track& t : alive_) Finish(std::move(t));
  alive_.clear();
}

TrackerResult Tracker::TakeResult() {
  std::sort(finished_.begin(), finished_.end(), [](const Track& a, const Track& b) { return a.id < b.id; });
  TrackerResult result;
  report_.noise = noise_.Summarise();
  Timer smoothing;
  for (Track& t : finished_) {
    Tracklet out;
    out.id = static_cast<int>(result.tracklets.size());
    out.class_name = classes_[t.class_index].name;
    out.points.resize(t.steps.size());
    const auto emit = [&](size_t k, const Gaussian6& g) {
      TrajectoryPoint& p = out.points[k];
      p.frame = t.steps[k].frame;
      p.position_in_world = g.mean.head<3>();
      p.covariance_m2 = PositiveSemidefinite(g.cov.topLeftCorner<3, 3>());
      p.num_cameras = t.steps[k].num_cameras;
    };
    if (options_.smooth && !options_.paper_mode) {
      RtsSmooth(models_, t.steps, emit);
    } else {
      for (size_t k = 0; k < t.steps.size(); ++k) emit(k, t.steps[k].filtered.Unpack());
    }
    t.steps.clear();
    ++report_.tracklets_per_class[out.class_name];
    result.tracklets.push_back(std::move(out));
  }
  report_.seconds_smoothing = smoothing.ElapsedSeconds();
  finished_.clear();
  result.report = report_;
  return result;
}


}  // namespace mvtrack::tracker_internal
