#include "mvtrack/tracking/imm_filter.h"

#include <gtest/gtest.h>

#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/tracker_options.h"

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/rts_smoother.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"

namespace mvtrack {
namespace {

struct RunOutput {
  std::vector<FilterStep> steps;
  std::vector<Gaussian3> filtered;
  std::vector<double> move_probability;
};

// Filters a rest→move→rest trajectory seen by 4 cameras with known association.
RunOutput FilterTrajectory(const TrackerOptions& options, const std::vector<Eigen::Vector3d>& truth) {
  const std::vector<Camera> cams = test::RingCameras(4);
  const MotionModels models = MakeMotionModels(options.motion, 1.0 / 30.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double sigma = 1.5;
  ImmState state = MakeInitialState(models, options.motion, truth[0] + Eigen::Vector3d(0.01, -0.01, 0.01),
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
  paper.motion.model = MotionKind::kRandomWalk;
  RunOutput rw = FilterTrajectory(paper, truth);
  EXPECT_GT(RmsError(rw.filtered, truth, 30, 85), rest_filtered);

  std::vector<Gaussian3> smoothed(imm.steps.size());
  RtsSmooth(MakeMotionModels(options.motion, 1.0 / 30.0), imm.steps, [&](size_t k, const Gaussian6& g) {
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
