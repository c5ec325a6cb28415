#include "mvtrack/tracking/duplicate_merger.h"

#include <algorithm>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// The filtered position of `t` at `frame` (its birth position before it was born).
Eigen::Vector3d FilteredPositionAt(const Track& t, int frame) {
  if (t.steps.empty()) return t.state.CombinedPosition().mean;
  const size_t k = static_cast<size_t>(std::clamp(frame - t.birth_frame, 0, static_cast<int>(t.steps.size()) - 1));
  const std::array<double, 6>& mean = t.steps[k].filtered.mean;
  return Eigen::Vector3d(mean[0], mean[1], mean[2]);
}

}  // namespace

void DuplicateOptions::Check() const {
  MVTRACK_CHECK_OPTION(young_track_s >= 0.0 && merge_distance_m >= 0.0 && unique_merge_distance_m >= 0.0 &&
                           merge_after_s >= 0.0,
                       "tracking.duplicates: young_track_s, merge_distance_m, unique_merge_distance_m and "
                       "merge_after_s must be >= 0");
}

DuplicateMerger::DuplicateMerger(const DuplicateOptions& options, const std::vector<ClassConfig>& classes, double fps)
    : options_(options), young_track_frames_(FramesIn(options.young_track_s, fps)),
      merge_after_frames_(FramesIn(options.merge_after_s, fps)) {
  for (const ClassConfig& c : classes) unique_.push_back(c.unique);
}

void DuplicateMerger::Merge(int frame, std::vector<Track>* tracks) {
  if (!options_.enabled) return;
  std::vector<Track>& alive = *tracks;
  std::vector<Eigen::Vector3d>& positions = positions_;
  positions.clear();
  for (const Track& t : alive) positions.push_back(t.state.CombinedPosition().mean);
  std::vector<char>& remove = remove_;
  remove.assign(alive.size(), 0);
  for (size_t i = 0; i < alive.size(); ++i) {
    Track& a = alive[i];
    if (a.ended()) continue;
    const double limit = unique_[a.class_index] ? options_.unique_merge_distance_m : options_.merge_distance_m;
    int nearest = -1;
    double nearest_m = limit;
    // `alive` is in birth order: j < i is older (or born in the same frame, found earlier).
    for (size_t j = 0; j < alive.size(); ++j) {
      if (j == i || remove[j] || alive[j].ended() || alive[j].class_index != a.class_index) continue;
      const double d = (positions[j] - positions[i]).norm();
      if (d < nearest_m) nearest_m = d, nearest = static_cast<int>(j);
    }
    if (nearest < 0) {
      a.close_to_id = -1;
      continue;
    }
    Track& b = alive[nearest];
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
    ++counts_.merged;
  }
  size_t keep = 0;
  for (size_t i = 0; i < alive.size(); ++i) {
    if (remove[i]) {
      ++counts_.deleted;
      continue;
    }
    if (keep != i) alive[keep] = std::move(alive[i]);
    ++keep;
  }
  alive.resize(keep);
}

}  // namespace mvtrack
