#include "mvtrack/tracking/tracking_volume.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

Ray MakeRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return Ray{o, d.normalized()}; }

TEST(TrackingVolume, DerivedFromTheLandmarksAndCameras) {
  const RigConfig tsd = BuiltinTsdConfig();
  const auto cameras = test::RingCameras(4);  // centres on a 3 m circle around (0.8, -0.8), z 2.2
  const TrackingVolume v = TrackingVolume::FromOptions(TrackingVolumeOptions(), tsd.scene, cameras);
  ASSERT_TRUE(v.bounded());
  EXPECT_DOUBLE_EQ(v.min_z_m(), -0.5);  // floor at the origin marker, 0.5 m margin
  EXPECT_NEAR(v.max_z_m(), 2.2 + 0.5, 1e-9);
  EXPECT_TRUE(v.Contains({0.8, -0.8, 0.75}));    // on the table
  EXPECT_TRUE(v.Contains({-1.36, 0.5, 0.74}));   // on the counter
  EXPECT_FALSE(v.Contains({0.8, -0.8, -1.0}));   // below the floor
  EXPECT_FALSE(v.Contains({0.8, -0.8, 3.0}));    // above the cameras
  EXPECT_FALSE(v.Contains({0.8, -5.0, 0.75}));   // beyond the cameras
  EXPECT_FALSE(v.Contains({30.0, -0.8, 0.75}));
}

TEST(TrackingVolume, ExplicitBoxAndPolygon) {
  TrackingVolumeOptions o;
  o.min_m = {0, 0, 0};
  o.max_m = {4, 3, 2.5};
  const TrackingVolume box = TrackingVolume::FromOptions(o, SceneConfig(), {});
  EXPECT_TRUE(box.Contains({3.9, 2.9, 2.4}));
  EXPECT_FALSE(box.Contains({4.1, 1, 1}));
  // An L-shaped floor: the notch at x > 2, y > 1.5 is outside.
  o.floor_polygon_m = {0, 0, 4, 0, 4, 1.5, 2, 1.5, 2, 3, 0, 3};
  const TrackingVolume l = TrackingVolume::FromOptions(o, SceneConfig(), {});
  EXPECT_TRUE(l.Contains({3, 1, 1}));
  EXPECT_TRUE(l.Contains({1, 2.5, 1}));
  EXPECT_FALSE(l.Contains({3, 2.5, 1}));
  EXPECT_FALSE(l.Contains({1, 1, 2.6}));
  o.max_m = {4, 3, -1};
  EXPECT_THROW(o.Check(), OptionError);
  EXPECT_FALSE(TrackingVolume().bounded());
  EXPECT_TRUE(TrackingVolume().Contains({1e6, 0, 0}));
}

TEST(TrackingVolume, DistanceOutsideIsToTheNearestFaceEdgeOrCorner) {
  TrackingVolumeOptions o;
  o.min_m = {0, 0, 0};
  o.max_m = {4, 3, 2.5};
  const TrackingVolume box = TrackingVolume::FromOptions(o, SceneConfig(), {});
  EXPECT_DOUBLE_EQ(box.DistanceOutside({3.9, 2.9, 2.4}), 0.0);
  EXPECT_NEAR(box.DistanceOutside({5, 1, 1}), 1.0, 1e-12);              // beyond a wall
  EXPECT_NEAR(box.DistanceOutside({5, 4, 1}), std::sqrt(2.0), 1e-12);   // beyond a corner
  EXPECT_NEAR(box.DistanceOutside({1, 1, 3}), 0.5, 1e-12);              // above the ceiling
  EXPECT_NEAR(box.DistanceOutside({-0.3, 1, -0.4}), 0.5, 1e-12);        // below and beside
  EXPECT_TRUE(std::isinf(box.DistanceOutside({NAN, 1, 1})));
  // The L-shaped floor's notch: 0.5 m from both inner edges is 0.5 m outside.
  o.floor_polygon_m = {0, 0, 4, 0, 4, 1.5, 2, 1.5, 2, 3, 0, 3};
  const TrackingVolume l = TrackingVolume::FromOptions(o, SceneConfig(), {});
  EXPECT_NEAR(l.DistanceOutside({2.5, 2.0, 1}), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(TrackingVolume().DistanceOutside({1e6, 0, 0}), 0.0);
}

TEST(TrackingVolume, RayIntervalEntersAndLeaves) {
  const TrackingVolume box({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, 0.0, 2.5);
  // From outside, level at z = 1, along +x through the box: inside for t in [1, 5].
  const auto in = box.RayInterval(MakeRay({-1, 1, 1}, {1, 0, 0}));
  ASSERT_TRUE(in.has_value());
  EXPECT_NEAR(in->first, 1.0, 1e-12);
  EXPECT_NEAR(in->second, 5.0, 1e-12);
  // A camera inside looking down: from its centre to the floor.
  const auto down = box.RayInterval(MakeRay({2, 1.5, 2.2}, {0, 0, -1}));
  ASSERT_TRUE(down.has_value());
  EXPECT_NEAR(down->first, 0.0, 1e-12);
  EXPECT_NEAR(down->second, 2.2, 1e-12);
  // From above the ceiling looking up, or pointing away from the box: never enters.
  EXPECT_FALSE(box.RayMeets(MakeRay({2, 1.5, 3.0}, {0.1, 0, 1})));
  EXPECT_FALSE(box.RayMeets(MakeRay({-1, 1, 1}, {-1, 0, 0})));
  EXPECT_FALSE(box.RayMeets(MakeRay({-1, 1, 3}, {1, 0, 0})));
  // Through the notch of an L only: enters the two arms, the interval spans both.
  const TrackingVolume l({{0, 0}, {4, 0}, {4, 1.5}, {2, 1.5}, {2, 3}, {0, 3}}, 0.0, 2.5);
  const auto across = l.RayInterval(MakeRay({-1, 2.5, 1}, {1, 0, 0}));
  ASSERT_TRUE(across.has_value());
  EXPECT_NEAR(across->first, 1.0, 1e-12);
  EXPECT_NEAR(across->second, 3.0, 1e-12);
  EXPECT_FALSE(l.RayMeets(MakeRay({3, 2.5, 1}, {0, 1, 0})));
}

}  // namespace
}  // namespace mvtrack
