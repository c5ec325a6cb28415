// The simulated-rig accuracy against the Cramér–Rao bound. For each seed the information
// matrix of the joint problem is evaluated at the truth (noise-free pixels, the solver's own
// offset prior, 1 px click noise): its inverse is the covariance an efficient estimator
// reaches. Sampling camera errors from those covariances gives the median centre and angle
// error the information in 4–9 clicked points allows; the achieved medians are compared with it.

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/calibration/joint_solver.h"
#include "mvtrack/calibration/observations.h"
#include "mvtrack/calibration/simulated_rig_test_util.h"
#include "mvtrack/camera/camera.h"
#include "mvtrack/io/annotations.h"

namespace mvtrack {
namespace {

using test::SimulatedRig;
using test::SimulateRig;

constexpr double kNoisePx = 1.0;
constexpr int kSeeds = 100;
constexpr int kSamplesPerCamera = 400;

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The rig's annotations with every annotated pixel replaced by its exact projection.
ImageAnnotations NoiseFree(const SceneConfig& scene, const SimulatedRig& rig) {
  ImageAnnotations exact = rig.annotations;
  for (size_t i = 0; i < scene.cameras.size(); ++i) {
    const Camera camera(scene.cameras[i].name, scene.cameras[i].intrinsics, rig.world_from_cam[i]);
    for (PointAnnotation& a : exact.cameras[i].points) {
      if (!a.pixel) continue;
      const LandmarkGroup* g = scene.FindLandmarkGroup(a.group);
      const size_t gi = static_cast<size_t>(g - scene.landmarks.data());
      Eigen::Vector3d x = g->Find(a.point)->position_in_world;
      x.head<2>() += rig.offsets_m[gi];
      a.pixel = camera.ProjectWorld(x);
    }
  }
  return exact;
}

// Cameras solved in `result` with their observations (noise-free or as clicked) and true poses.
void SolvedCameras(const SceneConfig& scene, const ImageAnnotations& annotations, const CalibrationResult& result,
                   const SimulatedRig& rig, std::vector<CameraObservations>* cameras, std::vector<Rigid3d>* truth,
                   std::vector<int>* index) {
  std::vector<std::string> warnings;
  for (CameraObservations& obs : CollectObservations(scene, annotations, &warnings)) {
    if (!result.cameras[obs.camera_index].solved) continue;
    truth->push_back(rig.world_from_cam[obs.camera_index]);
    index->push_back(obs.camera_index);
    cameras->push_back(std::move(obs));
  }
}

struct BoundSamples {
  std::vector<double> centre_m, angle_deg;
  std::vector<double> centre_mahalanobis2;  // achieved centre error against its Σ (χ²₃ if efficient)
};

// Norms of samples of N(0, Σ) for every solved camera of one seed, at the truth.
void SampleBound(const SceneConfig& scene, const SimulatedRig& rig, const CalibrationResult& solved,
                 const CalibrationOptions& options, std::mt19937* rng, BoundSamples* out) {
  std::vector<CameraObservations> cameras;
  std::vector<Rigid3d> truth;
  std::vector<int> index;
  SolvedCameras(scene, NoiseFree(scene, rig), solved, rig, &cameras, &truth, &index);
  const JointSolution at_truth = SolveJoint(scene, cameras, truth, rig.offsets_m, options, true);
  ASSERT_TRUE(at_truth.usable);
  std::normal_distribution<double> normal;
  for (size_t i = 0; i < cameras.size(); ++i) {
    ASSERT_TRUE(at_truth.centre_covariance_m2[i] && at_truth.rotation_covariance_rad2[i]);
    const Eigen::Matrix3d lc = at_truth.centre_covariance_m2[i]->llt().matrixL();
    const Eigen::Matrix3d lr = at_truth.rotation_covariance_rad2[i]->llt().matrixL();
    const CameraCalibration& c = solved.cameras[index[i]];
    const Eigen::Vector3d dc = c.world_from_cam.translation - truth[i].translation;
    out->centre_mahalanobis2.push_back(dc.dot(at_truth.centre_covariance_m2[i]->ldlt().solve(dc)));
    for (int s = 0; s < kSamplesPerCamera; ++s) {
      const Eigen::Vector3d zc(normal(*rng), normal(*rng), normal(*rng));
      const Eigen::Vector3d zr(normal(*rng), normal(*rng), normal(*rng));
      out->centre_m.push_back((lc * zc).norm());
      out->angle_deg.push_back((lr * zr).norm() * 180.0 / M_PI);
    }
  }
}

struct SeedsSummary {
  std::vector<double> centre_m, angle_deg;  // achieved, per solved camera
  BoundSamples bound;                       // the solver's offset prior
  BoundSamples bound_known_offsets;         // landmark-group offsets known exactly
  int lower_minimum_from_truth = 0;         // seeds where a start at the truth found a lower cost
};

SeedsSummary RunSeeds(const CalibrationOptions& options) {
  const SceneConfig scene = BuiltinTsdConfig().scene;
  SceneConfig known_offsets = scene;
  for (LandmarkGroup& g : known_offsets.landmarks) g.offset_prior_sigma_m = 1e-6;
  CalibrationOptions bound_options = options;
  bound_options.annotation_sigma_px = kNoisePx;  // the covariance of the true noise
  bound_options.robust_loss = "none";
  std::mt19937 rng(7);
  SeedsSummary a;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const SimulatedRig rig = SimulateRig(scene, seed, kNoisePx, /*max_dropped=*/2);
    const CalibrationResult result = CalibrateTrial(scene, rig.annotations, options);
    for (size_t i = 0; i < scene.cameras.size(); ++i) {
      const CameraCalibration& c = result.cameras[i];
      if (!c.solved) continue;
      a.centre_m.push_back((c.world_from_cam.translation - rig.world_from_cam[i].translation).norm());
      a.angle_deg.push_back(c.world_from_cam.rotation.angularDistance(rig.world_from_cam[i].rotation) * 180 / M_PI);
    }
    SampleBound(scene, rig, result, bound_options, &rng, &a.bound);
    SampleBound(known_offsets, rig, result, bound_options, &rng, &a.bound_known_offsets);
    // A local minimum shows as a lower cost reachable from the truth than from the PnP starts.
    std::vector<CameraObservations> cameras;
    std::vector<Rigid3d> truth;
    std::vector<int> index;
    SolvedCameras(scene, rig.annotations, result, rig, &cameras, &truth, &index);
    const JointSolution from_truth = SolveJoint(scene, cameras, truth, rig.offsets_m, options, false);
    a.lower_minimum_from_truth += from_truth.usable && from_truth.final_cost < result.final_cost * (1.0 - 1e-6);
  }
  return a;
}

// Measured (seeds 0–99): achieved 1.78 cm / 0.291°, bound 1.92 cm / 0.298° (ratios 0.93, 0.98;
// seeds 100–499 give ratios 0.97–1.05); with the offsets known the bound is still 1.57 cm /
// 0.267°. The 1 cm / 0.2° needs about 0.5 px clicks (the bound scales with the noise).
TEST(CalibrateBound, SimulatedRigsReachTheCramerRaoBound) {
  CalibrationOptions options;
  options.compare_starts = false;
  options.compute_covariance = false;
  const SeedsSummary a = RunSeeds(options);
  const double centre = Median(a.centre_m), angle = Median(a.angle_deg);
  const double centre_bound = Median(a.bound.centre_m), angle_bound = Median(a.bound.angle_deg);
  std::printf("median centre error %.4f m (bound %.4f m, ratio %.3f; offsets known: %.4f m); median angle error "
              "%.4f deg (bound %.4f deg, ratio %.3f; offsets known: %.4f deg)\n",
              centre, centre_bound, centre / centre_bound, Median(a.bound_known_offsets.centre_m), angle, angle_bound,
              angle / angle_bound, Median(a.bound_known_offsets.angle_deg));
  std::vector<double> m2 = a.bound.centre_mahalanobis2;
  std::sort(m2.begin(), m2.end());
  std::printf("normalised centre error (chi2_3: median 2.37, 99%% 11.3): median %.2f, 99%% %.2f, max %.2f over "
              "%zu cameras\n",
              m2[m2.size() / 2], m2[m2.size() * 99 / 100], m2.back(), m2.size());
  RecordProperty("median_centre_error_m", std::to_string(centre));
  RecordProperty("median_centre_bound_m", std::to_string(centre_bound));
  RecordProperty("median_angle_error_deg", std::to_string(angle));
  RecordProperty("median_angle_bound_deg", std::to_string(angle_bound));
  // On the bound: an estimator that loses information (wrong start, robust loss on Gaussian
  // noise, a prior too strong) lands above it; far below means the bound is computed wrongly.
  EXPECT_LE(centre, 1.10 * centre_bound);
  EXPECT_GE(centre, 0.85 * centre_bound);
  EXPECT_LE(angle, 1.10 * angle_bound);
  EXPECT_GE(angle, 0.85 * angle_bound);
  EXPECT_NEAR(m2[m2.size() / 2], 2.37, 0.6);
  EXPECT_EQ(a.lower_minimum_from_truth, 0);
  // What the information supports in absolute terms (the bound's medians, +15 %).
  EXPECT_LT(centre, 0.022);
  EXPECT_LT(angle, 0.35);
}

}  // namespace
}  // namespace mvtrack
