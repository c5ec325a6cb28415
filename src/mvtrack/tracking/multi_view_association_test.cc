#include "mvtrack/tracking/multi_view_association.h"

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

// Two people 0.6 m apart seen by four cameras; observations sorted by camera as the tracker
// has them.
struct TwoPeople {
  std::vector<Camera> cameras = test::RingCameras(4);
  Eigen::Vector3d a{0.5, -0.8, 0.85}, b{1.1, -0.8, 0.85};
  std::vector<PixelObservation> obs;
  std::vector<int> all;
  TwoPeople() {
    for (int c = 0; c < 4; ++c)
      for (const Eigen::Vector3d& p : {a, b}) {
        obs.push_back({c, 0, *cameras[c].ProjectWorld(p), 2.0});
        all.push_back(static_cast<int>(obs.size()) - 1);
      }
  }
};

InitiationOptions PeopleOptions() {
  InitiationOptions o;
  o.ray_distance_m = 0.3;
  return o;
}

TEST(ClusterViews, GroupsEachPersonsDetectionsAcrossCameras) {
  const TwoPeople s;
  const std::vector<ViewCluster> clusters = ClusterViews(s.cameras, s.obs, s.all, TrackingVolume(), PeopleOptions());
  ASSERT_EQ(clusters.size(), 2u);
  for (const ViewCluster& c : clusters) {
    ASSERT_EQ(c.observations.size(), 4u);  // one per camera
    const Eigen::Vector3d& truth = (c.position_in_world - s.a).norm() < 0.3 ? s.a : s.b;
    EXPECT_LT((c.position_in_world - truth).norm(), 1e-6);
    for (int o : c.observations) EXPECT_LT((*s.cameras[s.obs[o].camera].ProjectWorld(truth) - s.obs[o].pixel).norm(), 1e-6);
    // 2 px at ~3.5 m through four cameras: a few millimetres, never more than a centimetre.
    const double sigma_m = std::sqrt(c.covariance_m2.trace());
    EXPECT_GT(sigma_m, 1e-4);
    EXPECT_LT(sigma_m, 0.01);
  }
  // Detections of one camera only make no cluster; a volume they miss, neither.
  EXPECT_TRUE(ClusterViews(s.cameras, s.obs, {0, 1}, TrackingVolume(), PeopleOptions()).empty());
  const TrackingVolume elsewhere({{10, 10}, {11, 10}, {11, 11}}, 0.0, 2.0);
  EXPECT_TRUE(ClusterViews(s.cameras, s.obs, s.all, elsewhere, PeopleOptions()).empty());
}

TEST(AssociateClusters, MatchesInTheWorldAndGates) {
  const TwoPeople s;
  const std::vector<ViewCluster> clusters = ClusterViews(s.cameras, s.obs, s.all, TrackingVolume(), PeopleOptions());
  ASSERT_EQ(clusters.size(), 2u);
  const int cluster_of_a = (clusters[0].position_in_world - s.a).norm() < 0.3 ? 0 : 1;
  // Predictions 15 cm off (10 cm sigma), listed b first; a third track far from both.
  Gaussian3 ta, tb, far;
  ta.mean = s.a + Eigen::Vector3d(0.15, 0, 0);
  tb.mean = s.b - Eigen::Vector3d(0.15, 0, 0);
  far.mean = Eigen::Vector3d(3, 2, 0.85);
  ta.cov = tb.cov = far.cov = 0.01 * Eigen::Matrix3d::Identity();
  EXPECT_EQ(AssociateClusters({tb, ta, far}, clusters, 16.3), (std::vector<int>{1 - cluster_of_a, cluster_of_a, -1}));
  // A track halfway between the two people, but its own person missing: it is left alone
  // rather than taking the neighbour's cluster from that neighbour's track.
  Gaussian3 between;
  between.mean = 0.5 * (s.a + s.b);
  between.cov = 0.04 * Eigen::Matrix3d::Identity();
  const std::vector<ViewCluster> only_b = {clusters[1 - cluster_of_a]};
  EXPECT_EQ(AssociateClusters({between, tb}, only_b, 16.3), (std::vector<int>{-1, 0}));
  EXPECT_EQ(AssociateClusters({}, clusters, 16.3), std::vector<int>{});
  EXPECT_EQ(AssociateClusters({ta}, {}, 16.3), (std::vector<int>{-1}));
}

TEST(PointCovariance, ParallelRaysDoNotFixAPoint) {
  const auto cameras = test::RingCameras(4);
  const Eigen::Vector3d p(0.8, -0.8, 0.85);
  const std::vector<PixelObservation> one = {{0, 0, *cameras[0].ProjectWorld(p), 1.0}};
  EXPECT_DOUBLE_EQ(PointCovarianceM2(cameras, one, p)(0, 0), 1e6);
  const std::vector<PixelObservation> two = {one[0], {2, 0, *cameras[2].ProjectWorld(p), 1.0}};
  EXPECT_LT(PointCovarianceM2(cameras, two, p).trace(), 1e-4);
}

}  // namespace
}  // namespace mvtrack
