#include "mvtrack/tracking/motion_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

TEST(MotionModels, SiUnitsAndAnyFps) {
  MotionOptions o;
  const MotionModels m30 = MakeMotionModels(o, 1.0 / 30.0);
  const MotionModels m60 = MakeMotionModels(o, 1.0 / 60.0);
  // Constant velocity: x += v dt.
  EXPECT_NEAR(m30.models[kMoveModel].transition(0, 3), 1.0 / 30.0, 1e-15);
  // The velocity variance grows by q² dt, so two 60 fps steps equal one 30 fps step.
  EXPECT_NEAR(2 * m60.models[kMoveModel].process_noise(3, 3), m30.models[kMoveModel].process_noise(3, 3), 1e-12);
  EXPECT_NEAR(2 * m60.models[kRestModel].process_noise(0, 0), m30.models[kRestModel].process_noise(0, 0), 1e-15);
  // Staying in a model over one 30 fps frame = staying over two 60 fps frames.
  EXPECT_NEAR(std::pow(m60.switch_probability(0, 0), 2), m30.switch_probability(0, 0), 1e-12);
  EXPECT_NEAR(m30.switch_probability.row(0).sum(), 1.0, 1e-15);
  o.model = MotionKind::kRandomWalk;
  const MotionModels paper = MakeMotionModels(o, 1.0 / 30.0);
  EXPECT_EQ(paper.num_models, 1);
  EXPECT_NEAR(paper.models[0].process_noise(0, 0), 0.1, 1e-15);
}

TEST(MotionModels, WithoutTheRestModelOneConstantVelocityModelRemains) {
  MotionOptions o;
  o.model = MotionKind::kConstantVelocity;
  const double dt = 0.25;
  const MotionModels one = MakeMotionModels(o, dt);
  ASSERT_EQ(one.num_models, 1);
  const MotionModels two = MakeMotionModels(MotionOptions{}, dt);
  EXPECT_TRUE(one.models[0].transition.isApprox(two.models[kMoveModel].transition));
  EXPECT_TRUE(one.models[0].process_noise.isApprox(two.models[kMoveModel].process_noise));
  // A track moving at 1 m/s along x is predicted 0.25 m on, its velocity kept.
  const ImmState start = MakeInitialState(one, o, Eigen::Vector3d(1.0, 2.0, 0.8), 0.01 * Eigen::Matrix3d::Identity());
  ImmState s = start;
  s.models[0].mean.tail<3>() << 1.0, 0.0, 0.0;
  ImmPredict(one, &s);
  EXPECT_NEAR(s.models[0].mean(0), 1.25, 1e-12);
  EXPECT_NEAR(s.models[0].mean(3), 1.0, 1e-12);
  EXPECT_EQ(MostProbableModel(s), 0);
  EXPECT_TRUE(s.Combined().mean.isApprox(s.models[0].mean));
}

TEST(MotionModels, VerticalAccelerationNoiseIsItsOwnWhenSet) {
  MotionOptions o;
  o.model = MotionKind::kConstantVelocity;
  const MotionModels same = MakeMotionModels(o, 0.25);
  o.move_vertical_acceleration_noise_m_per_s2 = 0.1 * o.move_acceleration_noise_m_per_s2;
  const MotionModels own = MakeMotionModels(o, 0.25);
  const Matrix6d& q_same = same.models[0].process_noise;
  const Matrix6d& q_own = own.models[0].process_noise;
  for (int k : {0, 1, 3, 4}) EXPECT_EQ(q_own(k, k), q_same(k, k));
  // z and vz: a hundredth of the variance, the position-velocity covariance too.
  EXPECT_NEAR(q_own(2, 2), 0.01 * q_same(2, 2), 1e-15);
  EXPECT_NEAR(q_own(5, 5), 0.01 * q_same(5, 5), 1e-15);
  EXPECT_NEAR(q_own(2, 5), 0.01 * q_same(2, 5), 1e-15);
  EXPECT_EQ(q_own(0, 3), q_same(0, 3));
  EXPECT_EQ(q_own(0, 2), 0.0);
}

TEST(MotionModels, BlockPredictEqualsTheMatrixProducts) {
  // A full, asymmetric-looking (but symmetric) covariance and a non-zero velocity.
  Gaussian6 g;
  g.mean << 0.8, -0.8, 0.75, 0.3, -0.2, 0.1;
  Matrix6d a;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a(i, j) = std::sin(1.0 + 7 * i + 3 * j);
  g.cov = a * a.transpose() + 0.1 * Matrix6d::Identity();
  for (const bool paper_mode : {false, true}) {
    MotionOptions o;
    if (paper_mode) o.model = MotionKind::kRandomWalk;
    const MotionModels m = MakeMotionModels(o, 1.0 / 25.0);
    for (int j = 0; j < m.num_models; ++j) {
      const MotionModel& model = m.models[j];
      Gaussian6 out;
      model.Predict(g, &out);
      EXPECT_TRUE(out.mean.isApprox(model.transition * g.mean, 1e-14)) << j;
      const Matrix6d expected = model.transition * g.cov * model.transition.transpose() + model.process_noise;
      EXPECT_LT((out.cov - expected).norm(), 1e-14 * expected.norm()) << j;
      EXPECT_LT((model.Transition(g.cov) - model.transition * g.cov).norm(), 1e-14 * g.cov.norm()) << j;
    }
  }
}

TEST(MotionOptions, OutOfRangeValuesAreRefusedNamingTheKey) {
  const auto message = [](auto change) {
    MotionOptions o;
    change(o);
    try {
      o.Check();
    } catch (const OptionError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([](MotionOptions& o) { o.move_acceleration_noise_m_per_s2 = 0.0; })
                .find("tracking.motion.move_acceleration_noise_m_per_s2"),
            std::string::npos);
  EXPECT_NE(message([](MotionOptions& o) { o.initial_move_probability = 1.0; }).find("initial_move_probability"),
            std::string::npos);
  EXPECT_NE(message([](MotionOptions& o) { o.random_walk_variance_m2_per_s = -1.0; }).find("random_walk"),
            std::string::npos);
  EXPECT_EQ(message([](MotionOptions&) {}), "");
}

}  // namespace
}  // namespace mvtrack
