#include "mvtrack/tracking/initiator.h"

#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/triangulation.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

Ray MakeRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return Ray{o, d.normalized()}; }

TEST(Triangulation, ClosestApproachOfSkewLines) {
  const Ray a = MakeRay(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0));
  const Ray b = MakeRay(Eigen::Vector3d(2, -1, 0.3), Eigen::Vector3d(0, 1, 0));
  const RayApproach r = ClosestApproach(a, b);
  EXPECT_NEAR(r.distance_m, 0.3, 1e-12);
  EXPECT_NEAR(r.t_a, 2.0, 1e-12);
  EXPECT_NEAR(r.t_b, 1.0, 1e-12);
  EXPECT_TRUE(r.midpoint_in_world.isApprox(Eigen::Vector3d(2, 0, 0.15), 1e-12));
  EXPECT_NEAR(RayAngle(a, b), 1.5707963267948966, 1e-12);
  // Parallel lines: distance between them.
  EXPECT_NEAR(ClosestApproach(a, MakeRay(Eigen::Vector3d(0, 0.5, 0), Eigen::Vector3d(-1, 0, 0))).distance_m, 0.5, 1e-12);
}

TEST(Triangulation, RefinementRecoversThePointFromNoisyPixels) {
  const auto cams = test::RingCameras(3);
  const Eigen::Vector3d truth(0.7, -0.9, 0.9);
  std::vector<Ray> rays;
  std::vector<PixelObservation> obs;
  const Eigen::Vector2d offsets[3] = {{0.5, -0.3}, {-0.4, 0.2}, {0.1, 0.6}};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d px = *cams[i].ProjectWorld(truth) + offsets[i];
    rays.push_back(*cams[i].RayFromPixel(px));
    obs.push_back({i, 0, px, 1.0});
  }
  Eigen::Vector3d p;
  ASSERT_TRUE(IntersectRays(rays, &p));
  EXPECT_LT((p - truth).norm(), 0.01);
  const double rms = RefineByReprojection(cams, obs, 5, &p);
  EXPECT_LT(rms, 0.6);
  EXPECT_LT((p - truth).norm(), 0.005);
  // Exact pixels give the exact point.
  for (int i = 0; i < 3; ++i) obs[i].pixel = *cams[i].ProjectWorld(truth);
  EXPECT_LT(RefineByReprojection(cams, obs, 5, &p), 1e-6);
  EXPECT_LT((p - truth).norm(), 1e-7);
}

std::vector<InitiationRay> RaysOf(const std::vector<Camera>& cams, const std::vector<int>& which,
                                  const Eigen::Vector3d& point) {
  std::vector<InitiationRay> rays;
  for (int c : which) {
    const Eigen::Vector2d px = *cams[c].ProjectWorld(point);
    rays.push_back({{c, 0, px, 1.0}, *cams[c].RayFromPixel(px)});
  }
  return rays;
}

TEST(Initiation, UniqueClassesNeedTwoCamerasOthersThree) {
  const auto cams = test::RingCameras(4);
  const Eigen::Vector3d object(0.8, -0.7, 0.8);
  const InitiationOptions options;
  const auto two = RaysOf(cams, {0, 1}, object);
  const auto found = FindNewObjects(cams, two, 2, {}, 0.25, options);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT((found[0].position_in_world - object).norm(), 1e-6);
  EXPECT_EQ(found[0].num_effective_cameras, 2);
  EXPECT_TRUE(FindNewObjects(cams, two, 3, {}, 0.25, options).empty());
  const auto three = RaysOf(cams, {0, 1, 2}, object);
  const auto found3 = FindNewObjects(cams, three, 3, {}, 0.25, options);
  ASSERT_EQ(found3.size(), 1u);
  EXPECT_EQ(found3[0].rays.size(), 3u);
}

TEST(Initiation, NearlyParallelRaysCountAsOneCamera) {
  // Two cameras 20 cm apart see the object at an angle far below pi/8.
  std::vector<Camera> cams = {
      test::LookAtCamera("a", Eigen::Vector3d(3, -1, 2), Eigen::Vector3d(0.8, -0.8, 0.75)),
      test::LookAtCamera("b", Eigen::Vector3d(3, -0.8, 2), Eigen::Vector3d(0.8, -0.8, 0.75)),
      test::LookAtCamera("c", Eigen::Vector3d(0.8, 2.0, 2.5), Eigen::Vector3d(0.8, -0.8, 0.75))};
  const Eigen::Vector3d object(0.8, -0.8, 0.8);
  const InitiationOptions options;
  const auto ab = RaysOf(cams, {0, 1}, object);
  EXPECT_EQ(CountEffectiveCameras({ab[0].ray, ab[1].ray}, options.parallel_angle_rad), 1);
  EXPECT_TRUE(FindNewObjects(cams, ab, 2, {}, 0.25, options).empty());
  const auto abc = RaysOf(cams, {0, 1, 2}, object);
  const auto found = FindNewObjects(cams, abc, 2, {}, 0.25, options);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].num_effective_cameras, 2);
  // ... which is not enough for a class with several instances.
  EXPECT_TRUE(FindNewObjects(cams, abc, 3, {}, 0.25, options).empty());
}

TEST(Initiation, NoNewObjectNearAnExistingTrackAndTwoObjectsApart) {
  const auto cams = test::RingCameras(4);
  const Eigen::Vector3d a(0.6, -0.6, 0.8), b(1.0, -1.1, 0.8);
  std::vector<InitiationRay> rays = RaysOf(cams, {0, 1, 2, 3}, a);
  for (const auto& r : RaysOf(cams, {0, 1, 2, 3}, b)) rays.push_back(r);
  const InitiationOptions options;
  const auto both = FindNewObjects(cams, rays, 3, {}, 0.25, options);
  ASSERT_EQ(both.size(), 2u);
  // Every ray is used at most once.
  std::vector<int> used;
  for (const auto& n : both) used.insert(used.end(), n.rays.begin(), n.rays.end());
  std::sort(used.begin(), used.end());
  EXPECT_EQ(std::adjacent_find(used.begin(), used.end()), used.end());
  const auto one = FindNewObjects(cams, rays, 3, {a + Eigen::Vector3d(0.1, 0, 0)}, 0.25, options);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_LT((one[0].position_in_world - b).norm(), 1e-6);
  // With the relaxed distance the object 10 cm away is found again.
  EXPECT_EQ(FindNewObjects(cams, rays, 3, {a + Eigen::Vector3d(0.1, 0, 0)}, 0.04, options).size(), 2u);
}

TEST(Initiation, RaysThatMissEachOtherStartNothing) {
  const auto cams = test::RingCameras(3);
  std::vector<InitiationRay> rays = RaysOf(cams, {0}, Eigen::Vector3d(0.6, -0.6, 0.8));
  for (const auto& r : RaysOf(cams, {1}, Eigen::Vector3d(1.1, -1.1, 0.8))) rays.push_back(r);
  for (const auto& r : RaysOf(cams, {2}, Eigen::Vector3d(0.2, -1.4, 0.8))) rays.push_back(r);
  EXPECT_TRUE(FindNewObjects(cams, rays, 2, {}, 0.25, InitiationOptions()).empty());
}

// With max_reprojection_sigmas a new object's boxes must agree within their own noise, whatever
// it is in pixels: the same offsets (a few pixels) pass for boxes whose noise is 10 px and fail for
// boxes of 1 px, where the pixel limit takes both.
TEST(Initiation, TheReprojectionLimitInSigmasFollowsEachBoxsNoise) {
  const auto cams = test::RingCameras(3);
  const Eigen::Vector3d object(0.7, -0.9, 0.9);
  const Eigen::Vector2d offsets[3] = {{6.0, -4.0}, {-5.0, 3.0}, {2.0, 7.0}};
  std::vector<InitiationRay> rays;
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector2d px = *cams[c].ProjectWorld(object) + offsets[c];
    rays.push_back({{c, 0, px, 1.0}, *cams[c].RayFromPixel(px)});
  }
  InitiationOptions options;
  options.ray_distance_m = 0.2;
  const auto by_px = FindNewObjects(cams, rays, 2, {}, 0.25, options);
  ASSERT_EQ(by_px.size(), 1u);
  const double rms_px = by_px[0].rms_reprojection_px;
  EXPECT_GT(rms_px, 3.0);
  EXPECT_LT(rms_px, options.max_reprojection_px);
  options.max_reprojection_sigmas = 3.0;
  EXPECT_TRUE(FindNewObjects(cams, rays, 2, {}, 0.25, options).empty());  // 1 px boxes: several sigmas off
  for (InitiationRay& r : rays) r.observation.sigma_px = 10.0;
  const auto by_sigmas = FindNewObjects(cams, rays, 2, {}, 0.25, options);
  ASSERT_EQ(by_sigmas.size(), 1u);
  ASSERT_EQ(by_sigmas[0].rays.size(), 3u);
  const std::vector<PixelObservation> obs = {rays[0].observation, rays[1].observation, rays[2].observation};
  EXPECT_NEAR(ReprojectionRmsSigmas(cams, obs, by_sigmas[0].position_in_world), rms_px / 10.0, 1e-6);
  // The gate's noise, where the observation has one (a low confidence does not widen it).
  for (InitiationRay& r : rays) r.observation.gate_sigma_px = 1.0;
  EXPECT_TRUE(FindNewObjects(cams, rays, 2, {}, 0.25, options).empty());
  options.max_reprojection_sigmas = -1.0;
  EXPECT_THROW(options.Check(), OptionError);
}

}  // namespace
}  // namespace mvtrack
