#include "mvtrack/tracking/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/triangulation.h"
#include "mvtrack/util/assignment.h"

namespace mvtrack {

std::vector<int> AssociateGlobal(const Camera& camera, const std::vector<Gaussian6>& tracks,
                                 std::span<const PixelObservation> detections, double gate_chi2) {
  std::vector<LinearisedTrack> linearised(tracks.size());
  for (size_t t = 0; t < tracks.size(); ++t)
    linearised[t].visible = LinearisePixel(camera, tracks[t], &linearised[t].pixel);
  AssociationScratch scratch;
  std::vector<int> match;
  AssociateGlobal(linearised, detections, gate_chi2, &scratch, &match);
  return match;
}

namespace {

// The "unassigned" column of each track: the cost of a detection on its gate.
void FillAugmented(const Eigen::MatrixXd& cost, const std::vector<double>& min_log_det, double gate_chi2,
                   Eigen::MatrixXd* augmented) {
  const Eigen::Index nt = cost.rows(), nd = cost.cols();
  augmented->setConstant(nt, nd + nt, std::numeric_limits<double>::infinity());
  augmented->leftCols(nd) = cost;
  for (Eigen::Index t = 0; t < nt; ++t)
    if (std::isfinite(min_log_det[t])) (*augmented)(t, nd + t) = gate_chi2 + min_log_det[t];
}

// The summed pair costs of an assignment of the augmented matrix and its number of pairs, or
// +infinity when a track that has candidates got no column (a forbidden partition).
double PairsCost(const Eigen::MatrixXd& augmented, Eigen::Index nd, const std::vector<int>& columns, int* pairs) {
  double total = 0.0;
  *pairs = 0;
  for (Eigen::Index t = 0; t < augmented.rows(); ++t) {
    if (!std::isfinite(augmented(t, nd + t))) continue;  // no candidate: never assigned
    if (columns[t] < 0) return std::numeric_limits<double>::infinity();
    if (columns[t] >= nd) continue;
    total += augmented(t, columns[t]);
    ++*pairs;
  }
  return total;
}

// The cost of `match` (the decision, detections' columns or -1) and the second best into
// *choice: the augmented optimum when the decision took a shortcut to another assignment
// (`decided_is_optimum` false: it may have), else
// the best with one of its pairs or unassigned choices forbidden (Murty's first partition),
// ranked as the assignment ranks (unassigned tracks at their gate's cost).
void FindAlternative(const Eigen::MatrixXd& cost, const std::vector<double>& min_log_det, double gate_chi2,
                     const std::vector<int>& match, bool decided_is_optimum, AssociationScratch* scratch,
                     AssociationChoice* choice) {
  const Eigen::Index nt = cost.rows(), nd = cost.cols();
  for (Eigen::Index t = 0; t < nt; ++t) {
    if (match[t] < 0) continue;
    choice->cost += cost(t, match[t]);
    ++choice->pairs;
  }
  choice->alternative = match;
  if (!choice->find_alternative) return;
  Eigen::MatrixXd& augmented = scratch->augmented;
  FillAugmented(cost, min_log_det, gate_chi2, &augmented);
  std::vector<int> decided(nt);
  for (Eigen::Index t = 0; t < nt; ++t) {
    const bool candidates = std::isfinite(augmented(t, nd + t));
    decided[t] = match[t] >= 0 ? match[t] : candidates ? static_cast<int>(nd + t) : -1;
  }
  const auto take = [&](const std::vector<int>& columns) {
    int pairs = 0;
    const double other_cost = PairsCost(augmented, nd, columns, &pairs);
    if (!std::isfinite(other_cost)) return false;
    choice->has_alternative = true;
    choice->alternative_cost = other_cost;
    choice->alternative_pairs = pairs;
    choice->alternative = columns;
    for (int& r : choice->alternative)
      if (r >= nd) r = -1;
    return true;
  };
  if (!decided_is_optimum) {
    const std::vector<int> optimum = MinCostAssignment(augmented);
    if (optimum != decided && take(optimum)) return;
  }
  // Forbidding one pair changes only the tracks that share candidates with it, directly or
  // through others (its component): each alternative re-solves that component alone.
  std::vector<int> component(nt);
  for (Eigen::Index t = 0; t < nt; ++t) component[t] = static_cast<int>(t);
  const auto root = [&](int t) {
    while (component[t] != t) t = component[t] = component[component[t]];
    return t;
  };
  for (Eigen::Index d = 0; d < nd; ++d) {
    int first = -1;
    for (Eigen::Index t = 0; t < nt; ++t) {
      if (!std::isfinite(augmented(t, d))) continue;
      if (first < 0) first = static_cast<int>(t);
      else component[root(static_cast<int>(t))] = root(first);
    }
  }
  // Each component's tracks (those with candidates), columns (their detections, then their
  // "unassigned" columns) and sub-matrix, built when its first track is reached.
  struct Component {
    std::vector<int> rows, cols;
    Eigen::MatrixXd sub;
    double decided_total = 0.0;
  };
  std::vector<Component> components;
  std::vector<int> component_of_root(nt, -1);
  const auto component_of = [&](int t) -> Component& {
    int& index = component_of_root[root(t)];
    if (index >= 0) return components[index];
    index = static_cast<int>(components.size());
    Component& c = components.emplace_back();
    for (Eigen::Index r = 0; r < nt; ++r)
      if (decided[r] >= 0 && root(static_cast<int>(r)) == root(t)) c.rows.push_back(static_cast<int>(r));
    for (Eigen::Index d = 0; d < nd; ++d)
      for (int r : c.rows)
        if (std::isfinite(augmented(r, d))) {
          c.cols.push_back(static_cast<int>(d));
          break;
        }
    for (int r : c.rows) c.cols.push_back(static_cast<int>(nd) + r);
    c.sub.resize(static_cast<Eigen::Index>(c.rows.size()), static_cast<Eigen::Index>(c.cols.size()));
    for (size_t i = 0; i < c.rows.size(); ++i) {
      c.decided_total += augmented(c.rows[i], decided[c.rows[i]]);
      for (size_t j = 0; j < c.cols.size(); ++j) c.sub(i, j) = augmented(c.rows[i], c.cols[j]);
    }
    return c;
  };
  double best_gain = std::numeric_limits<double>::infinity();
  std::vector<int> best_other;
  for (Eigen::Index t = 0; t < nt; ++t) {
    if (decided[t] < 0) continue;
    Component& c = component_of(static_cast<int>(t));
    const Eigen::Index i = std::find(c.rows.begin(), c.rows.end(), t) - c.rows.begin();
    const Eigen::Index j = std::find(c.cols.begin(), c.cols.end(), decided[t]) - c.cols.begin();
    const double kept = c.sub(i, j);
    c.sub(i, j) = std::numeric_limits<double>::infinity();
    const std::vector<int> solved = MinCostAssignment(c.sub);
    c.sub(i, j) = kept;
    if (std::find(solved.begin(), solved.end(), -1) != solved.end()) continue;  // its track's only choice
    std::vector<int> other = decided;
    double total = 0.0;
    for (size_t k = 0; k < c.rows.size(); ++k) {
      other[c.rows[k]] = c.cols[solved[k]];
      total += c.sub(k, solved[k]);
    }
    // The assignment's own ranking: pairs and unassigned tracks at their columns' costs.
    const double gain = total - c.decided_total;
    if (gain < best_gain) {
      best_gain = gain;
      best_other = std::move(other);
    }
  }
  if (!best_other.empty()) take(best_other);
}

}  // namespace

void AssociateGlobal(const std::vector<LinearisedTrack>& tracks, std::span<const PixelObservation> detections,
                     double gate_chi2, AssociationScratch* scratch, std::vector<int>* match, const BoxTerms& box,
                     std::vector<bool>* cut, AssociationChoice* choice) {
  const int nt = static_cast<int>(tracks.size());
  const int nd = static_cast<int>(detections.size());
  std::vector<int>& result = *match;
  result.assign(nt, -1);
  if (cut) cut->assign(nt, false);
  if (choice) {
    const bool find_alternative = choice->find_alternative;
    *choice = AssociationChoice{};
    choice->find_alternative = find_alternative;
  }
  if (nt == 0 || nd == 0) return;
  PairCosts& pairs = scratch->pairs;
  ScorePairs(tracks, detections, gate_chi2, box, &pairs);
  const Eigen::MatrixXd& cost = pairs.cost;
  const std::vector<double>& min_log_det = pairs.min_log_det;
  // Which reading each track's match had, once the assignment is made; and, when asked, what
  // it cost and the second best.
  bool solved = false;  // the decision is the augmented assignment's optimum
  const auto report = [&] {
    if (cut)
      for (int t = 0; t < nt; ++t) (*cut)[t] = result[t] >= 0 && pairs.cut(t, result[t]);
    if (!choice) return;
    FindAlternative(cost, min_log_det, gate_chi2, result, solved, scratch, choice);
    choice->alternative_cut.assign(nt, false);
    for (int t = 0; t < nt; ++t)
      choice->alternative_cut[t] = choice->alternative[t] >= 0 && pairs.cut(t, choice->alternative[t]);
  };
  if (!pairs.any) return;
  if (pairs.disjoint) {
    result = pairs.last_candidate;  // each track's only candidate
    report();
    return;
  }
  if (nt == 1 || nd == 1) {
    // The common case (one object of a class in view): the best allowed entry; ties go to the
    // lowest index, as in MinCostAssignment.
    Eigen::Index rt = 0, rd = 0;
    pairs.cost.minCoeff(&rt, &rd);
    result.assign(nt, -1);
    result[rt] = static_cast<int>(rd);
    report();
    return;
  }
  // Global nearest neighbour: each track may also stay unassigned, at the cost of a detection
  // on its gate (its own column beyond the detections'). Without that choice the assignment
  // maximises the number of pairs first, and a track whose own detection is missing (an
  // occluded person) takes its neighbour's, pushing the neighbour onto a third.
  Eigen::MatrixXd& augmented = scratch->augmented;
  FillAugmented(cost, min_log_det, gate_chi2, &augmented);
  result = MinCostAssignment(augmented);
  for (int& r : result)
    if (r >= nd) r = -1;
  solved = true;
  report();
}

std::vector<int> AssociateNearestRay(const std::vector<Ray>& rays, const std::vector<Eigen::Vector3d>& track_positions,
                                     double max_distance_m) {
  std::vector<int> result(rays.size(), -1);
  for (size_t d = 0; d < rays.size(); ++d) {
    double best = max_distance_m;
    for (size_t t = 0; t < track_positions.size(); ++t) {
      if ((track_positions[t] - rays[d].origin_in_world).dot(rays[d].direction_in_world) <= 0.0) continue;
      const double dist = PointRayDistance(track_positions[t], rays[d]);
      if (dist < best) {
        best = dist;
        result[d] = static_cast<int>(t);
      }
    }
  }
  return result;
}

}  // namespace mvtrack
