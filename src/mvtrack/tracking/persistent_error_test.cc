#include "mvtrack/tracking/persistent_error.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/tracking/tracker.h"

namespace mvtrack {
namespace {

constexpr double kFps = 30.0;

// The weighted least-squares point of per-camera mean pixels (what a resting track converges to).
Eigen::Vector3d LeastSquaresPoint(const std::vector<Camera>& cameras, const std::vector<Eigen::Vector2d>& mean_px,
                                  Eigen::Vector3d x) {
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (size_t c = 0; c < cameras.size(); ++c) {
      Eigen::Matrix<double, 2, 3> j;
      const Eigen::Vector2d px = *cameras[c].ProjectWorld(x, &j);
      h += j.transpose() * j;
      g += j.transpose() * (mean_px[c] - px);
    }
    x += h.ldlt().solve(g);
  }
  return x;
}

// Resting stretches whose cameras see the object with a persistent error (drawn per stretch and
// camera) under frame-to-frame noise: the estimator finds its size, its interval holds it, and
// the floor it gives a point is the covariance of the points' errors.
TEST(PersistentErrorEstimator, FindsThePersistentErrorAndItsCovarianceFitsThePointsErrors) {
  const std::vector<Camera> cameras = test::RingCameras(4);
  const double true_bias_px = 2.0;
  const double noise_px = 1.0;
  UncertaintyOptions options;
  PersistentErrorEstimator estimator(options, 4, 0, kFps);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> place(-0.4, 0.4);
  const int frames = static_cast<int>(3.0 * kFps);
  std::vector<Eigen::Vector3d> truth, estimated;
  for (int s = 0; s < 400; ++s) {
    const Eigen::Vector3d x(0.8 + place(rng), -0.8 + place(rng), 0.75 + 0.2 * place(rng));
    RestStretch stretch;
    std::vector<Eigen::Vector2d> bias(4), sum(4, Eigen::Vector2d::Zero());
    for (int c = 0; c < 4; ++c) bias[c] = true_bias_px * Eigen::Vector2d(normal(rng), normal(rng));
    for (int f = 0; f < frames; ++f)
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d px = *cameras[c].ProjectWorld(x) + bias[c] + noise_px * Eigen::Vector2d(normal(rng), normal(rng));
        estimator.Add(f, c, px, noise_px, &stretch);
        sum[c] += px / frames;
      }
    stretch.position_in_world = LeastSquaresPoint(cameras, sum, x);
    truth.push_back(x);
    estimated.push_back(stretch.position_in_world);
    estimator.EndStretch(cameras, &stretch);
    EXPECT_TRUE(stretch.cameras.empty());
  }
  const PersistentErrorEstimate e = estimator.Estimate();
  ASSERT_TRUE(e.estimated);
  EXPECT_EQ(e.num_stretches, 400);
  EXPECT_NEAR(e.bias_px, 2.0, 0.1);
  EXPECT_LT(e.bias_px_low, 2.0);
  EXPECT_GT(e.bias_px_high, 2.0);
  EXPECT_LT(e.bias_px_high - e.bias_px_low, 0.4);
  // Squared Mahalanobis errors under the floor: 3 per point on average where it is right.
  double d2 = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Matrix3d floor = estimator.FloorCovariance(cameras, e.bias_px, estimated[i], 0b1111);
    const Eigen::Vector3d err = estimated[i] - truth[i];
    d2 += err.dot(floor.ldlt().solve(err));
  }
  EXPECT_NEAR(d2 / truth.size() / 3.0, 1.0, 0.2);
}

// A walker's stretches: each camera's innovations carry the part of its persistent error the
// prediction (all cameras' errors) does not, under white noise far larger than the error: their
// scatter tells the noise, and the error is found as a resting track's is.
TEST(PersistentErrorEstimator, FindsThePersistentErrorInAWalkersInnovations) {
  const std::vector<Camera> cameras = test::RingCameras(4);
  const double true_bias_px = 6.0, noise_px = 30.0;
  PersistentErrorEstimator estimator(UncertaintyOptions{}, 4, 0, kFps);
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> place(-0.4, 0.4);
  const int frames = static_cast<int>(2.0 * kFps);
  for (int s = 0; s < 400; ++s) {
    const Eigen::Vector3d x(0.8 + place(rng), -0.8 + place(rng), 0.75);
    std::vector<Eigen::Matrix<double, 2, 3>> j(4);
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (int c = 0; c < 4; ++c) {
      cameras[c].ProjectWorld(x, &j[c]);
      h += j[c].transpose() * j[c];
    }
    std::vector<Eigen::Vector2d> bias(4);
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // where the cameras' errors put the point
    for (int c = 0; c < 4; ++c) {
      bias[c] = true_bias_px * Eigen::Vector2d(normal(rng), normal(rng));
      shift += h.inverse() * j[c].transpose() * bias[c];
    }
    RestStretch stretch;
    for (int f = 0; f < frames; ++f) {
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d innovation = bias[c] - j[c] * shift + noise_px * Eigen::Vector2d(normal(rng), normal(rng));
        estimator.AddInnovation(f, c, innovation, &stretch);
      }
      stretch.position_sum += x;
      ++stretch.positions;
    }
    EXPECT_TRUE(estimator.Full(stretch));
    estimator.EndStretch(cameras, &stretch);
  }
  const PersistentErrorEstimate e = estimator.Estimate();
  ASSERT_TRUE(e.estimated);
  EXPECT_NEAR(e.bias_px, true_bias_px, 0.1 * true_bias_px);
  EXPECT_LT(e.bias_px_low, true_bias_px);
  EXPECT_GT(e.bias_px_high, true_bias_px);
}

TEST(PersistentErrorEstimator, NeedsALongEnoughStretchSeenByTwoCameras) {
  const std::vector<Camera> cameras = test::RingCameras(3);
  PersistentErrorEstimator estimator(UncertaintyOptions{}, 3, 0, kFps);
  const Eigen::Vector3d x(0.8, -0.8, 0.75);
  RestStretch short_stretch, one_camera;
  for (int f = 0; f < 30; ++f)  // 1 s: shorter than stretch_s
    for (int c = 0; c < 3; ++c) estimator.Add(f, c, *cameras[c].ProjectWorld(x), 1.0, &short_stretch);
  for (int f = 0; f < 300; ++f) estimator.Add(f, 0, *cameras[0].ProjectWorld(x), 1.0, &one_camera);
  short_stretch.position_in_world = one_camera.position_in_world = x;
  estimator.EndStretch(cameras, &short_stretch);
  estimator.EndStretch(cameras, &one_camera);
  EXPECT_EQ(estimator.Estimate().num_stretches, 0);
  EXPECT_FALSE(estimator.Estimate().estimated);
}

TEST(PersistentErrorEstimator, AMovingCameraIsNeitherSampledNorInTheFloor) {
  const std::vector<Camera> cameras = test::RingCameras(3);
  PersistentErrorEstimator estimator(UncertaintyOptions{}, 3, CameraBit(2), kFps);
  RestStretch stretch;
  estimator.Add(0, 2, Eigen::Vector2d(100, 100), 1.0, &stretch);
  EXPECT_TRUE(stretch.cameras.empty());
  const Eigen::Vector3d x(0.8, -0.8, 0.75);
  const double bias = 1.0;
  const Eigen::Matrix3d with_moving = estimator.FloorCovariance(cameras, bias, x, 0b111);
  const Eigen::Matrix3d stationary_only = estimator.FloorCovariance(cameras, bias, x, 0b011);
  EXPECT_TRUE(with_moving.isApprox(stationary_only));
  // One camera's error moves the point across its ray only.
  const Eigen::Matrix3d one = estimator.FloorCovariance(cameras, bias, x, 0b001);
  const Eigen::Vector3d ray = (x - cameras[0].centre_in_world()).normalized();
  EXPECT_NEAR(ray.dot(one * ray), 0.0, 1e-12);
  EXPECT_GT(one.trace(), 0.0);
  EXPECT_TRUE(estimator.FloorCovariance(cameras, bias, x, 0).isZero());
}

// A tracked scene whose detections keep a persistent offset per object and camera (a
// detector's bias by view): without the floor the written covariances claim a fraction of the
// error; with it the truth falls inside the 95 % ellipsoid about as often as it says.
TEST(PersistentErrorEstimator, TheTrackersCovariancesCoverTheTruthOfRestingObjects) {
  const int frames = 600;
  const std::vector<Camera> cameras = test::RingCameras(5);
  const SceneConfig scene = test::MakeScene({{"cup", false}}, kFps);
  std::vector<Eigen::Vector3d> objects;
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 4; ++k) objects.push_back({0.4 + 0.2 * i, -1.1 + 0.2 * k, 0.8});
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<CameraDetections> dets(cameras.size());
  for (size_t c = 0; c < cameras.size(); ++c) {
    dets[c].frames.resize(frames);
    std::vector<Eigen::Vector2d> bias;
    for (size_t o = 0; o < objects.size(); ++o) bias.push_back(1.5 * Eigen::Vector2d(normal(rng), normal(rng)));
    for (int f = 0; f < frames; ++f)
      for (size_t o = 0; o < objects.size(); ++o) {
        const Eigen::Vector2d px = *cameras[c].ProjectWorld(objects[o]) + bias[o] +
                                   0.5 * Eigen::Vector2d(normal(rng), normal(rng));
        Detection d;
        d.class_id = dets[c].InternClass("cup");
        d.x_centre_px = px.x();
        d.y_centre_px = px.y();
        d.width_px = d.height_px = 30.0;
        d.confidence = 0.9;
        dets[c].frames[f].push_back(d);
      }
  }
  const auto share_inside = [&](const TrackerResult& r) {
    int inside = 0, n = 0;
    for (const Tracklet& t : r.tracklets)
      for (const TrajectoryPoint& p : t.points) {
        if (p.frame < 60) continue;
        const Eigen::Vector3d* nearest = &objects[0];
        for (const Eigen::Vector3d& o : objects)
          if ((o - p.position_in_world).norm() < (*nearest - p.position_in_world).norm()) nearest = &o;
        const Eigen::Vector3d err = p.position_in_world - *nearest;
        if (err.norm() > 0.05) continue;  // a false track (two cameras' rays of different cups)
        inside += err.dot(p.covariance_m2.ldlt().solve(err)) < 7.815;  // chi-square, 3 dof, 95 %
        ++n;
      }
    return n > 0 ? double(inside) / n : 0.0;
  };
  TrackerOptions options;
  const TrackerResult with = TrackObjects(cameras, dets, scene, options);
  options.uncertainty.persistent_error = false;
  const TrackerResult without = TrackObjects(cameras, dets, scene, options);
  EXPECT_GE(with.tracklets.size(), objects.size());
  const PersistentErrorEstimate& e = with.report.persistent_error;
  ASSERT_TRUE(e.estimated);
  EXPECT_EQ(e.num_stretches, static_cast<int>(objects.size()));
  EXPECT_NEAR(e.bias_px, 1.5, 0.3);
  EXPECT_FALSE(without.report.persistent_error.estimated);
  EXPECT_GT(share_inside(with), 0.7);  // 0.80 (0.62-0.97 over seeds 1-8)
  EXPECT_LT(share_inside(without), 0.3);
  // The positions are the same: the floor is in the covariances only.
  ASSERT_EQ(with.tracklets.size(), without.tracklets.size());
  EXPECT_EQ(with.tracklets[0].points[100].position_in_world, without.tracklets[0].points[100].position_in_world);
}

}  // namespace
}  // namespace mvtrack
