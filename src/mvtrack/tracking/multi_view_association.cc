#include "mvtrack/tracking/multi_view_association.h"

#include <cmath>
#include <limits>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/initiator.h"
#include "mvtrack/util/assignment.h"

namespace mvtrack {

Eigen::Matrix3d PointCovarianceM2(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& members,
                                  const Eigen::Vector3d& point_in_world) {
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  Gaussian3 at;
  at.mean = point_in_world;
  at.cov.setZero();
  for (const PixelObservation& o : members) {
    PixelInnovation lin;
    if (!LinearisePixel(cameras[o.camera], at, &lin)) continue;
    information += lin.jacobian.transpose() * lin.jacobian / (o.sigma_px * o.sigma_px);
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(information);
  // Two cameras at a useful angle give an information matrix far from singular; anything
  // near it (parallel rays) says the point is not fixed.
  const Eigen::Vector3d d = ldlt.vectorD();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-9 * std::max(1.0, d.maxCoeff())))
    return 1e6 * Eigen::Matrix3d::Identity();
  return ldlt.solve(Eigen::Matrix3d::Identity());
}

std::vector<ViewCluster> ClusterViews(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& obs,
                                      const std::vector<int>& candidates, const TrackingVolume& volume,
                                      const InitiationOptions& options) {
  std::vector<InitiationRay> rays;
  std::vector<int> ray_obs;
  for (int o : candidates) {
    const auto ray = cameras[obs[o].camera].RayFromPixel(obs[o].pixel);
    if (!ray || !volume.RayMeets(*ray)) continue;
    rays.push_back({obs[o], *ray});
    ray_obs.push_back(o);
  }
  std::vector<ViewCluster> clusters;
  for (const NewObject& n : FindNewObjects(cameras, rays, /*min_cameras=*/2, {}, 0.0, options)) {
    if (!volume.Contains(n.position_in_world)) continue;
    ViewCluster c;
    c.position_in_world = n.position_in_world;
    std::vector<PixelObservation> members;
    for (int r : n.rays) {
      c.observations.push_back(ray_obs[r]);
      members.push_back(obs[ray_obs[r]]);
    }
    c.covariance_m2 = PointCovarianceM2(cameras, members, c.position_in_world);
    clusters.push_back(std::move(c));
  }
  return clusters;
}

std::vector<int> AssociateClusters(const std::vector<Gaussian3>& tracks, const std::vector<ViewCluster>& clusters,
                                   double gate_chi2) {
  const int nt = static_cast<int>(tracks.size());
  const int nc = static_cast<int>(clusters.size());
  if (nt == 0 || nc == 0) return std::vector<int>(nt, -1);
  // Columns nc + t: track t unassigned, at the cost of a cluster on its gate (see
  // AssociateGlobal: no track takes a neighbour's cluster because its own is missing).
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(nt, nc + nt, std::numeric_limits<double>::infinity());
  for (int t = 0; t < nt; ++t) {
    for (int c = 0; c < nc; ++c) {
      const Eigen::Matrix3d s = tracks[t].cov + clusters[c].covariance_m2;
      const Eigen::LLT<Eigen::Matrix3d> llt(s);
      if (llt.info() != Eigen::Success) continue;
      const Eigen::Vector3d r = tracks[t].mean - clusters[c].position_in_world;
      const double d2 = r.dot(llt.solve(r));
      if (!(d2 <= gate_chi2)) continue;
      const Eigen::Matrix3d l = llt.matrixL();
      const double log_det = 2.0 * l.diagonal().array().log().sum();
      cost(t, c) = d2 + log_det;
      cost(t, nc + t) = std::min(cost(t, nc + t), gate_chi2 + log_det);
    }
  }
  std::vector<int> match = MinCostAssignment(cost);
  for (int& m : match)
    if (m >= nc) m = -1;
  return match;
}

}  // namespace mvtrack
