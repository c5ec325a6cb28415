#include "mvtrack/evaluation/hota.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "mvtrack/util/assignment.h"

namespace mvtrack {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::MatrixXd Similarity(const EvalFrame& frame, double threshold_m) {
  const Eigen::MatrixXd d = DistanceMatrix(frame);
  // Infinite distance (other class) gives 1 - inf = -inf, clamped to 0.
  return (1.0 - d.array() / threshold_m).max(0.0).matrix();
}

struct AlphaCounts {
  double tp = 0.0, fn = 0.0, fp = 0.0, loc_sum = 0.0;
  Eigen::MatrixXd matches;  // truth x track ids: frames matched at this alpha
};

}  // namespace

double HotaAlpha(int k) { return 0.05 * (k + 1); }

HotaMetrics ComputeHota(const EvalSequence& sequence, double threshold_m) {
  HotaMetrics out;
  const std::map<int, Eigen::Index> truth_index = IndexIds(sequence, true);
  const std::map<int, Eigen::Index> track_index = IndexIds(sequence, false);
  const Eigen::Index nt = static_cast<Eigen::Index>(truth_index.size());
  const Eigen::Index nh = static_cast<Eigen::Index>(track_index.size());
  const int num_truth = CountTruthPoints(sequence);
  const int num_tracks = CountTrackPoints(sequence);
  if (num_truth == 0 || num_tracks == 0) {
    // TrackEval: nothing can match; DetA and AssA are 0, LocA is 1 by convention.
    out.loca = 1.0;
    return out;
  }

  std::vector<Eigen::MatrixXd> similarities(sequence.frames.size());
  std::vector<std::vector<Eigen::Index>> truth_rows(sequence.frames.size()), track_cols(sequence.frames.size());
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(nt, nh);
  Eigen::VectorXd truth_count = Eigen::VectorXd::Zero(nt);
  Eigen::RowVectorXd track_count = Eigen::RowVectorXd::Zero(nh);
  for (size_t fi = 0; fi < sequence.frames.size(); ++fi) {
    const EvalFrame& f = sequence.frames[fi];
    for (const EvalItem& t : f.truth) truth_rows[fi].push_back(truth_index.at(t.id));
    for (const EvalItem& h : f.tracks) track_cols[fi].push_back(track_index.at(h.id));
    similarities[fi] = Similarity(f, threshold_m);
    const Eigen::MatrixXd& s = similarities[fi];
    for (Eigen::Index r : truth_rows[fi]) truth_count(r) += 1.0;
    for (Eigen::Index c : track_cols[fi]) track_count(c) += 1.0;
    if (s.size() == 0) continue;
    const Eigen::VectorXd row_sum = s.rowwise().sum();
    const Eigen::RowVectorXd col_sum = s.colwise().sum();
    for (Eigen::Index i = 0; i < s.rows(); ++i)
      for (Eigen::Index j = 0; j < s.cols(); ++j) {
        const double denom = row_sum(i) + col_sum(j) - s(i, j);
        if (denom > kEps)
          potential(truth_rows[fi][static_cast<size_t>(i)], track_cols[fi][static_cast<size_t>(j)]) += s(i, j) / denom;
      }
  }
  Eigen::MatrixXd global_alignment(nt, nh);
  for (Eigen::Index i = 0; i < nt; ++i)
    for (Eigen::Index j = 0; j < nh; ++j)
      global_alignment(i, j) = potential(i, j) / (truth_count(i) + track_count(j) - potential(i, j));

  std::array<AlphaCounts, kNumHotaAlphas> counts;
  for (AlphaCounts& c : counts) c.matches = Eigen::MatrixXd::Zero(nt, nh);
  for (size_t fi = 0; fi < sequence.frames.size(); ++fi) {
    const Eigen::MatrixXd& s = similarities[fi];
    const double frame_truth = static_cast<double>(s.rows()), frame_tracks = static_cast<double>(s.cols());
    if (s.rows() == 0 || s.cols() == 0) {
      for (AlphaCounts& c : counts) {
        c.fn += frame_truth;
        c.fp += frame_tracks;
      }
      continue;
    }
    Eigen::MatrixXd cost(s.rows(), s.cols());
    for (Eigen::Index i = 0; i < s.rows(); ++i)
      for (Eigen::Index j = 0; j < s.cols(); ++j)
        cost(i, j) = -global_alignment(truth_rows[fi][static_cast<size_t>(i)], track_cols[fi][static_cast<size_t>(j)]) * s(i, j);
    const std::vector<int> assigned = MinCostAssignment(cost);
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      AlphaCounts& c = counts[static_cast<size_t>(a)];
      double matched = 0.0;
      for (Eigen::Index i = 0; i < s.rows(); ++i) {
        const int j = assigned[static_cast<size_t>(i)];
        if (j < 0 || s(i, j) < HotaAlpha(a) - kEps) continue;
        matched += 1.0;
        c.loc_sum += s(i, j);
        c.matches(truth_rows[fi][static_cast<size_t>(i)], track_cols[fi][static_cast<size_t>(j)]) += 1.0;
      }
      c.tp += matched;
      c.fn += frame_truth - matched;
      c.fp += frame_tracks - matched;
    }
  }

  for (int a = 0; a < kNumHotaAlphas; ++a) {
    const AlphaCounts& c = counts[static_cast<size_t>(a)];
    double assa = 0.0, assre = 0.0, asspr = 0.0;
    for (Eigen::Index i = 0; i < nt; ++i)
      for (Eigen::Index j = 0; j < nh; ++j) {
        const double mc = c.matches(i, j);
        if (mc == 0.0) continue;
        assa += mc * mc / std::max(1.0, truth_count(i) + track_count(j) - mc);
        assre += mc * mc / std::max(1.0, truth_count(i));
        asspr += mc * mc / std::max(1.0, track_count(j));
      }
    const double tp1 = std::max(1.0, c.tp);
    const double deta = c.tp / std::max(1.0, c.tp + c.fn + c.fp);
    const double hota = std::sqrt(deta * assa / tp1);
    out.hota_at_alpha[static_cast<size_t>(a)] = hota;
    out.hota += hota / kNumHotaAlphas;
    out.deta += deta / kNumHotaAlphas;
    out.assa += assa / tp1 / kNumHotaAlphas;
    out.assre += assre / tp1 / kNumHotaAlphas;
    out.asspr += asspr / tp1 / kNumHotaAlphas;
    out.detre += c.tp / std::max(1.0, c.tp + c.fn) / kNumHotaAlphas;
    out.detpr += c.tp / std::max(1.0, c.tp + c.fp) / kNumHotaAlphas;
    out.loca += std::max(1e-10, c.loc_sum) / std::max(1e-10, c.tp) / kNumHotaAlphas;
  }
  return out;
}

}  // namespace mvtrack
