#include "mvtrack/simulation/pov_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvtrack/camera/camera.h"
#include "mvtrack/camera/pose_series.h"
#include "mvtrack/simulation/random.h"
#include "mvtrack/simulation/simulated_clicks.h"
#include "mvtrack/simulation/simulation_options.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

Eigen::Vector3d RandomUnit(Rng& rng) {
  Eigen::Vector3d v(rng.Normal(), rng.Normal(), rng.Normal());
  return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitX();
}

// A smooth random signal in [-1, 1]: three sinusoids of random phase, 0.05-0.4 Hz.
struct Sway {
  double freq[3], phase[3];
  explicit Sway(Rng& rng) {
    for (int i = 0; i < 3; ++i) {
      freq[i] = rng.Uniform(0.05, 0.4);
      phase[i] = rng.Uniform(0.0, 2.0 * M_PI);
    }
  }
  double At(double t) const {
    double s = 0.0;
    for (int i = 0; i < 3; ++i) s += std::sin(2.0 * M_PI * freq[i] * t + phase[i]);
    return s / 3.0;
  }
};

// world_from_body of a head at `eye` looking along yaw / pitch (pitch < 0: down), rolled.
Rigid3d HeadPose(const Eigen::Vector3d& eye, double yaw, double pitch, double roll) {
  const Eigen::Vector3d forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  const Eigen::Vector3d left_level(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d up_level = forward.cross(left_level);
  Eigen::Matrix3d r;
  r.col(0) = left_level;  // body +x: left
  r.col(1) = up_level;    // body +y: up
  r.col(2) = forward;     // body +z: forward
  return Rigid3d(Eigen::Quaterniond(r) * Eigen::Quaterniond(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ())), eye);
}

}  // namespace

void PovSimulationOptions::Check() const {
  MVTRACK_CHECK_OPTION(eye_below_top_m >= 0.0, "simulation.pov.eye_below_top_m must be >= 0");
  MVTRACK_CHECK_OPTION(head_lag_s > 0.0, "simulation.pov.head_lag_s must be > 0");
  MVTRACK_CHECK_OPTION(gaze_pitch_share >= 0.0 && gaze_pitch_share <= 1.0, "simulation.pov.gaze_pitch_share must be in [0, 1]");
  for (double x : {sway_deg, bob_m, mount_error_m, mount_error_deg, drift_m, drift_deg, mocap_position_noise_m,
                   mocap_rotation_noise_deg})
    MVTRACK_CHECK_OPTION(x >= 0.0 && std::isfinite(x), "simulation.pov: amplitudes, errors and noise must be >= 0");
  MVTRACK_CHECK_OPTION(dropout_share >= 0.0 && dropout_share < 1.0, "simulation.pov.dropout_share must be in [0, 1)");
  MVTRACK_CHECK_OPTION(mean_dropout_s > 0.0, "simulation.pov.mean_dropout_s must be > 0");
  MVTRACK_CHECK_OPTION(clicked_frames >= 0, "simulation.pov.clicked_frames must be >= 0");
}

CameraAnnotations SimulatePovClicks(const CameraConfig& camera, const PovTruth& truth, const SimulatedScene& scene,
                                    const SimulationOptions& options, double fps) {
  CameraAnnotations out;
  out.camera = camera.name;
  const int num_frames = static_cast<int>(truth.world_from_cam.size());
  const int wanted = options.pov.clicked_frames;
  if (wanted <= 0 || num_frames == 0) return out;
  Rng rng(static_cast<uint64_t>(options.seed), "annotations/" + camera.name);
  Camera view(camera.name, camera.intrinsics, truth.world_from_cam.front());
  const auto shown = [&](int frame) {
    view.SetPose(truth.world_from_cam[static_cast<size_t>(frame)]);
    int n = 0;
    for (const LandmarkGroup& group : scene.landmarks_in_world)
      for (const LandmarkPoint& point : group.points) {
        const auto pixel = view.ProjectWorld(point.position_in_world);
        n += pixel && view.InImage(*pixel);
      }
    return n;
  };
  const int window = static_cast<int>(std::lround(2.0 * fps));
  int previous = -1;
  for (int k = 1; k <= wanted; ++k) {
    const int centre = static_cast<int>(static_cast<int64_t>(num_frames) * k / (wanted + 1));
    int best = -1, best_count = 3;
    for (int f = std::max(previous + 1, centre - window); f <= std::min(num_frames - 1, centre + window); f += 5) {
      const int n = shown(f);
      if (n > best_count || (n == best_count && best >= 0 && std::abs(f - centre) < std::abs(best - centre)))
        best = f, best_count = n;
    }
    if (best < 0) continue;
    previous = best;
    view.SetPose(truth.world_from_cam[static_cast<size_t>(best)]);
    AppendSimulatedClicks(view, scene.landmarks_in_world, options.annotation_click_noise_px, best, &rng, &out);
  }
  return out;
}

PovTruth SimulatePovPath(const CameraConfig& camera, const SimulatedScene& scene, const MotionPlan& motion,
                         const SimulationOptions& options) {
  MVTRACK_CHECK(camera.moving.has_value());
  const PovSimulationOptions& pov = options.pov;
  pov.Check();
  const auto seed = static_cast<uint64_t>(options.seed);
  Rng rng(seed, "pov/" + camera.name + "/head");
  const Sway yaw_sway(rng), pitch_sway(rng), roll_sway(rng);
  PovTruth truth;
  truth.camera = camera.name;
  truth.body = camera.moving->body;
  const int n = motion.num_frames;
  const double dt = 1.0 / motion.fps;
  // Where the hands work at time t: the object of the carry under way, else of the next one
  // (fetched from the counter), after the last the table's centre.
  const Eigen::Vector3d table_centre(scene.end_surface.Centre().x(), scene.end_surface.Centre().y(), scene.end_surface.z_m);
  auto target = [&](int f) -> Eigen::Vector3d {
    const double t = f * dt;
    for (const Carry& c : motion.carries)
      if (c.leads && t <= c.end_s() + 0.5) return motion.ObjectPosition(f, c.object_index);
    return table_centre;
  };
  const double top = options.person_height_m - pov.eye_below_top_m;
  double yaw = 0.0, pitch = 0.0;
  const double blend = 1.0 - std::exp(-dt / pov.head_lag_s);
  for (int f = 0; f < n; ++f) {
    const Eigen::Vector2d axis = motion.person_xy[static_cast<size_t>(f)];
    const Eigen::Vector2d prev = motion.person_xy[static_cast<size_t>(std::max(0, f - 1))];
    const double walk_speed = (axis - prev).norm() / dt;
    const double t = f * dt;
    const Eigen::Vector3d eye(axis.x(), axis.y(),
                              top + pov.bob_m * std::min(1.0, walk_speed) * std::sin(2.0 * M_PI * 1.8 * t));
    const Eigen::Vector3d to = target(f) - eye;
    const double want_yaw = std::atan2(to.y(), to.x());
    const double want_pitch = pov.gaze_pitch_share * std::atan2(to.z(), to.head<2>().norm());
    if (f == 0) {
      yaw = want_yaw;
      pitch = want_pitch;
    } else {
      yaw += blend * std::remainder(want_yaw - yaw, 2.0 * M_PI);
      pitch += blend * (want_pitch - pitch);
    }
    const double s = pov.sway_deg * kRadPerDeg;
    truth.world_from_body.push_back(HeadPose(eye, yaw + s * yaw_sway.At(t), pitch + s * pitch_sway.At(t),
                                             0.5 * s * roll_sway.At(t)));
  }
  // The true mount: the nominal one off by the configured error, drifting steadily with a
  // slow wobble (the fabric slides, then settles a little).
  Rng mount_rng(seed, "pov/" + camera.name + "/mount");
  const Rigid3d nominal = camera.moving->NominalBodyFromCam();
  const Eigen::Vector3d error_t = pov.mount_error_m * RandomUnit(mount_rng);
  const Eigen::Vector3d error_axis = RandomUnit(mount_rng);
  const Eigen::Vector3d drift_dir = RandomUnit(mount_rng);
  const Eigen::Vector3d drift_axis = RandomUnit(mount_rng);
  const Rigid3d start(Eigen::Quaterniond(Eigen::AngleAxisd(pov.mount_error_deg * kRadPerDeg, error_axis)) * nominal.rotation,
                      nominal.translation + error_t);
  const double duration = std::max(dt, (n - 1) * dt);
  truth.mount.camera = camera.name;
  truth.mount.body = camera.moving->body;
  truth.mount.time_offset_s = options.reference.time_offset_s;
  truth.mount.source = "simulated truth";
  for (int k = 0; k <= static_cast<int>(std::ceil(duration)); ++k) {
    const double t = std::min(static_cast<double>(k), duration);
    const double u = t / duration;
    const double share = u + 0.05 * std::sin(2.0 * M_PI * u);
    const Rigid3d drift(Eigen::Quaterniond(Eigen::AngleAxisd(share * pov.drift_deg * kRadPerDeg, drift_axis)),
                        share * pov.drift_m * drift_dir);
    MountKnot knot;
    knot.t_s = t;
    knot.body_from_cam = Rigid3d(start.rotation * drift.rotation, start.translation + drift.translation);
    if (!truth.mount.knots.empty() && !(t > truth.mount.knots.back().t_s)) break;
    truth.mount.knots.push_back(knot);
  }
  for (int f = 0; f < n; ++f)
    truth.world_from_cam.push_back(truth.world_from_body[static_cast<size_t>(f)] * truth.mount.BodyFromCamAt(f * dt));
  return truth;
}

ReferenceBody SimulateHeadBody(const PovTruth& truth, double fps, const SimulationOptions& options) {
  const PovSimulationOptions& pov = options.pov;
  const MocapReferenceOptions& ref = options.reference;
  const int n = static_cast<int>(truth.world_from_body.size());
  MVTRACK_CHECK(n >= 2 && fps > 0.0);
  std::vector<double> t_frames;
  std::vector<std::optional<Rigid3d>> poses;
  for (int f = 0; f < n; ++f) {
    t_frames.push_back(f / fps);
    poses.emplace_back(truth.world_from_body[static_cast<size_t>(f)]);
  }
  // The true head moves straight between its per-frame poses: sampled exactly there.
  const PoseSeries path(t_frames, poses, std::numeric_limits<double>::max(), PoseSeries::Interpolation::kLinear);
  Rng rng(static_cast<uint64_t>(options.seed), "pov/" + truth.camera + "/mocap");
  ReferenceBody body;
  body.name = truth.body;
  body.type = "Rigid Body";
  body.id = "100";
  const double t_last = (n - 1) / fps;
  const int last = static_cast<int>(std::floor((t_last + ref.time_offset_s) * ref.rate_hz));
  const double p_leave = std::min(1.0, 1.0 / (pov.mean_dropout_s * ref.rate_hz));
  const double p_enter = pov.dropout_share <= 0.0 ? 0.0 : std::min(1.0, pov.dropout_share * p_leave / (1.0 - pov.dropout_share));
  bool lost = false;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int s = 0; s <= last; ++s) {
    const double t_ref = s / ref.rate_hz;
    const auto pose = path.At(std::clamp(t_ref - ref.time_offset_s, 0.0, t_last));
    MVTRACK_CHECK(pose.has_value());
    lost = lost ? !rng.Bernoulli(p_leave) : rng.Bernoulli(p_enter);
    const Eigen::Vector3d dp(rng.Normal(pov.mocap_position_noise_m), rng.Normal(pov.mocap_position_noise_m),
                             rng.Normal(pov.mocap_position_noise_m));
    const Eigen::Vector3d dr(rng.Normal(pov.mocap_rotation_noise_deg), rng.Normal(pov.mocap_rotation_noise_deg),
                             rng.Normal(pov.mocap_rotation_noise_deg));
    body.t_s.push_back(t_ref);
    if (lost) {
      body.position_in_world.push_back(Eigen::Vector3d::Constant(nan));
      body.rotation_world_from_body.push_back(Eigen::Quaterniond(nan, nan, nan, nan));
      continue;
    }
    body.position_in_world.push_back(pose->translation + dp);
    const Eigen::Vector3d rv = dr * kRadPerDeg;
    const Eigen::Quaterniond jitter = rv.norm() > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(rv.norm(), rv.normalized()))
                                                      : Eigen::Quaterniond::Identity();
    body.rotation_world_from_body.push_back(pose->rotation * jitter);
  }
  return body;
}

}  // namespace mvtrack
