#include "mvtrack/evaluation/sequence.h"

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

bool ById(const EvalItem& a, const EvalItem& b) { return a.id < b.id; }

// True speed at each row of one object (rows sorted by frame): central differences inside,
// one-sided at the ends, 0 for an object seen in one frame only.
void FillSpeeds(const std::vector<const GroundTruthRow*>& rows, double fps,
                std::vector<double>& speeds) {
  speeds.assign(rows.size(), 0.0);
  if (rows.size() < 2) return;
  for (size_t k = 0; k < rows.size(); ++k) {
    const size_t a = k == 0 ? 0 : k - 1;
    const size_t b = k + 1 == rows.size() ? k : k + 1;
    const double dt_s = static_cast<double>(rows[b]->frame - rows[a]->frame) / fps;
    speeds[k] = (rows[b]->position_in_world - rows[a]->position_in_world).norm() / dt_s;
  }
}

}  // namespace

EvalSequence BuildEvalSequence(const std::vector<GroundTruthRow>& truth,
                               const std::vector<Tracklet>& tracklets,
                               const ClassMergeFunction& merge, double fps) {
  MVTRACK_CHECK(fps > 0.0);
  EvalSequence sequence;
  if (truth.empty()) return sequence;

  std::set<std::string> names;
  for (const GroundTruthRow& row : truth) names.insert(merge(row.class_name));
  for (const Tracklet& t : tracklets) names.insert(merge(t.class_name));
  sequence.class_names.assign(names.begin(), names.end());
  auto class_index = [&](const std::string& name) {
    const auto it = std::lower_bound(sequence.class_names.begin(), sequence.class_names.end(), merge(name));
    return static_cast<int>(it - sequence.class_names.begin());
  };

  int first = std::numeric_limits<int>::max(), last = std::numeric_limits<int>::min();
  std::map<int, std::vector<const GroundTruthRow*>> rows_by_object;
  for (const GroundTruthRow& row : truth) {
    first = std::min(first, row.frame);
    last = std::max(last, row.frame);
    rows_by_object[row.object_id].push_back(&row);
  }
  sequence.frames.resize(static_cast<size_t>(last - first) + 1);
  for (size_t k = 0; k < sequence.frames.size(); ++k) sequence.frames[k].frame = first + static_cast<int>(k);

  std::vector<double> speeds;
  for (auto& [object_id, rows] : rows_by_object) {
    std::stable_sort(rows.begin(), rows.end(),
                     [](const GroundTruthRow* a, const GroundTruthRow* b) { return a->frame < b->frame; });
    for (size_t k = 1; k < rows.size(); ++k)
      if (rows[k]->frame == rows[k - 1]->frame)
        throw DataError(fmt::format("ground truth: object {} appears twice in frame {}", object_id, rows[k]->frame));
    FillSpeeds(rows, fps, speeds);
    for (size_t k = 0; k < rows.size(); ++k) {
      EvalItem item{object_id, class_index(rows[k]->class_name), rows[k]->position_in_world, speeds[k]};
      sequence.frames[static_cast<size_t>(rows[k]->frame - first)].truth.push_back(item);
    }
  }

  std::set<int> track_ids;
  for (const Tracklet& t : tracklets) {
    if (!track_ids.insert(t.id).second)
      throw DataError(fmt::format("trajectories: tracklet id {} is used twice", t.id));
    const int cls = class_index(t.class_name);
    for (size_t k = 0; k < t.points.size(); ++k) {
      const TrajectoryPoint& p = t.points[k];
      if (k > 0 && p.frame <= t.points[k - 1].frame)
        throw DataError(fmt::format("trajectories: tracklet {} has frame {} after frame {}", t.id, p.frame,
                                    t.points[k - 1].frame));
      if (p.frame < first || p.frame > last) continue;
      sequence.frames[static_cast<size_t>(p.frame - first)].tracks.push_back({t.id, cls, p.position_in_world, 0.0, p.covariance_m2});
    }
  }
  for (EvalFrame& f : sequence.frames) {
    std::sort(f.truth.begin(), f.truth.end(), ById);
    std::sort(f.tracks.begin(), f.tracks.end(), ById);
  }
  return sequence;
}

EvalSequence FilterClass(const EvalSequence& sequence, int class_index) {
  EvalSequence out;
  out.class_names = sequence.class_names;
  out.frames.reserve(sequence.frames.size());
  auto keep = [class_index](const EvalItem& item) { return item.class_index == class_index; };
  for (const EvalFrame& f : sequence.frames) {
    EvalFrame g;
    g.frame = f.frame;
    std::copy_if(f.truth.begin(), f.truth.end(), std::back_inserter(g.truth), keep);
    std::copy_if(f.tracks.begin(), f.tracks.end(), std::back_inserter(g.tracks), keep);
    out.frames.push_back(std::move(g));
  }
  return out;
}

Eigen::MatrixXd DistanceMatrix(const EvalFrame& frame) {
  Eigen::MatrixXd d(static_cast<Eigen::Index>(frame.truth.size()), static_cast<Eigen::Index>(frame.tracks.size()));
  for (size_t i = 0; i < frame.truth.size(); ++i)
    for (size_t j = 0; j < frame.tracks.size(); ++j)
      d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          frame.truth[i].class_index == frame.tracks[j].class_index
              ? (frame.truth[i].position_in_world - frame.tracks[j].position_in_world).norm()
              : std::numeric_limits<double>::infinity();
  return d;
}

int CountTruthPoints(const EvalSequence& sequence) {
  size_t n = 0;
  for (const EvalFrame& f : sequence.frames) n += f.truth.size();
  return static_cast<int>(n);
}

std::map<int, Eigen::Index> IndexIds(const EvalSequence& sequence, bool truth) {
  std::map<int, Eigen::Index> index;
  for (const EvalFrame& f : sequence.frames)
    for (const EvalItem& item : truth ? f.truth : f.tracks) index.emplace(item.id, 0);
  Eigen::Index k = 0;
  for (auto& [id, i] : index) i = k++;
  return index;
}

int CountTrackPoints(const EvalSequence& sequence) {
  size_t n = 0;
  for (const EvalFrame& f : sequence.frames) n += f.tracks.size();
  return static_cast<int>(n);
}

}  // namespace mvtrack
