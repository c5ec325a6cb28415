#include "mvtrack/evaluation/error_anatomy.h"

#include <vector>

namespace mvtrack {

ErrorAnatomy ComputeErrorAnatomy(const EvalSequence& sequence, const ClearMotResult& clear, double threshold_m,
                                 double moving_speed_threshold_mps) {
  ErrorAnatomy a;
  a.near_m = 2.0 * threshold_m;
  const double near_sq = a.near_m * a.near_m, threshold_sq = threshold_m * threshold_m;
  // The matches come frame by frame; mark each frame's matched items.
  std::vector<std::vector<char>> truth_matched(sequence.frames.size()), track_matched(sequence.frames.size());
  for (size_t f = 0; f < sequence.frames.size(); ++f) {
    truth_matched[f].assign(sequence.frames[f].truth.size(), 0);
    track_matched[f].assign(sequence.frames[f].tracks.size(), 0);
  }
  for (const ClearMotMatch& m : clear.matches) {
    truth_matched[m.frame_index][m.truth_index] = 1;
    track_matched[m.frame_index][m.track_index] = 1;
  }
  for (size_t f = 0; f < sequence.frames.size(); ++f) {
    const EvalFrame& frame = sequence.frames[f];
    for (size_t i = 0; i < frame.truth.size(); ++i) {
      if (truth_matched[f][i]) continue;
      const EvalItem& o = frame.truth[i];
      bool track_near = false;
      for (const EvalItem& h : frame.tracks)
        track_near |= h.class_index == o.class_index &&
                      (h.position_in_world - o.position_in_world).squaredNorm() <= near_sq;
      const bool moving = o.speed_mps > moving_speed_threshold_mps;
      ++(moving ? a.missed_moving : a.missed_at_rest);
      if (track_near) ++(moving ? a.missed_moving_track_near : a.missed_at_rest_track_near);
    }
    for (size_t j = 0; j < frame.tracks.size(); ++j) {
      if (track_matched[f][j]) continue;
      const EvalItem& h = frame.tracks[j];
      bool own_near = false, other_on = false;
      for (const EvalItem& o : frame.truth) {
        const double d_sq = (h.position_in_world - o.position_in_world).squaredNorm();
        if (o.class_index == h.class_index) own_near |= d_sq <= near_sq;
        else other_on |= d_sq <= threshold_sq;
      }
      ++(own_near ? a.false_positives_near_own_class
                  : other_on ? a.false_positives_on_other_class : a.false_positives_ghost);
    }
  }
  return a;
}

}  // namespace mvtrack
