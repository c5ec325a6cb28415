#include "mvtrack/tracking/ekf_update.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/tracker_options.h"

#include "mvtrack/tracking/assignment.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

TEST(MeasurementSigma, FollowsThePaper) {
  EXPECT_NEAR(MeasurementSigmaPx(2.0, 1.0, 10.0), 2.0, 1e-12);
  EXPECT_NEAR(MeasurementSigmaPx(2.0, 0.5, 10.0), 2.0 * 57.6650390625, 1e-9);
}

TEST(LinearisePixel, JacobianMatchesNumericDifferencesWithDistortion) {
  const Camera cam = test::LookAtCamera("c", Eigen::Vector3d(3, -1, 2), Eigen::Vector3d(0.8, -0.8, 0.75));
  ASSERT_NE(cam.intrinsics().k1, 0.0);
  // Points near the centre and near the image corner, where distortion matters most.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.8, -0.8, 0.75), Eigen::Vector3d(0.9, 0.2, 1.3),
                                   Eigen::Vector3d(0.1, -1.6, 0.2)}) {
    Gaussian6 g;
    g.mean.head<3>() = p;
    PixelInnovation lin;
    ASSERT_TRUE(LinearisePixel(cam, g, &lin));
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      Eigen::Vector3d a = p, b = p;
      a(k) += h;
      b(k) -= h;
      const Eigen::Vector2d numeric = (*cam.ProjectWorld(a) - *cam.ProjectWorld(b)) / (2 * h);
      EXPECT_NEAR(lin.jacobian(0, k), numeric(0), 1e-4 * std::max(1.0, std::abs(numeric(0))));
      EXPECT_NEAR(lin.jacobian(1, k), numeric(1), 1e-4 * std::max(1.0, std::abs(numeric(1))));
    }
    // H P Hᵀ with P = identity in position.
    EXPECT_TRUE(lin.hph.isApprox(lin.jacobian * lin.jacobian.transpose(), 1e-12));
  }
}

TEST(EkfPixelUpdate, MovesTowardTheMeasurementAndShrinksCovariance) {
  const Camera cam = test::LookAtCamera("c", Eigen::Vector3d(3, -1, 2), Eigen::Vector3d(0.8, -0.8, 0.75));
  Gaussian6 g;
  g.mean.head<3>() = Eigen::Vector3d(0.8, -0.8, 0.75);
  g.cov = 0.01 * Matrix6d::Identity();
  const Eigen::Vector3d truth(0.82, -0.79, 0.76);
  const Eigen::Vector2d pixel = *cam.ProjectWorld(truth);
  const Eigen::Vector2d before = *cam.ProjectWorld(g.mean.head<3>());
  const double ll = EkfPixelUpdate(cam, pixel, 1.0, &g);
  EXPECT_TRUE(std::isfinite(ll));
  const Eigen::Vector2d after = *cam.ProjectWorld(g.mean.head<3>());
  EXPECT_LT((after - pixel).norm(), 0.1 * (before - pixel).norm());
  EXPECT_LT((g.cov.topLeftCorner<3, 3>().trace()), 0.03);
  // Symmetric and positive definite.
  EXPECT_LT((g.cov - g.cov.transpose()).norm(), 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(g.cov).eigenvalues()(0), 0.0);
  // The depth along the viewing ray stays uncertain (one camera).
  const Eigen::Vector3d view = (truth - cam.centre_in_world()).normalized();
  const Eigen::Matrix3d pos_cov = g.cov.topLeftCorner<3, 3>();
  EXPECT_GT(view.dot(pos_cov * view), 0.5 * 0.01);
}

// The textbook Joseph form, (I − KH) P (I − KH)ᵀ + K R Kᵀ, as the reference.
Gaussian6 JosephUpdate(const Camera& cam, const Eigen::Vector2d& pixel, double sigma_px, const Gaussian6& g) {
  PixelInnovation lin;
  EXPECT_TRUE(LinearisePixel(cam, g, &lin));
  Eigen::Matrix<double, 2, 6> h = Eigen::Matrix<double, 2, 6>::Zero();
  h.leftCols<3>() = lin.jacobian;
  const Eigen::Matrix2d s = h * g.cov * h.transpose() + sigma_px * sigma_px * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 6, 2> k = g.cov * h.transpose() * s.inverse();
  const Matrix6d ikh = Matrix6d::Identity() - k * h;
  Gaussian6 out;
  out.mean = g.mean + k * (pixel - lin.predicted_px);
  out.cov = ikh * g.cov * ikh.transpose() + sigma_px * sigma_px * k * k.transpose();
  return out;
}

TEST(EkfPixelUpdate, RepeatedTightUpdatesStayPositiveDefinite) {
  // A resting object seen by 5 cameras for 10 minutes at 30 fps with the tightest noise the
  // tracker uses (0.35 px, confidence 1) and the resting model's tiny process noise: the
  // covariance shrinks by orders of magnitude and must stay symmetric positive definite and
  // agree with the Joseph form.
  const std::vector<Camera> cams = test::RingCameras(5);
  const MotionModels models = MakeMotionModels(MotionOptions(), 1.0 / 30.0);
  const MotionModel& rest = models.models[kRestModel];
  const Eigen::Vector3d truth(0.8, -0.8, 0.75);
  Gaussian6 g;
  g.mean.head<3>() = truth + Eigen::Vector3d(0.02, -0.01, 0.015);
  g.cov = Matrix6d::Identity() * 0.03 * 0.03;
  double worst_relative = 0.0;
  for (int frame = 0; frame < 18000; ++frame) {
    g.mean = rest.transition * g.mean;
    g.cov = rest.transition * g.cov * rest.transition.transpose() + rest.process_noise;
    for (size_t c = 0; c < cams.size(); ++c) {
      // Pixel noise of ±0.3 px, deterministic.
      const Eigen::Vector2d pixel = *cams[c].ProjectWorld(truth) + 0.3 * Eigen::Vector2d(std::sin(frame * 1.7 + c),
                                                                                           std::cos(frame * 2.3 + c));
      const Gaussian6 reference = JosephUpdate(cams[c], pixel, 0.35, g);
      ASSERT_TRUE(std::isfinite(EkfPixelUpdate(cams[c], pixel, 0.35, &g)));
      ASSERT_EQ(g.cov, g.cov.transpose()) << "frame " << frame;
      const double scale = reference.cov.norm();
      worst_relative = std::max(worst_relative, (g.cov - reference.cov).norm() / scale);
      ASSERT_LT((g.mean - reference.mean).norm(), 1e-9) << "frame " << frame;
    }
    if (frame % 600 == 0 || frame == 17999) {
      const Eigen::LLT<Matrix6d> llt(g.cov);
      ASSERT_EQ(llt.info(), Eigen::Success) << "frame " << frame;
      ASSERT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(g.cov).eigenvalues()(0), 0.0) << "frame " << frame;
    }
  }
  EXPECT_LT(worst_relative, 1e-6);
  // Converged: millimetre-level position sigma, close to the truth.
  EXPECT_LT(std::sqrt(g.cov.topLeftCorner<3, 3>().trace()), 0.002);
  EXPECT_LT((g.mean.head<3>() - truth).norm(), 0.002);
}

TEST(EkfPixelUpdate, BehindTheCameraLeavesTheStateUntouched) {
  const Camera cam = test::LookAtCamera("c", Eigen::Vector3d(3, -1, 2), Eigen::Vector3d(0.8, -0.8, 0.75));
  Gaussian6 g;
  g.mean.head<3>() = Eigen::Vector3d(5, -1.2, 2.5);
  const Gaussian6 before = g;
  EXPECT_FALSE(std::isfinite(EkfPixelUpdate(cam, Eigen::Vector2d(640, 360), 1.0, &g)));
  EXPECT_EQ(g.mean, before.mean);
  ImmState s;
  s.models = {g, g};
  s.probability << 0.5, 0.5;
  EXPECT_FALSE(ImmPixelUpdate(cam, Eigen::Vector2d(640, 360), 1.0, &s));
}

TEST(EkfPixelUpdate, SharedLinearisationEqualsTheCamerasAtItsPointAndNearlyNearby) {
  const Camera cam = test::LookAtCamera("c", Eigen::Vector3d(3, -1, 2), Eigen::Vector3d(0.8, -0.8, 0.75));
  Gaussian6 g;
  g.mean.head<3>() = Eigen::Vector3d(0.8, -0.8, 0.75);
  g.cov = 1e-4 * Matrix6d::Identity();
  const Eigen::Vector2d pixel = *cam.ProjectWorld(Eigen::Vector3d(0.81, -0.795, 0.752));
  PixelInnovation lin;
  ASSERT_TRUE(LinearisePixel(cam, g, &lin));
  EXPECT_EQ(lin.linearised_at, g.mean.head<3>());
  Gaussian6 a = g, b = g;
  EXPECT_DOUBLE_EQ(EkfPixelUpdate(cam, pixel, 0.5, &a), EkfPixelUpdate(lin, pixel, 0.5, &b));
  EXPECT_LT((a.mean - b.mean).norm(), 1e-15);
  EXPECT_LT((a.cov - b.cov).norm(), 1e-18);
  // A model 5 mm away from the linearisation point (the IMM's models differ by about that
  // while an object starts moving): the first-order pixel is off by far less than the noise.
  Gaussian6 c = g, d = g;
  c.mean.head<3>() += Eigen::Vector3d(0.003, -0.004, 0.0);
  d.mean = c.mean;
  EkfPixelUpdate(cam, pixel, 0.5, &c);
  EkfPixelUpdate(lin, pixel, 0.5, &d);
  EXPECT_LT((c.mean.head<3>() - d.mean.head<3>()).norm(), 2e-5);
}

TEST(ImmPixelUpdate, SharedLinearisationReweightsModelsLikeTheCameraUpdate) {
  const Camera cam = test::LookAtCamera("c", Eigen::Vector3d(3, -1, 2), Eigen::Vector3d(0.8, -0.8, 0.75));
  ImmState s;
  s.models[0].mean.head<3>() = Eigen::Vector3d(0.8, -0.8, 0.75);
  s.models[1].mean.head<3>() = Eigen::Vector3d(0.8, -0.798, 0.75);
  s.models[0].cov = 1e-6 * Matrix6d::Identity();
  s.models[1].cov = 1e-4 * Matrix6d::Identity();
  s.probability << 0.9, 0.1;
  // The measurement fits the moving model (1 cm across the view): its probability must rise
  // either way.
  const Eigen::Vector2d pixel = *cam.ProjectWorld(Eigen::Vector3d(0.8, -0.79, 0.75));
  ImmState exact = s, shared = s;
  ASSERT_TRUE(ImmPixelUpdate(cam, pixel, 0.5, &exact));
  PixelInnovation lin;
  ASSERT_TRUE(LinearisePixel(cam, s.CombinedPosition(), &lin));
  ImmPixelUpdate(lin, pixel, 0.5, &shared);
  EXPECT_GT(exact.probability(1), 0.5);
  EXPECT_NEAR(shared.probability(1), exact.probability(1), 1e-3);
  EXPECT_NEAR(shared.probability.sum(), 1.0, 1e-12);
  for (int j = 0; j < 2; ++j)
    EXPECT_LT((shared.models[j].mean.head<3>() - exact.models[j].mean.head<3>()).norm(), 2e-5) << j;
}

TEST(ImmHeightUpdate, IsTheScalarKalmanUpdateOfEveryModelsHeight) {
  ImmState state;
  state.num_models = 2;
  for (int j = 0; j < 2; ++j) {
    Gaussian6& g = state.models[j];
    g.mean << 1.0, 2.0, 1.4 + 0.1 * j, 0.5, 0.0, 0.2;
    g.cov = 0.01 * Matrix6d::Identity();
    g.cov(2, 2) = 0.09;
    g.cov(0, 2) = g.cov(2, 0) = 0.02;  // x and z correlated (a camera's ray)
  }
  const ImmState before = state;
  ImmHeightUpdate(0.85, 0.1, &state);
  for (int j = 0; j < 2; ++j) {
    const Gaussian6& b = before.models[j];
    const Gaussian6& g = state.models[j];
    const double s = 0.09 + 0.01;
    const double k_z = 0.09 / s, k_x = 0.02 / s;
    EXPECT_NEAR(g.mean(2), b.mean(2) + k_z * (0.85 - b.mean(2)), 1e-12);
    EXPECT_NEAR(g.mean(0), b.mean(0) + k_x * (0.85 - b.mean(2)), 1e-12);  // along the ray
    EXPECT_DOUBLE_EQ(g.mean(1), b.mean(1));                                // uncorrelated
    EXPECT_NEAR(g.cov(2, 2), 0.09 - 0.09 * 0.09 / s, 1e-12);
    EXPECT_NEAR(g.cov(0, 0), 0.01 - 0.02 * 0.02 / s, 1e-12);
    EXPECT_TRUE(g.cov.isApprox(g.cov.transpose(), 0.0));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(g.cov).eigenvalues().minCoeff(), 0.0);
  }
  EXPECT_EQ(state.probability(0), before.probability(0));
}

TEST(PredictFloorBoxHeight, IsTheImageOfFloorToTwiceTheHeightWithItsGradient) {
  // A camera 2.2 m up looking down the room, as CMC's hang.
  const Camera cam = test::LookAtCamera("c", Eigen::Vector3d(0.2, 1.7, 2.2), Eigen::Vector3d(4.0, 1.7, 0.8));
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(3.0, 1.5, 0.8), Eigen::Vector3d(5.5, 2.4, 0.7),
                                   Eigen::Vector3d(2.0, 0.9, 0.9)}) {
    const auto box = PredictFloorBoxHeight(cam, p);
    ASSERT_TRUE(box.has_value());
    const Eigen::Vector2d top = *cam.ProjectWorld(Eigen::Vector3d(p.x(), p.y(), 2.0 * p.z()));
    const Eigen::Vector2d bottom = *cam.ProjectWorld(Eigen::Vector3d(p.x(), p.y(), 0.0));
    EXPECT_NEAR(box->log_height_px, std::log((top - bottom).norm()), 1e-12);
    // The association's prediction of an upright box twice the point's height, centred on it.
    EXPECT_NEAR(box->log_height_px, std::log(PredictedBoxHeightPx(cam, p, 2.0 * p.z(), MeasuredPoint::kCentre)), 1e-12);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      Eigen::Vector3d a = p, b = p;
      a(k) += h;
      b(k) -= h;
      const double numeric = (PredictFloorBoxHeight(cam, a)->log_height_px - PredictFloorBoxHeight(cam, b)->log_height_px) / (2 * h);
      EXPECT_NEAR(box->gradient(k), numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "k " << k;
    }
  }
  // Nearer is taller; a taller person too.
  EXPECT_GT(PredictFloorBoxHeight(cam, Eigen::Vector3d(3.0, 1.7, 0.8))->log_height_px,
            PredictFloorBoxHeight(cam, Eigen::Vector3d(4.0, 1.7, 0.8))->log_height_px + 0.2);
  EXPECT_GT(PredictFloorBoxHeight(cam, Eigen::Vector3d(3.0, 1.7, 0.85))->log_height_px,
            PredictFloorBoxHeight(cam, Eigen::Vector3d(3.0, 1.7, 0.8))->log_height_px);
  // Behind the camera: nothing.
  EXPECT_FALSE(PredictFloorBoxHeight(cam, Eigen::Vector3d(-2.0, 1.7, 0.8)).has_value());
}

TEST(ImmFloorBoxHeightUpdate, FixesTheDepthThatTheBoxCentreCannotTell) {
  const Camera cam = test::LookAtCamera("c", Eigen::Vector3d(0.2, 1.7, 2.2), Eigen::Vector3d(4.0, 1.7, 0.8));
  const Eigen::Vector3d truth(3.5, 1.8, 0.8);
  // The track sits 0.6 m further along the camera's ray through the truth's centre: its box
  // centre is right, its box too short.
  const Eigen::Vector3d ray = (truth - cam.centre_in_world()).normalized();
  ImmState state;
  state.num_models = 1;
  state.models[0].mean.head<3>() = truth + 0.6 * ray;
  state.models[0].cov = 0.01 * Matrix6d::Identity();
  state.models[0].cov.topLeftCorner<3, 3>() += 0.25 * ray * ray.transpose();  // one camera's depth
  const double box_px = std::exp(PredictFloorBoxHeight(cam, truth)->log_height_px);
  const double along_before = (state.models[0].mean.head<3>() - truth).dot(ray);
  ASSERT_TRUE(ImmFloorBoxHeightUpdate(cam, box_px, 0.05, 4.0, &state));
  const double along_after = (state.models[0].mean.head<3>() - truth).dot(ray);
  EXPECT_LT(std::abs(along_after), 0.3 * std::abs(along_before));
  const Matrix6d& cov = state.models[0].cov;
  EXPECT_LT(ray.dot(cov.topLeftCorner<3, 3>() * ray), 0.5 * 0.26);
  EXPECT_TRUE(cov.isApprox(cov.transpose(), 0.0));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(cov).eigenvalues().minCoeff(), 0.0);

  // A box half as tall (cut by someone nearer) is beyond two sigmas: not used, state untouched.
  const ImmState before = state;
  EXPECT_FALSE(ImmFloorBoxHeightUpdate(cam, 0.5 * box_px, 0.1, 4.0, &state));
  EXPECT_EQ(state.models[0].mean, before.models[0].mean);
  EXPECT_FALSE(ImmFloorBoxHeightUpdate(cam, 0.0, 0.1, 4.0, &state));
}

}  // namespace
}  // namespace mvtrack
