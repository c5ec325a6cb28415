#include "mvtrack/tracking/association.h"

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

bool MayBeCutAtTheBottom(const Camera& camera, double width_over_height, const std::vector<double>& depth_m,
                         const std::vector<LinearisedTrack>& tracks, size_t a) {
  const double image_bottom_px = camera.intrinsics().height_px - kImageBorderPx;
  if (tracks[a].pixel.predicted_px.y() + 0.5 * tracks[a].predicted_height_px >= image_bottom_px) return true;
  for (size_t b = 0; b < tracks.size(); ++b) {
    if (b == a || !tracks[b].visible || !(depth_m[b] < depth_m[a])) continue;
    const double half_widths = 0.5 * width_over_height * (tracks[a].predicted_height_px + tracks[b].predicted_height_px);
    if (std::abs(tracks[a].pixel.predicted_px.x() - tracks[b].pixel.predicted_px.x()) < half_widths) return true;
  }
  return false;
}

void KeepCutReadingsWhereOccluded(const Camera& camera, double width_over_height, const std::vector<double>& depth_m,
                                  std::vector<LinearisedTrack>* tracks) {
  // Occluders are judged by `visible` alone, so clearing top_visible on the way is safe.
  for (size_t a = 0; a < tracks->size(); ++a)
    if ((*tracks)[a].top_visible)
      (*tracks)[a].top_visible = MayBeCutAtTheBottom(camera, width_over_height, depth_m, *tracks, a);
}

double CutBoxCost(double probability) {
  if (!(probability > 0.0 && probability < 1.0)) return -1.0;
  return 2.0 * std::log((1.0 - probability) / probability);
}

namespace {

// The negative log-likelihood of `detection` for `track`, in units of a squared Mahalanobis
// distance, with its log det S and whether the cut-box reading gave it; +infinity outside the
// gates.
struct PairCost {
  double cost = std::numeric_limits<double>::infinity();
  double log_det = 0.0;
  bool cut = false;
};

// Gates `pixel` with the detection's GateSigmaPx; inside the gate, *d2 and *log_det are those
// of its sigma_px (the cost), and the result is true.
bool GatedMahalanobis(const PixelInnovation& lin, const Eigen::Vector2d& pixel, const PixelObservation& detection,
                      double gate_chi2, double* d2, double* log_det) {
  PixelMahalanobis(lin, pixel, detection.GateSigmaPx(), d2, log_det);
  if (!(*d2 <= gate_chi2)) return false;
  if (detection.sigma_px != detection.GateSigmaPx()) PixelMahalanobis(lin, pixel, detection.sigma_px, d2, log_det);
  return true;
}

PairCost ScorePair(const LinearisedTrack& track, const PixelObservation& detection, double gate_chi2,
                   const BoxTerms& box) {
  PairCost best;
  double d2 = 0.0, log_det = 0.0;
  const bool heights = box.height_log_sigma > 0.0 && track.predicted_height_px > 0.0 && detection.box_height_px > 0.0;
  if (GatedMahalanobis(track.pixel, detection.pixel, detection, gate_chi2, &d2, &log_det)) {
    // Negative log-likelihood: pure Mahalanobis distance would favour uncertain tracks.
    best.cost = d2 + log_det;
    best.log_det = log_det;
    if (heights) {
      const double z = std::log(detection.box_height_px / track.predicted_height_px) / box.height_log_sigma;
      best.cost += std::min(z * z, kBoxHeightTruncationD2);
    }
  }
  // A box cut at the bottom keeps its top: scored there, at the prior cost of the reading.
  if (box.cut_box_cost >= 0.0 && heights && track.top_visible && detection.top_known &&
      detection.box_height_px < track.predicted_height_px &&
      GatedMahalanobis(track.top, detection.top_px, detection, gate_chi2, &d2, &log_det)) {
    const double cut = d2 + log_det + box.cut_box_cost;
    if (cut < best.cost) best = {cut, log_det, true};
  }
  return best;
}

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
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd& cost = scratch->cost;
  if (cost.rows() != nt || cost.cols() != nd) cost.resize(nt, nd);
  cost.setConstant(kInf);
  scratch->cut.setConstant(nt, nd, false);
  std::vector<int>& per_detection = scratch->candidates_per_detection;
  per_detection.assign(nd, 0);
  std::vector<double>& min_log_det = scratch->min_log_det;  // per track, over its candidates
  min_log_det.assign(nt, kInf);
  // Which reading each track's match had, once the assignment is made; and, when asked, what
  // it cost and the second best.
  bool solved = false;  // the decision is the augmented assignment's optimum
  const auto report = [&] {
    if (cut)
      for (int t = 0; t < nt; ++t) (*cut)[t] = result[t] >= 0 && scratch->cut(t, result[t]);
    if (!choice) return;
    FindAlternative(cost, min_log_det, gate_chi2, result, solved, scratch, choice);
    choice->alternative_cut.assign(nt, false);
    for (int t = 0; t < nt; ++t)
      choice->alternative_cut[t] = choice->alternative[t] >= 0 && scratch->cut(t, choice->alternative[t]);
  };
  // True while every track and every detection has at most one candidate: then the only
  // assignment with the most pairs is "each track its candidate", which is what
  // MinCostAssignment returns, without solving.
  bool disjoint = true;
  bool any = false;
  for (int t = 0; t < nt; ++t) {
    if (!tracks[t].visible) continue;
    int candidates = 0;
    for (int d = 0; d < nd; ++d) {
      const PairCost pair = ScorePair(tracks[t], detections[d], gate_chi2, box);
      if (!std::isfinite(pair.cost)) continue;
      cost(t, d) = pair.cost;
      scratch->cut(t, d) = pair.cut;
      min_log_det[t] = std::min(min_log_det[t], pair.log_det);
      any = true;
      if (++candidates > 1 || ++per_detection[d] > 1) disjoint = false;
      if (disjoint) result[t] = d;
    }
  }
  if (!any) return;
  if (disjoint) {
    report();
    return;
  }
  if (nt == 1 || nd == 1) {
    // The common case (one object of a class in view): the best allowed entry; ties go to the
    // lowest index, as in MinCostAssignment.
    Eigen::Index rt = 0, rd = 0;
    cost.minCoeff(&rt, &rd);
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

double PredictedBoxHeightPx(const Camera& camera, const Eigen::Vector3d& point_in_world, double height_m,
                            bool point_is_bottom) {
  if (!(height_m > 0.0)) return 0.0;
  Eigen::Vector3d bottom = point_in_world;
  if (!point_is_bottom) bottom.z() -= 0.5 * height_m;
  const auto bottom_px = camera.ProjectWorld(bottom);
  const auto top_px = camera.ProjectWorld(bottom + Eigen::Vector3d(0.0, 0.0, height_m));
  return bottom_px && top_px ? (*top_px - *bottom_px).norm() : 0.0;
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
