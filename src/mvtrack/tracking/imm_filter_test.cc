#include "mvtrack/tracking/imm_filter.h"

#include <gtest/gtest.h>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/rts_smoother.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

TEST(MotionModels, SiUnitsAndAnyFps) {
  TrackerOptions o;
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
  o.paper_mode = true;
  const MotionModels paper = MakeMotionModels(o, 1.0 / 30.0);
  EXPECT_EQ(paper.num_models, 1);
  EXPECT_NEAR(paper.models[0].process_noise(0, 0), 0.1, 1e-15);
}

TEST(MotionModels, WithoutTheRestModelOneConstantVelocityModelRemains) {
  TrackerOptions o;
  o.rest_model = false;
  const double dt = 0.25;
  const MotionModels one = MakeMotionModels(o, dt);
  ASSERT_EQ(one.num_models, 1);
  const MotionModels two = MakeMotionModels(TrackerOptions{}, dt);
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
  TrackerOptions o;
  o.rest_model = false;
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
    TrackerOptions o;
    o.paper_mode = paper_mode;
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

struct RunOutput {
  std::vector<FilterStep> steps;
  std::vector<Gaussian3> filtered;
  std::vector<double> move_probability;
};

// Filters a rest→move→rest trajectory seen by 4 cameras with known association.
RunOutput FilterTrajectory(const TrackerOptions& options, const std::vector<Eigen::Vector3d>& truth) {
  const std::vector<Camera> cams = test::RingCameras(4);
  const MotionModels models = MakeMotionModels(options, 1.0 / 30.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double sigma = 1.5;
  ImmState state = MakeInitialState(models, options, truth[0] + Eigen::Vector3d(0.01, -0.01, 0.01),
                                    0.03 * 0.03 * Eigen::Matrix3d::Identity());
  RunOutput out;
  for (size_t f = 0; f < truth.size(); ++f) {
    FilterStep step;
    step.frame = static_cast<int>(f);
    if (f > 0) ImmPredict(models, &state);
    for (const Camera& cam : cams) {
      const Eigen::Vector2d px = *cam.ProjectWorld(truth[f]) + sigma * Eigen::Vector2d(noise(rng), noise(rng));
      if (ImmPixelUpdate(cam, px, sigma, &state)) ++step.num_cameras;
    }
    step.filtered = PackedGaussian6::Pack(state.Combined());
    if (f > 0) {
      step.model = MostProbableModel(state);
      step.start = PackedGaussian6::Pack(state.last_start[step.model]);
    }
    out.steps.push_back(step);
    out.filtered.push_back(state.CombinedPosition());
    out.move_probability.push_back(state.probability(kMoveModel));
  }
  return out;
}

double RmsError(const std::vector<Gaussian3>& estimates, const std::vector<Eigen::Vector3d>& truth, int from, int to) {
  double sum = 0;
  for (int f = from; f < to; ++f) sum += (estimates[f].mean - truth[f]).squaredNorm();
  return std::sqrt(sum / (to - from));
}

TEST(Imm, RestMoveRestSwitchesModelsAndRtsReducesError) {
  // Rest 3 s, carried 1.2 m at 1 m/s, rest 3 s.
  const auto truth = test::RestMoveRest(Eigen::Vector3d(0.5, -1.2, 0.8), Eigen::Vector3d(1.0, -0.1, 0.8), 90, 126, 216);
  TrackerOptions options;
  RunOutput imm = FilterTrajectory(options, truth);
  EXPECT_LT(imm.move_probability[80], 0.1);
  EXPECT_GT(imm.move_probability[115], 0.9);
  EXPECT_LT(imm.move_probability[210], 0.1);

  const double rest_filtered = RmsError(imm.filtered, truth, 30, 85);
  const double move_filtered = RmsError(imm.filtered, truth, 95, 126);
  EXPECT_LT(rest_filtered, 0.004);
  EXPECT_LT(move_filtered, 0.03);

  // The paper's random walk lags far behind while carried... and is noisier at rest.
  TrackerOptions paper;
  paper.paper_mode = true;
  RunOutput rw = FilterTrajectory(paper, truth);
  EXPECT_GT(RmsError(rw.filtered, truth, 30, 85), rest_filtered);

  std::vector<Gaussian3> smoothed(imm.steps.size());
  RtsSmooth(MakeMotionModels(options, 1.0 / 30.0), imm.steps, [&](size_t k, const Gaussian6& g) {
    smoothed[k].mean = g.mean.head<3>();
    smoothed[k].cov = g.cov.topLeftCorner<3, 3>();
  });
  const double rest_smoothed = RmsError(smoothed, truth, 30, 85);
  const double move_smoothed = RmsError(smoothed, truth, 95, 126);
  EXPECT_LT(rest_smoothed, rest_filtered);
  // Far from the start of the motion the smoother gains most (the resting model's random walk
  // spreads the first millimetres of motion back over a few dozen frames).
  EXPECT_LT(RmsError(smoothed, truth, 20, 50), 0.7 * RmsError(imm.filtered, truth, 20, 50));
  EXPECT_LT(move_smoothed, move_filtered);
  // Smoothing never increases the covariance (away from the model switches, where the
  // smoother runs through the other model than the filter's mixture).
  for (int f : {40, 60, 80, 160, 180, 200})
    EXPECT_LE(smoothed[f].cov.trace(), imm.filtered[f].cov.trace() * (1 + 1e-9));
}

TEST(Imm, CombinedIsTheMixtureMoment) {
  ImmState s;
  s.models[0].mean.head<3>() = Eigen::Vector3d(0, 0, 0);
  s.models[1].mean.head<3>() = Eigen::Vector3d(1, 0, 0);
  s.models[0].cov = s.models[1].cov = 0.01 * Matrix6d::Identity();
  s.probability << 0.75, 0.25;
  const Gaussian6 g = s.Combined();
  EXPECT_NEAR(g.mean(0), 0.25, 1e-15);
  EXPECT_NEAR(g.cov(0, 0), 0.01 + 0.75 * 0.25, 1e-15);
  EXPECT_NEAR(g.cov(1, 1), 0.01, 1e-15);
  // The position part alone is the same.
  const Gaussian3 p = s.CombinedPosition();
  EXPECT_EQ(p.mean, g.mean.head<3>());
  const Eigen::Matrix3d position_cov = g.cov.topLeftCorner<3, 3>();
  EXPECT_EQ(p.cov, position_cov);
}

TEST(Imm, PackedGaussianRoundTripsExactly) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  Gaussian6 g;
  Matrix6d a;
  for (int i = 0; i < 36; ++i) a(i) = n(rng);
  g.cov = a * a.transpose();
  for (int i = 0; i < 6; ++i) g.mean(i) = n(rng);
  const Gaussian6 back = PackedGaussian6::Pack(g).Unpack();
  EXPECT_EQ(back.mean, g.mean);
  EXPECT_EQ(back.cov, g.cov);
  // The pack keeps the lower triangle: its (5, 0) entry is the last of the first column.
  EXPECT_EQ(PackedGaussian6::Pack(g).cov_lower[5], g.cov(5, 0));
  EXPECT_EQ(PackedGaussian6::Pack(g).cov_lower[20], g.cov(5, 5));
}

}  // namespace
}  // namespace mvtrack
