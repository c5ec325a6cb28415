// The associator: which of a frame's detections update which tracks, in its three modes
// (per_camera, multi_view, nearest_ray), on a tiny synthetic scene whose TrackUpdater records
// every update it is asked for; and, for the beam search, the frame's association choices.

#include "mvtrack/tracking/associator.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr int kCup = 0, kPlate = 1;

std::vector<ClassConfig> Classes() {
  return {{"cup", false, Eigen::Vector3d(0.08, 0.08, 0.1)}, {"plate", false, Eigen::Vector3d(0.25, 0.25, 0.02)}};
}

Track MakeTrack(int id, int class_index, const Eigen::Vector3d& p, double sigma_m) {
  const MotionOptions motion;
  Track t;
  t.id = id;
  t.class_index = class_index;
  t.state = MakeInitialState(MakeMotionModels(motion, 1.0 / 30.0), motion, p, sigma_m * sigma_m * Eigen::Matrix3d::Identity());
  return t;
}

// One TrackUpdater::Update call, as the associator made it.
struct Call {
  int camera = -1;        // the index of the Camera it was given, in the context's cameras
  int obs_camera = -1;    // the observation's
  Eigen::Vector2d pixel;  // the observation's
  bool whole_box = false;
  int track_id = -1;
  Eigen::Vector3d linearised_at;   // where the linearisation it was given was made
  Eigen::Vector3d track_position;  // the track's position when it was called
};

// Records each update; with `apply`, also updates the track by the pixel (as the tracker does),
// and marks the camera in the track's cameras_this_frame either way (as the tracker does).
class RecordingUpdater : public TrackUpdater {
 public:
  RecordingUpdater(const std::vector<Camera>& cameras, bool apply) : cameras_(cameras), apply_(apply) {}
  void Update(const Camera& camera, const PixelInnovation& linearised, const PixelObservation& o, bool whole_box,
              Track* track) override {
    Call c;
    c.camera = static_cast<int>(&camera - cameras_.data());
    c.obs_camera = o.camera;
    c.pixel = o.pixel;
    c.whole_box = whole_box;
    c.track_id = track->id;
    c.linearised_at = linearised.linearised_at;
    c.track_position = track->state.CombinedPosition().mean;
    calls.push_back(c);
    if (apply_) ImmPixelUpdate(linearised, o.pixel, o.sigma_px, &track->state);
    track->cameras_this_frame |= CameraBit(o.camera);
  }
  std::vector<Call> calls;

 private:
  const std::vector<Camera>& cameras_;
  bool apply_;
};

// Three cameras; two cups 40 cm apart and a plate; each camera sees both cups, the plate's
// detection lies on cup A in camera 0. Observations sorted by (camera, class), cup B's box
// first in every camera.
struct Scene {
  std::vector<Camera> cameras = test::RingCameras(3);
  MeasurementModel measurement{MeasurementOptions(), Classes()};
  InitiationOptions initiation;
  TrackingVolume volume;
  Eigen::Vector3d a{0.6, -0.8, 0.8}, b{1.0, -0.8, 0.8};
  std::vector<Track> tracks;
  std::vector<PixelObservation> obs;
  Scene() {
    tracks.push_back(MakeTrack(10, kCup, a + Eigen::Vector3d(0.004, 0.0, 0.0), 0.01));
    tracks.push_back(MakeTrack(11, kCup, b + Eigen::Vector3d(0.0, 0.004, 0.0), 0.01));
    for (int c = 0; c < 3; ++c) {
      obs.push_back({c, kCup, *cameras[c].ProjectWorld(b), 1.0});
      obs.push_back({c, kCup, *cameras[c].ProjectWorld(a), 1.0});
      if (c == 0) obs.push_back({c, kPlate, *cameras[c].ProjectWorld(a), 1.0});
    }
  }
  AssociationContext Context() const { return {cameras, measurement, initiation, volume}; }
  // The observation index of cup `p`'s box in camera c.
  int Index(int c, const Eigen::Vector3d& p) const {
    for (size_t o = 0; o < obs.size(); ++o)
      if (obs[o].camera == c && obs[o].class_index == kCup && (obs[o].pixel - *cameras[c].ProjectWorld(p)).norm() < 1e-9)
        return static_cast<int>(o);
    return -1;
  }
};

AssociationOptions Mode(AssociationMode mode) {
  AssociationOptions o;
  o.mode = mode;
  return o;
}

// per_camera: camera by camera, each camera's boxes of a class to that class's tracks by the
// gated assignment (not by their order), each match updating its track at once: the next
// camera linearises the updated track.
TEST(Associator, PerCameraMatchesEachCameraInTurnAndUpdatesAtOnce) {
  Scene s;
  const std::vector<Track> initial = s.tracks;
  Associator associator(Mode(AssociationMode::kPerCamera));
  RecordingUpdater updater(s.cameras, true);
  std::vector<char> used(s.obs.size(), 0);
  FrameChoices choices;
  associator.Associate(s.Context(), s.obs, &s.tracks, &updater, &used, &choices);
  ASSERT_EQ(updater.calls.size(), 6u);
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 2; ++k) {
      const Call& call = updater.calls[2 * c + k];
      SCOPED_TRACE(testing::Message() << "camera " << c << " track " << k);
      EXPECT_EQ(call.camera, c);
      EXPECT_EQ(call.obs_camera, c);
      EXPECT_EQ(call.track_id, k == 0 ? 10 : 11);  // members in birth order
      EXPECT_EQ(call.pixel, s.obs[s.Index(c, k == 0 ? s.a : s.b)].pixel);
      EXPECT_TRUE(call.whole_box);
      // Linearised where the track was when it was updated: after the previous cameras' updates.
      EXPECT_LT((call.linearised_at - call.track_position).norm(), 1e-12);
      if (c == 0) {
        EXPECT_LT((call.linearised_at - initial[k].state.CombinedPosition().mean).norm(), 1e-12);
      }
    }
  }
  // Camera 1 saw the tracks camera 0 had moved towards their boxes.
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d truth = k == 0 ? s.a : s.b;
    const Eigen::Vector3d at_camera_1 = updater.calls[2 + k].linearised_at;
    EXPECT_GT((at_camera_1 - initial[k].state.CombinedPosition().mean).norm(), 1e-4);
    EXPECT_LT((at_camera_1 - truth).norm(), (initial[k].state.CombinedPosition().mean - truth).norm());
  }
  // Every cup box used, the plate's (no plate track) not.
  for (size_t o = 0; o < s.obs.size(); ++o) EXPECT_EQ(used[o], s.obs[o].class_index == kCup ? 1 : 0) << o;
  EXPECT_TRUE(choices.run_gaps.empty());  // not wanted
  EXPECT_EQ(choices.cost, 0.0);
  EXPECT_EQ(associator.cut_boxes_used(), 0);
}

// A track a camera has already updated this frame (the multi-view pass) is not that camera's
// candidate again; the camera's other boxes still go to the others.
TEST(Associator, PerCameraSkipsATrackTheCameraUpdatedThisFrame) {
  Scene s;
  s.tracks[1].cameras_this_frame = CameraBit(1);
  Associator associator(Mode(AssociationMode::kPerCamera));
  RecordingUpdater updater(s.cameras, false);
  std::vector<char> used(s.obs.size(), 0);
  FrameChoices choices;
  associator.Associate(s.Context(), s.obs, &s.tracks, &updater, &used, &choices);
  ASSERT_EQ(updater.calls.size(), 5u);
  for (const Call& call : updater.calls) EXPECT_FALSE(call.camera == 1 && call.track_id == 11);
  EXPECT_EQ(used[s.Index(1, s.b)], 0);
  EXPECT_EQ(used[s.Index(1, s.a)], 1);
}

// multi_view: the frame's boxes of a class clustered across cameras first, the clusters matched
// to the tracks in 3D, every member of a matched cluster updating its track (track by track);
// what the clusters leave, per camera. Cup C is seen by camera 2 alone: no cluster, its box
// goes to its track in the per-camera pass after.
TEST(Associator, MultiViewUpdatesTrackByTrackFromClustersThenPerCamera) {
  Scene s;
  const Eigen::Vector3d c(0.8, -1.3, 0.8);
  s.tracks.push_back(MakeTrack(12, kCup, c + Eigen::Vector3d(0.0, 0.0, 0.004), 0.01));
  std::vector<PixelObservation> obs;
  for (const PixelObservation& o : s.obs) {
    obs.push_back(o);
    if (o.camera == 2 && &o == &s.obs.back()) obs.push_back({2, kCup, *s.cameras[2].ProjectWorld(c), 1.0});
  }
  s.obs = obs;
  ASSERT_EQ(s.obs.back().camera, 2);
  Associator associator(Mode(AssociationMode::kMultiView));
  RecordingUpdater updater(s.cameras, true);
  std::vector<char> used(s.obs.size(), 0);
  FrameChoices choices;
  associator.Associate(s.Context(), s.obs, &s.tracks, &updater, &used, &choices);
  ASSERT_EQ(updater.calls.size(), 7u);
  // Track 10's cluster (one box per camera), then track 11's.
  for (int k = 0; k < 2; ++k) {
    std::set<int> cameras;
    for (int i = 3 * k; i < 3 * k + 3; ++i) {
      const Call& call = updater.calls[i];
      EXPECT_EQ(call.track_id, 10 + k) << i;
      EXPECT_EQ(call.camera, call.obs_camera);
      EXPECT_EQ(call.pixel, s.obs[s.Index(call.camera, k == 0 ? s.a : s.b)].pixel) << i;
      EXPECT_TRUE(call.whole_box);
      EXPECT_LT((call.linearised_at - call.track_position).norm(), 1e-12);
      cameras.insert(call.camera);
    }
    EXPECT_EQ(cameras, (std::set<int>{0, 1, 2}));
  }
  // Then the per-camera pass: cup C's lone box.
  EXPECT_EQ(updater.calls[6].track_id, 12);
  EXPECT_EQ(updater.calls[6].camera, 2);
  EXPECT_EQ(updater.calls[6].pixel, *s.cameras[2].ProjectWorld(c));
  for (size_t o = 0; o < s.obs.size(); ++o) EXPECT_EQ(used[o], s.obs[o].class_index == kCup ? 1 : 0) << o;
}

// nearest_ray (the paper's): each box to the track nearest its ray within
// nearest_ray_distance_m, several boxes to one track if so, a box whose ray passes further
// from every track to none.
TEST(Associator, NearestRayGivesEachBoxTheTrackNearestItsRay) {
  Scene s;
  const Camera& cam = s.cameras[0];
  const Eigen::Vector3d ray = (s.a - cam.centre_in_world()).normalized();
  const Eigen::Vector3d up = (Eigen::Vector3d::UnitZ() - ray * ray.z()).normalized();  // across the ray
  s.tracks[0] = MakeTrack(10, kCup, s.a, 0.01);
  s.tracks[1] = MakeTrack(11, kCup, s.b, 0.01);
  s.obs = {{0, kCup, *cam.ProjectWorld(s.a + 0.02 * up), 1.0},
           {0, kCup, *cam.ProjectWorld(s.a), 1.0},
           {0, kCup, *cam.ProjectWorld(s.a + 0.15 * up), 1.0},
           {0, kCup, *cam.ProjectWorld(s.b - 0.08 * up), 1.0}};
  AssociationOptions options = Mode(AssociationMode::kNearestRay);
  ASSERT_DOUBLE_EQ(options.nearest_ray_distance_m, 0.1);
  Associator associator(options);
  RecordingUpdater updater(s.cameras, false);
  std::vector<char> used(s.obs.size(), 0);
  FrameChoices choices;
  associator.Associate(s.Context(), s.obs, &s.tracks, &updater, &used, &choices);
  ASSERT_EQ(updater.calls.size(), 3u);
  EXPECT_EQ(updater.calls[0].track_id, 10);
  EXPECT_EQ(updater.calls[0].pixel, s.obs[0].pixel);
  EXPECT_EQ(updater.calls[1].track_id, 10);  // a second box for the same track
  EXPECT_EQ(updater.calls[1].pixel, s.obs[1].pixel);
  EXPECT_EQ(updater.calls[2].track_id, 11);
  EXPECT_EQ(updater.calls[2].pixel, s.obs[3].pixel);
  for (const Call& call : updater.calls) {
    EXPECT_EQ(call.camera, 0);
    EXPECT_TRUE(call.whole_box);
  }
  EXPECT_EQ(used, (std::vector<char>{1, 1, 0, 1}));
  // A wider rule takes the 15 cm box too.
  options.nearest_ray_distance_m = 0.2;
  Associator wide(options);
  RecordingUpdater all(s.cameras, false);
  for (Track& t : s.tracks) t.cameras_this_frame = 0;  // a new frame
  used.assign(s.obs.size(), 0);
  wide.Associate(s.Context(), s.obs, &s.tracks, &all, &used, &choices);
  EXPECT_EQ(used, (std::vector<char>{1, 1, 1, 1}));
}

// multi_view keeps a bit per camera: rigs of more than 64 cameras are refused; the other modes
// serve any.
TEST(Associator, CheckRigRefusesMultiViewBeyond64Cameras) {
  EXPECT_NO_THROW(Associator(Mode(AssociationMode::kMultiView)).CheckRig(64));
  EXPECT_THROW(Associator(Mode(AssociationMode::kMultiView)).CheckRig(65), OptionError);
  EXPECT_NO_THROW(Associator(Mode(AssociationMode::kPerCamera)).CheckRig(65));
  EXPECT_NO_THROW(Associator(Mode(AssociationMode::kNearestRay)).CheckRig(200));
}

// One cup known to a micrometre, seen by cameras 0 and 1, each with two boxes: one sigma
// (3 px) and three sigmas from it. Each camera's run: best the near box, d² + ln det S = 1 +
// ln 81 (S = 9 px² I), second best the far one, 9 + ln 81; both explain one detection, so the
// clutter term (2 ln 2pi + 2 ln(clutter / image area)) is the same and the gap is 8.
struct ChoiceScene {
  std::vector<Camera> cameras = test::RingCameras(3);
  MeasurementModel measurement{MeasurementOptions(), Classes()};
  InitiationOptions initiation;
  TrackingVolume volume;
  std::vector<Track> tracks = {MakeTrack(0, kCup, Eigen::Vector3d(0.8, -0.8, 0.8), 1e-6)};
  static constexpr double kSigma = 3.0;
  std::vector<PixelObservation> obs;
  explicit ChoiceScene(double far_sigmas = 3.0) {
    for (int c = 0; c < 2; ++c) {
      const Eigen::Vector2d p = *cameras[c].ProjectWorld(tracks[0].state.CombinedPosition().mean);
      obs.push_back({c, kCup, p + Eigen::Vector2d(0.0, far_sigmas * kSigma), kSigma});
      obs.push_back({c, kCup, p + Eigen::Vector2d(kSigma, 0.0), kSigma});
    }
  }
  AssociationContext Context() const { return {cameras, measurement, initiation, volume}; }
  double PerPair(double clutter) const {
    return 2.0 * std::log(2.0 * std::numbers::pi) + 2.0 * std::log(clutter / (1280.0 * 720.0));
  }
};

TEST(FrameChoices, RunGapsAreWhatEachSecondBestCostsMore) {
  ChoiceScene s;
  Associator associator(Mode(AssociationMode::kPerCamera));
  FrameChoices choices;
  choices.wanted = true;
  choices.clutter_per_image = 2.0;
  choices.Begin(-1);
  RecordingUpdater updater(s.cameras, false);
  std::vector<char> used(s.obs.size(), 0);
  associator.Associate(s.Context(), s.obs, &s.tracks, &updater, &used, &choices);
  const double best = 1.0 + std::log(81.0) + s.PerPair(2.0);
  ASSERT_EQ(choices.run_gaps.size(), 2u);
  EXPECT_NEAR(choices.run_gaps[0], 8.0, 1e-6);
  EXPECT_NEAR(choices.run_gaps[1], 8.0, 1e-6);
  EXPECT_NEAR(choices.cost, 2.0 * best, 1e-6);
  ASSERT_EQ(updater.calls.size(), 2u);
  EXPECT_EQ(updater.calls[0].pixel, s.obs[1].pixel);  // the near boxes
  EXPECT_EQ(updater.calls[1].pixel, s.obs[3].pixel);
  // Begin clears the frame's choices.
  choices.Begin(-1);
  EXPECT_TRUE(choices.run_gaps.empty());
  EXPECT_EQ(choices.cost, 0.0);
  EXPECT_EQ(choices.branch_run, -1);
}

// branch_run: that run takes its second best (the far box) and the frame's cost is its cost;
// the other runs take their best and, not being asked to branch, report no second best.
TEST(FrameChoices, TheBranchRunTakesTheSecondBest) {
  for (const int branch : {0, 1}) {
    SCOPED_TRACE(branch);
    ChoiceScene s;
    Associator associator(Mode(AssociationMode::kPerCamera));
    FrameChoices choices;
    choices.wanted = true;
    choices.Begin(branch);
    RecordingUpdater updater(s.cameras, false);
    std::vector<char> used(s.obs.size(), 0);
    associator.Associate(s.Context(), s.obs, &s.tracks, &updater, &used, &choices);
    const double best = 1.0 + std::log(81.0) + s.PerPair(1.0), second = 9.0 + std::log(81.0) + s.PerPair(1.0);
    EXPECT_NEAR(choices.cost, best + second, 1e-6);
    ASSERT_EQ(choices.run_gaps.size(), 2u);
    EXPECT_NEAR(choices.run_gaps[branch], 8.0, 1e-6);
    EXPECT_TRUE(std::isinf(choices.run_gaps[1 - branch]));
    ASSERT_EQ(updater.calls.size(), 2u);
    EXPECT_EQ(updater.calls[branch].pixel, s.obs[2 * branch].pixel);              // the far box
    EXPECT_EQ(updater.calls[1 - branch].pixel, s.obs[2 * (1 - branch) + 1].pixel);  // the near box
    EXPECT_EQ(used[2 * branch], 1);
    EXPECT_EQ(used[2 * branch + 1], 0);
  }
}

// With the far box outside the gate (4 sigmas: d² 16 > 13.8) the second best leaves the track
// unassigned: no pair, cost 0, so the gap is minus the best's cost with its clutter term; the
// branch that takes it updates nothing in that camera.
TEST(FrameChoices, TheSecondBestMayLeaveTheTrackUnassigned) {
  ChoiceScene s(4.0);
  Associator associator(Mode(AssociationMode::kPerCamera));
  FrameChoices choices;
  choices.wanted = true;
  choices.Begin(1);
  RecordingUpdater updater(s.cameras, false);
  std::vector<char> used(s.obs.size(), 0);
  associator.Associate(s.Context(), s.obs, &s.tracks, &updater, &used, &choices);
  const double best = 1.0 + std::log(81.0) + s.PerPair(1.0);
  ASSERT_EQ(choices.run_gaps.size(), 2u);
  EXPECT_NEAR(choices.run_gaps[1], -best, 1e-6);
  EXPECT_GT(choices.run_gaps[1], 0.0);  // the clutter term makes a pair worth having
  EXPECT_NEAR(choices.cost, best, 1e-6);
  ASSERT_EQ(updater.calls.size(), 1u);
  EXPECT_EQ(updater.calls[0].camera, 0);
  EXPECT_EQ(used, (std::vector<char>{0, 1, 0, 0}));
}

}  // namespace
}  // namespace mvtrack
