// The duplicate merger: a young track near an older one of its class is deleted; two tracks of
// any age that stay within the duplicate distance for merge_after_s are merged, the one that
// came there (else the less supported one) ending where they met; disabled, nothing happens.

#include "mvtrack/tracking/duplicate_merger.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "mvtrack/tracking/motion_model.h"

namespace mvtrack {
namespace {

constexpr double kFps = 30.0;
constexpr int kPlate = 0, kCereal = 1;

std::vector<ClassConfig> Classes() { return {{"plate", false, Eigen::Vector3d(0.25, 0.25, 0.02)}, {"cereal", true}}; }

// A track of `class_index` born at `birth`, whose filtered position was `path(frame)` in every
// frame from its birth to `now` (its state there now).
template <typename Path>
Track MakeTrack(int id, int class_index, int birth, int now, Path path, int multi_camera_frames = 0) {
  const MotionOptions motion;
  const MotionModels models = MakeMotionModels(motion, 1.0 / kFps);
  Track t;
  t.id = id;
  t.class_index = class_index;
  t.birth_frame = birth;
  t.num_multi_camera_frames = multi_camera_frames;
  for (int f = birth; f <= now; ++f) {
    t.state = MakeInitialState(models, motion, path(f), 1e-4 * Eigen::Matrix3d::Identity());
    FilterStep step;
    step.frame = f;
    step.filtered = PackedGaussian6::Pack(t.state.Combined());
    t.steps.push_back(step);
  }
  return t;
}

auto At(const Eigen::Vector3d& p) {
  return [p](int) { return p; };
}

// Moves the track by one frame along `path` (the filter's new state and step).
template <typename Path>
void Advance(Track* t, int frame, Path path) {
  const MotionOptions motion;
  t->state = MakeInitialState(MakeMotionModels(motion, 1.0 / kFps), motion, path(frame), 1e-4 * Eigen::Matrix3d::Identity());
  FilterStep step;
  step.frame = frame;
  step.filtered = PackedGaussian6::Pack(t->state.Combined());
  t->steps.push_back(step);
}

TEST(DuplicateOptions, DefaultsInFrames) {
  const DuplicateOptions o;
  EXPECT_TRUE(o.enabled);
  EXPECT_EQ(FramesIn(o.young_track_s, kFps), 60);
  EXPECT_EQ(FramesIn(o.merge_after_s, kFps), 30);
  EXPECT_DOUBLE_EQ(o.merge_distance_m, 0.05);
  EXPECT_DOUBLE_EQ(o.unique_merge_distance_m, 0.3);
}

// A track born less than young_track_s (60 frames) ago within the merge distance (5 cm for a
// plate) of an older one of its class is deleted at once; the older one lives on untouched.
TEST(DuplicateMerger, AYoungDuplicateIsDeleted) {
  const Eigen::Vector3d p(0.8, -0.8, 0.75), q = p + Eigen::Vector3d(0.03, 0.0, 0.0);
  DuplicateMerger merger(DuplicateOptions(), Classes(), kFps);
  std::vector<Track> tracks = {MakeTrack(0, kPlate, 0, 100, At(p)), MakeTrack(1, kPlate, 41, 100, At(q))};
  merger.Merge(100, &tracks);  // 59 frames old
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].id, 0);
  EXPECT_FALSE(tracks[0].ended());
  EXPECT_EQ(merger.counts().deleted, 1);
  EXPECT_EQ(merger.counts().merged, 0);
  // 60 frames old it is no longer young: not deleted (it becomes a candidate for merging).
  tracks = {MakeTrack(0, kPlate, 0, 100, At(p)), MakeTrack(1, kPlate, 40, 100, At(q))};
  merger.Merge(100, &tracks);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(merger.counts().deleted, 1);
  EXPECT_EQ(tracks[1].close_to_id, 0);
  EXPECT_EQ(tracks[1].close_since_frame, 100);
  EXPECT_EQ(tracks[0].close_to_id, 1);
  // Young but more than 5 cm apart (another plate), or of another class: kept.
  tracks = {MakeTrack(0, kPlate, 0, 100, At(p)), MakeTrack(1, kPlate, 90, 100, At(p + Eigen::Vector3d(0.0, 0.06, 0.0))),
            MakeTrack(2, kCereal, 90, 100, At(q))};
  merger.Merge(100, &tracks);
  EXPECT_EQ(tracks.size(), 3u);
  EXPECT_EQ(merger.counts().deleted, 1);
  // Both young: the later born is the duplicate.
  tracks = {MakeTrack(0, kPlate, 95, 100, At(p)), MakeTrack(1, kPlate, 99, 100, At(q))};
  merger.Merge(100, &tracks);
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].id, 0);
}

// A unique class's two tracks are one object within 30 cm.
TEST(DuplicateMerger, AUniqueClassHasTheWiderDistance) {
  const Eigen::Vector3d p(0.8, -0.8, 0.8), q = p + Eigen::Vector3d(0.0, 0.29, 0.0);
  DuplicateMerger merger(DuplicateOptions(), Classes(), kFps);
  std::vector<Track> tracks = {MakeTrack(0, kCereal, 0, 100, At(p)), MakeTrack(1, kCereal, 90, 100, At(q))};
  merger.Merge(100, &tracks);
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].id, 0);
  tracks = {MakeTrack(0, kPlate, 0, 100, At(p)), MakeTrack(1, kPlate, 90, 100, At(q))};
  merger.Merge(100, &tracks);
  EXPECT_EQ(tracks.size(), 2u);
  tracks = {MakeTrack(0, kCereal, 0, 100, At(p)), MakeTrack(1, kCereal, 90, 100, At(p + Eigen::Vector3d(0.0, 0.31, 0.0)))};
  merger.Merge(100, &tracks);
  EXPECT_EQ(tracks.size(), 2u);
  EXPECT_EQ(merger.counts().deleted, 1);
}

// Two old plates' tracks: B carried from 40 cm away towards resting A from frame 100, 11 cm away
// at frame 129 and 2 cm from frame 130 on. After merge_after_s (30 frames) of that, B, the one that arrived, ends
// though it has more two-camera frames; its good part ends the frame before they met.
TEST(DuplicateMerger, TwoOldTracksMergeAfterMergeAfterSAndTheOneThatArrivedLoses) {
  const Eigen::Vector3d a(0.8, -0.8, 0.75), start = a + Eigen::Vector3d(0.4, 0.0, 0.0);
  const Eigen::Vector3d rest = a + Eigen::Vector3d(0.02, 0.0, 0.0);
  const Eigen::Vector3d near = a + Eigen::Vector3d(0.1, 0.0, 0.0);
  const auto path_b = [&](int f) -> Eigen::Vector3d {
    if (f >= 130) return rest;
    const double u = std::clamp((f - 100) / 30.0, 0.0, 1.0);
    return start + u * (near - start);
  };
  DuplicateMerger merger(DuplicateOptions(), Classes(), kFps);
  std::vector<Track> tracks = {MakeTrack(0, kPlate, 0, 129, At(a), 100), MakeTrack(1, kPlate, 0, 129, path_b, 200)};
  ASSERT_NEAR((path_b(129) - a).norm(), 0.11, 1e-12);
  merger.Merge(129, &tracks);
  EXPECT_EQ(tracks[0].close_to_id, -1);
  int met = -1;
  for (int f = 130; f <= 200; ++f) {
    Advance(&tracks[0], f, At(a));
    Advance(&tracks[1], f, path_b);
    merger.Merge(f, &tracks);
    if (met < 0 && tracks[1].close_to_id == 0) met = f;
    if (f < 130 + 30) {
      ASSERT_FALSE(tracks[0].ended() || tracks[1].ended()) << f;
    } else if (f == 130 + 30) {
      break;
    }
  }
  ASSERT_EQ(met, 130);  // within 5 cm from frame 130 (B 2 cm from A)
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_FALSE(tracks[0].ended());
  EXPECT_TRUE(tracks[1].ended());
  EXPECT_EQ(tracks[1].keep_until_frame, 129);
  EXPECT_EQ(merger.counts().merged, 1);
  EXPECT_EQ(merger.counts().deleted, 0);
  // The ended track stays in the list for the tracker to finish; it merges with nothing again.
  Advance(&tracks[0], 161, At(a));
  merger.Merge(161, &tracks);
  EXPECT_EQ(merger.counts().merged, 1);
}

// Neither moved: the one measured by two cameras in fewer frames ends (on a tie, the later born).
TEST(DuplicateMerger, OfTwoRestingTracksTheLessSupportedOneEnds) {
  const Eigen::Vector3d a(0.8, -0.8, 0.75), b = a + Eigen::Vector3d(0.0, 0.03, 0.0);
  for (const int b_frames : {50, 200}) {
    SCOPED_TRACE(b_frames);
    DuplicateMerger merger(DuplicateOptions(), Classes(), kFps);
    std::vector<Track> tracks = {MakeTrack(0, kPlate, 0, 100, At(a), 100), MakeTrack(1, kPlate, 0, 100, At(b), b_frames)};
    for (int f = 100; f <= 130; ++f) {
      if (f > 100) {
        Advance(&tracks[0], f, At(a));
        Advance(&tracks[1], f, At(b));
      }
      merger.Merge(f, &tracks);
      if (f < 130) {
        ASSERT_FALSE(tracks[0].ended() || tracks[1].ended()) << f;
      }
    }
    const int loser = b_frames < 100 ? 1 : 0;
    EXPECT_TRUE(tracks[loser].ended());
    EXPECT_FALSE(tracks[1 - loser].ended());
    EXPECT_EQ(tracks[loser].keep_until_frame, 99);
    EXPECT_EQ(merger.counts().merged, 1);
  }
  // A tie: the later born (higher id) ends.
  DuplicateMerger merger(DuplicateOptions(), Classes(), kFps);
  std::vector<Track> tracks = {MakeTrack(0, kPlate, 0, 100, At(a), 100), MakeTrack(1, kPlate, 0, 100, At(b), 100)};
  for (int f = 100; f <= 130; ++f) merger.Merge(f, &tracks);
  EXPECT_FALSE(tracks[0].ended());
  EXPECT_TRUE(tracks[1].ended());
}

// enabled: false (the paper's): young duplicates are kept, old ones never merge, nothing is
// even marked close.
TEST(DuplicateMerger, DisabledDoesNothing) {
  const Eigen::Vector3d p(0.8, -0.8, 0.75), q = p + Eigen::Vector3d(0.01, 0.0, 0.0);
  DuplicateOptions o;
  o.enabled = false;
  DuplicateMerger merger(o, Classes(), kFps);
  std::vector<Track> tracks = {MakeTrack(0, kPlate, 0, 100, At(p), 100), MakeTrack(1, kPlate, 99, 100, At(q)),
                               MakeTrack(2, kPlate, 0, 100, At(q), 10)};
  for (int f = 100; f <= 200; ++f) merger.Merge(f, &tracks);
  ASSERT_EQ(tracks.size(), 3u);
  for (const Track& t : tracks) {
    EXPECT_FALSE(t.ended());
    EXPECT_EQ(t.close_to_id, -1);
  }
  EXPECT_EQ(merger.counts().deleted, 0);
  EXPECT_EQ(merger.counts().merged, 0);
}

}  // namespace
}  // namespace mvtrack
