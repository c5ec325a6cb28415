// The deleter: each end rule at its threshold (just below it the track lives on, at or over it
// the track ends) and the good part it keeps (keep_until_frame); rules left out of the list do
// not act; which finished tracks are long enough to be written.

#include "mvtrack/tracking/deleter.h"

#include <bit>

#include <gtest/gtest.h>

#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/synthetic_scene_test_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr double kFps = 30.0;

// A track of the default motion model (rest_move) at `p`, its last step at `frame`, measured
// in every frame up to it by two cameras.
Track MakeTrack(const Eigen::Vector3d& p, int frame = 40, double sigma_m = 0.01) {
  const MotionOptions motion;
  Track t;
  t.state = MakeInitialState(MakeMotionModels(motion, 1.0 / kFps), motion, p, sigma_m * sigma_m * Eigen::Matrix3d::Identity());
  FilterStep step;
  step.frame = frame;
  t.steps.push_back(step);
  t.last_measurement_frame = t.last_multi_camera_frame = frame;
  return t;
}

// The same with one model (random_walk), whose combined position covariance is its own exactly.
Track MakeOneModelTrack(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov) {
  MotionOptions motion;
  motion.model = MotionKind::kRandomWalk;
  const MotionModels models = MakeMotionModels(motion, 1.0 / kFps);
  Track t;
  t.state = MakeInitialState(models, motion, p, cov);
  EXPECT_EQ(t.state.num_models, 1);
  return t;
}

EndingOptions Without(EndRule rule) {
  EndingOptions o;
  std::erase(o.rules, rule);
  return o;
}

// A box volume x in [-1, 1.5], y in [-2, 1], z in [0, 2] that tracks may leave by 10 cm.
TrackingVolume Volume() {
  TrackingVolumeOptions o;
  o.min_m = {-1.0, -2.0, 0.0};
  o.max_m = {1.5, 1.0, 2.0};
  o.end_margin_m = 0.1;
  return TrackingVolume::FromOptions(o, SceneConfig(), {});
}

// A camera at (0, 0, 2) looking along +x: a point's depth is its x, exactly.
Camera AlongX() { return test::LookAtCamera("x", {0.0, 0.0, 2.0}, {1.0, 0.0, 2.0}); }

TEST(EndingOptions, TheDefaultsAreEveryRuleAndTheDocumentedDurations) {
  const EndingOptions o;
  EXPECT_EQ(o.rules, (std::vector<EndRule>{EndRule::kMissed, EndRule::kSingleCamera, EndRule::kOutsideVolume,
                                           EndRule::kUncertain, EndRule::kBehindCamera}));
  for (const EndRule r : o.rules) EXPECT_TRUE(o.Has(r));
  EXPECT_EQ(FramesIn(o.max_missed_s, kFps), 100);
  EXPECT_EQ(FramesIn(o.max_single_camera_s, kFps), 60);
  EXPECT_EQ(FramesIn(o.min_measured_s, kFps), 30);
  EXPECT_NO_THROW(o.Check());
  EXPECT_FALSE(Without(EndRule::kUncertain).Has(EndRule::kUncertain));
}

TEST(EndingOptions, CheckRefusesARulesListWithoutMissed) {
  EndingOptions o;
  o.rules = {EndRule::kSingleCamera, EndRule::kOutsideVolume, EndRule::kUncertain, EndRule::kBehindCamera};
  EXPECT_THROW(o.Check(), OptionError);
  o.rules.clear();
  EXPECT_THROW(o.Check(), OptionError);
  try {
    o.Check();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("'missed'"), std::string::npos) << e.what();
  }
  o.rules = {EndRule::kMissed};  // missed alone is enough (the paper's)
  EXPECT_NO_THROW(o.Check());
  o.min_measured_cameras = 3;
  EXPECT_THROW(o.Check(), OptionError);
  o.min_measured_cameras = 0;
  EXPECT_THROW(o.Check(), OptionError);
}

// missed: max_missed_s (100 frames at 30 fps) without any measurement; the good part runs to
// the last measurement.
TEST(Deleter, MissedEndsATrackAtMaxMissedFrames) {
  EndingOptions o;
  o.max_single_camera_s = 10.0;  // out of the way
  Deleter deleter(o, kFps);
  std::vector<Track> tracks = {MakeTrack({0.8, -0.8, 0.8}, 10)};
  deleter.EndLost(109, &tracks);  // 99 frames without
  EXPECT_FALSE(tracks[0].ended());
  EXPECT_EQ(deleter.counts().missed, 0);
  deleter.EndLost(110, &tracks);  // 100
  EXPECT_TRUE(tracks[0].ended());
  EXPECT_EQ(tracks[0].keep_until_frame, 10);
  EXPECT_EQ(deleter.counts().missed, 1);
  deleter.EndLost(111, &tracks);  // ended tracks are not ended again
  EXPECT_EQ(deleter.counts().missed, 1);
  EXPECT_EQ(tracks[0].keep_until_frame, 10);
  // Over the threshold at once.
  std::vector<Track> late = {MakeTrack({0.8, -0.8, 0.8}, 10)};
  deleter.EndLost(500, &late);
  EXPECT_EQ(late[0].keep_until_frame, 10);
  EXPECT_EQ(deleter.counts().missed, 2);
  EXPECT_EQ(deleter.counts().single_camera, 0);
}

// single_camera: max_single_camera_s (60 frames) without two cameras in one frame, though one
// camera still measures it; the good part runs to its last measurement (by the one camera).
TEST(Deleter, SingleCameraEndsATrackAtMaxSingleCameraFrames) {
  Deleter deleter(EndingOptions(), kFps);
  std::vector<Track> tracks = {MakeTrack({0.8, -0.8, 0.8}, 65)};
  tracks[0].last_multi_camera_frame = 10;
  deleter.EndLost(69, &tracks);  // 59 frames without a second camera
  EXPECT_FALSE(tracks[0].ended());
  deleter.EndLost(70, &tracks);
  EXPECT_TRUE(tracks[0].ended());
  EXPECT_EQ(tracks[0].keep_until_frame, 65);
  EXPECT_EQ(deleter.counts().single_camera, 1);
  EXPECT_EQ(deleter.counts().missed, 0);
  // Both rules due in one frame: counted once, as missed (checked first).
  std::vector<Track> both = {MakeTrack({0.8, -0.8, 0.8}, 10)};
  deleter.EndLost(110, &both);
  EXPECT_EQ(both[0].keep_until_frame, 10);
  EXPECT_EQ(deleter.counts().missed, 1);
  EXPECT_EQ(deleter.counts().single_camera, 1);
}

// Three cameras 3 m from a resting object at (0.5, 0.2, 0.8), each with it in its image.
std::vector<Camera> ThreeCamerasAround(const Eigen::Vector3d& p) {
  return {test::LookAtCamera("a", p + Eigen::Vector3d(3.0, 0.0, 1.0), p),
          test::LookAtCamera("b", p + Eigen::Vector3d(0.0, 3.0, 1.0), p),
          test::LookAtCamera("c", p + Eigen::Vector3d(-3.0, 0.0, 1.0), p)};
}

// The track's last step measured by the cameras in `measured_by` (bits) only.
void MeasuredBy(uint64_t measured_by, Track* t) {
  t->cameras_this_frame = measured_by;
  t->steps.back().num_cameras = std::popcount(measured_by);
}

// The single_camera clock stops while a resting track that one camera measures is missed by at
// most max_cameras_missing_at_rest (1) of the other cameras that have it in view and detected
// anything in the frame; otherwise it runs, and two cameras in one frame reset it.
TEST(Deleter, SingleCameraClockStopsWhileOneOtherCameraMissesARestingTrack) {
  const Eigen::Vector3d p(0.5, 0.2, 0.8);
  const std::vector<Camera> cams = ThreeCamerasAround(p);
  for (const Camera& c : cams) ASSERT_TRUE(c.InImage(*c.ProjectWorld(p)));
  const uint64_t all = 0b111;
  const Deleter deleter(EndingOptions(), kFps);
  Track t = MakeTrack(p);
  ASSERT_EQ(MostProbableModel(t.state), kRestModel);
  const auto stopped_after = [&](Track* track, uint64_t measured_by, uint64_t working) {
    MeasuredBy(measured_by, track);
    deleter.ClockSingleCamera(cams, working, track);
    return track->single_camera_clock_stopped_frames;
  };
  EXPECT_EQ(stopped_after(&t, 0b001, 0b011), 1);  // b misses it, c detects nothing this frame
  EXPECT_EQ(stopped_after(&t, 0b001, all), 1);    // b and c both miss it: the clock runs
  EXPECT_EQ(stopped_after(&t, 0b000, 0b011), 1);  // no camera measured it: the clock runs
  EXPECT_EQ(stopped_after(&t, 0b010, 0b011), 2);
  EXPECT_EQ(stopped_after(&t, 0b011, all), 0);  // two cameras: reset
  // A camera that does not have the track in its image does not miss it.
  std::vector<Camera> away = cams;
  away[2] = test::LookAtCamera("c", p + Eigen::Vector3d(-3.0, 0.0, 1.0), p + Eigen::Vector3d(-6.0, 0.0, 1.0));
  MeasuredBy(0b001, &t);
  deleter.ClockSingleCamera(away, all, &t);
  EXPECT_EQ(t.single_camera_clock_stopped_frames, 1);

  // A moving track, a one-model filter (no resting model) and -1 never stop the clock.
  Track moving = MakeTrack(p);
  moving.state.probability = Eigen::Vector2d(0.3, 0.7);
  EXPECT_EQ(stopped_after(&moving, 0b001, 0b011), 0);
  MotionOptions cv;
  cv.model = MotionKind::kConstantVelocity;
  Track one_model = MakeTrack(p);
  one_model.state = MakeInitialState(MakeMotionModels(cv, 1.0 / kFps), cv, p, 1e-4 * Eigen::Matrix3d::Identity());
  EXPECT_EQ(stopped_after(&one_model, 0b001, 0b011), 0);
  EndingOptions never;
  never.max_cameras_missing_at_rest = -1;
  Track u = MakeTrack(p);
  MeasuredBy(0b001, &u);
  Deleter(never, kFps).ClockSingleCamera(cams, 0b011, &u);
  EXPECT_EQ(u.single_camera_clock_stopped_frames, 0);
  never.max_cameras_missing_at_rest = -2;
  EXPECT_THROW(never.Check(), OptionError);
}

// The frames the clock stopped do not count toward max_single_camera_s (60 frames).
TEST(Deleter, SingleCameraEndsAfterTheFramesItsClockCounted) {
  Deleter deleter(EndingOptions(), kFps);
  std::vector<Track> tracks = {MakeTrack({0.8, -0.8, 0.8}, 95)};
  tracks[0].last_multi_camera_frame = 10;
  tracks[0].single_camera_clock_stopped_frames = 30;
  deleter.EndLost(99, &tracks);  // 89 frames without a second camera, 59 counted
  EXPECT_FALSE(tracks[0].ended());
  deleter.EndLost(100, &tracks);
  EXPECT_TRUE(tracks[0].ended());
  EXPECT_EQ(tracks[0].keep_until_frame, 95);
  EXPECT_EQ(deleter.counts().single_camera, 1);
}

// outside_volume: further than end_margin_m (10 cm) outside the volume; the good part ends the
// frame before.
TEST(Deleter, OutsideVolumeEndsATrackBeyondTheEndMargin) {
  const TrackingVolume volume = Volume();
  Deleter deleter(EndingOptions(), kFps);
  std::vector<Track> tracks = {MakeTrack({1.6 - 1e-6, -0.8, 0.8}), MakeTrack({0.8, 1.1 - 1e-6, 0.8}),
                               MakeTrack({0.8, -0.8, 2.1 - 1e-6})};
  deleter.EndInvalid(40, volume, &tracks);
  for (const Track& t : tracks) EXPECT_FALSE(t.ended());
  tracks = {MakeTrack({1.6 + 1e-6, -0.8, 0.8}), MakeTrack({0.8, 1.1 + 1e-6, 0.8}), MakeTrack({0.8, -0.8, -0.1 - 1e-6}),
            MakeTrack({5.0, 5.0, 5.0})};
  deleter.EndInvalid(40, volume, &tracks);
  for (const Track& t : tracks) {
    EXPECT_TRUE(t.ended());
    EXPECT_EQ(t.keep_until_frame, 39);
  }
  EXPECT_EQ(deleter.counts().outside_volume, 4);
  EXPECT_EQ(deleter.counts().uncertain, 0);
  // In frame 0 the good part is frame 0.
  std::vector<Track> first = {MakeTrack({3.0, -0.8, 0.8}, 0)};
  deleter.EndInvalid(0, volume, &first);
  EXPECT_EQ(first[0].keep_until_frame, 0);
  // An ended track is not ended again.
  deleter.EndInvalid(41, volume, &tracks);
  EXPECT_EQ(deleter.counts().outside_volume, 5);
  EXPECT_EQ(tracks[0].keep_until_frame, 39);
}

// uncertain: the position's sigma, sqrt(trace), above max_position_sigma_m (1.5 m: a trace of
// 2.25 m²); the good part ends the frame before.
TEST(Deleter, UncertainEndsATrackAboveMaxPositionSigma) {
  const TrackingVolume volume = Volume();
  Deleter deleter(EndingOptions(), kFps);
  const Eigen::Vector3d p(0.8, -0.8, 0.8);
  std::vector<Track> tracks = {MakeOneModelTrack(p, Eigen::Vector3d(1.0, 1.0, 0.25).asDiagonal())};
  ASSERT_EQ(tracks[0].state.CombinedPosition().cov.trace(), 2.25);
  deleter.EndInvalid(40, volume, &tracks);
  EXPECT_FALSE(tracks[0].ended());
  tracks = {MakeOneModelTrack(p, Eigen::Vector3d(1.0, 1.0, 0.25 + 1e-9).asDiagonal())};
  deleter.EndInvalid(40, volume, &tracks);
  EXPECT_TRUE(tracks[0].ended());
  EXPECT_EQ(tracks[0].keep_until_frame, 39);
  EXPECT_EQ(deleter.counts().uncertain, 1);
  EXPECT_EQ(deleter.counts().outside_volume, 0);
  // A covariance gone non-finite is as uncertain as can be.
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  tracks = {MakeOneModelTrack(p, nan)};
  deleter.EndInvalid(40, volume, &tracks);
  EXPECT_TRUE(tracks[0].ended());
  EXPECT_EQ(deleter.counts().uncertain, 2);
  // Outside and uncertain at once: counted as outside.
  tracks = {MakeOneModelTrack({4.0, -0.8, 0.8}, 4.0 * Eigen::Matrix3d::Identity())};
  deleter.EndInvalid(40, volume, &tracks);
  EXPECT_TRUE(tracks[0].ended());
  EXPECT_EQ(deleter.counts().uncertain, 2);
  EXPECT_EQ(deleter.counts().outside_volume, 1);
}

// behind_camera: a camera's update left the track at a depth of 0 or less in that camera; the
// good part ends the frame before. With the default motion model (rest_move).
TEST(Deleter, BehindCameraEndsATrackAtDepthZeroOrLess) {
  const Camera cam = AlongX();
  ASSERT_EQ(cam.Depth({0.25, 0.3, 1.7}), 0.25);
  Deleter deleter(EndingOptions(), kFps);
  Track front = MakeTrack({1e-3, 0.3, 2.0});
  deleter.AfterUpdate(cam, &front);
  EXPECT_FALSE(front.ended());
  Track at = MakeTrack({0.0, 0.3, 2.0});
  ASSERT_EQ(cam.Depth(at.state.CombinedPosition().mean), 0.0);
  deleter.AfterUpdate(cam, &at);
  EXPECT_TRUE(at.ended());
  EXPECT_EQ(at.keep_until_frame, 39);
  Track behind = MakeTrack({-0.5, 0.3, 2.0}, 0);
  deleter.AfterUpdate(cam, &behind);
  EXPECT_TRUE(behind.ended());
  EXPECT_EQ(behind.keep_until_frame, 0);
  EXPECT_EQ(deleter.counts().behind_camera, 2);
  deleter.AfterUpdate(cam, &behind);  // an ended track is not ended again
  EXPECT_EQ(deleter.counts().behind_camera, 2);
  EXPECT_EQ(behind.keep_until_frame, 0);
}

// The rule is geometry, not a property of the filter: a one-model track (constant_velocity, the
// people preset's; random_walk) measured behind a camera ends as a rest_move one does.
TEST(Deleter, BehindCameraEndsAOneModelTrackToo) {
  const Camera cam = AlongX();
  for (const MotionKind kind : {MotionKind::kConstantVelocity, MotionKind::kRandomWalk}) {
    MotionOptions motion;
    motion.model = kind;
    const MotionModels models = MakeMotionModels(motion, 1.0 / kFps);
    ASSERT_EQ(models.num_models, 1);
    Deleter deleter(EndingOptions(), kFps);
    Track t;
    t.state = MakeInitialState(models, motion, Eigen::Vector3d(-0.5, 0.3, 2.0), 1e-4 * Eigen::Matrix3d::Identity());
    FilterStep step;
    step.frame = 40;
    t.steps.push_back(step);
    deleter.AfterUpdate(cam, &t);
    EXPECT_TRUE(t.ended()) << EnumToString(kind);
    EXPECT_EQ(t.keep_until_frame, 39);
    EXPECT_EQ(deleter.counts().behind_camera, 1);
  }
}

// Each rule left out of the list does not act, its condition met or not.
TEST(Deleter, RulesLeftOutOfTheListDoNotAct) {
  const TrackingVolume volume = Volume();
  {
    Deleter deleter(Without(EndRule::kSingleCamera), kFps);
    std::vector<Track> tracks = {MakeTrack({0.8, -0.8, 0.8}, 90)};
    tracks[0].last_multi_camera_frame = 10;
    deleter.EndLost(100, &tracks);
    EXPECT_FALSE(tracks[0].ended());
    // missed still acts.
    deleter.EndLost(190, &tracks);
    EXPECT_EQ(tracks[0].keep_until_frame, 90);
    EXPECT_EQ(deleter.counts().missed, 1);
    EXPECT_EQ(deleter.counts().single_camera, 0);
  }
  {
    Deleter deleter(Without(EndRule::kOutsideVolume), kFps);
    std::vector<Track> tracks = {MakeTrack({5.0, 5.0, 5.0})};
    deleter.EndInvalid(40, volume, &tracks);
    EXPECT_FALSE(tracks[0].ended());
    // uncertain still acts.
    tracks = {MakeOneModelTrack({5.0, 5.0, 5.0}, 4.0 * Eigen::Matrix3d::Identity())};
    deleter.EndInvalid(40, volume, &tracks);
    EXPECT_TRUE(tracks[0].ended());
    EXPECT_EQ(deleter.counts().uncertain, 1);
    EXPECT_EQ(deleter.counts().outside_volume, 0);
  }
  {
    Deleter deleter(Without(EndRule::kUncertain), kFps);
    std::vector<Track> tracks = {MakeOneModelTrack({0.8, -0.8, 0.8}, 4.0 * Eigen::Matrix3d::Identity())};
    deleter.EndInvalid(40, volume, &tracks);
    EXPECT_FALSE(tracks[0].ended());
    EXPECT_EQ(deleter.counts().uncertain, 0);
  }
  {
    Deleter deleter(Without(EndRule::kBehindCamera), kFps);
    Track behind = MakeTrack({-0.5, 0.3, 2.0});
    deleter.AfterUpdate(AlongX(), &behind);
    EXPECT_FALSE(behind.ended());
    EXPECT_EQ(deleter.counts().behind_camera, 0);
  }
  {
    // The paper's list: missed alone.
    EndingOptions paper;
    paper.rules = {EndRule::kMissed};
    Deleter deleter(paper, kFps);
    std::vector<Track> tracks = {MakeOneModelTrack({5.0, 5.0, 5.0}, 4.0 * Eigen::Matrix3d::Identity())};
    tracks[0].steps.push_back(FilterStep{});
    tracks[0].last_measurement_frame = 50;
    tracks[0].last_multi_camera_frame = 0;
    deleter.EndInvalid(100, volume, &tracks);
    deleter.AfterUpdate(AlongX(), &tracks[0]);
    deleter.EndLost(100, &tracks);
    EXPECT_FALSE(tracks[0].ended());
    deleter.EndLost(150, &tracks);
    EXPECT_EQ(tracks[0].keep_until_frame, 50);
    const Deleter::Counts& c = deleter.counts();
    EXPECT_EQ(c.missed, 1);
    EXPECT_EQ(c.single_camera + c.outside_volume + c.uncertain + c.behind_camera, 0);
  }
}

// Finished tracks measured for less than min_measured_s (30 frames) are not written: counting
// frames two cameras measured (min_measured_cameras 2), or any measured frame (1).
TEST(Deleter, LongEnoughCountsTheFramesOfMinMeasuredCameras) {
  Track t = MakeTrack({0.8, -0.8, 0.8});
  t.num_measurements = 100;
  t.num_multi_camera_frames = 29;
  Deleter two(EndingOptions(), kFps);
  EXPECT_FALSE(two.LongEnough(t));
  EXPECT_EQ(two.counts().too_short, 1);
  EXPECT_FALSE(two.Established(t));
  t.num_multi_camera_frames = 30;
  EXPECT_TRUE(two.LongEnough(t));
  EXPECT_TRUE(two.Established(t));
  EXPECT_EQ(two.counts().too_short, 1);
  // One camera's frames count with min_measured_cameras 1 only.
  EndingOptions any;
  any.min_measured_cameras = 1;
  Deleter one(any, kFps);
  t.num_multi_camera_frames = 0;
  t.num_measurements = 29;
  EXPECT_FALSE(one.LongEnough(t));
  EXPECT_FALSE(two.LongEnough(t));
  t.num_measurements = 30;
  EXPECT_TRUE(one.LongEnough(t));
  EXPECT_FALSE(two.LongEnough(t));
  EXPECT_EQ(one.counts().too_short, 1);
  EXPECT_EQ(two.counts().too_short, 3);
  // Established is two cameras' frames whatever min_measured_cameras says.
  EXPECT_FALSE(one.Established(t));
  // min_measured_s 0 still asks for one frame (FramesIn: at least one).
  EndingOptions none;
  none.min_measured_s = 0.0;
  Deleter zero(none, kFps);
  t.num_multi_camera_frames = 0;
  EXPECT_FALSE(zero.LongEnough(t));
  t.num_multi_camera_frames = 1;
  EXPECT_TRUE(zero.LongEnough(t));
}

}  // namespace
}  // namespace mvtrack
