// FrameSource on rendered videos: frames decoded at the requested index (reading on and
// seeking), and a video with corrupt frames: a placeholder for those, the others still served
// at the right index.

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "mvtrack/image/corrupt_video_test.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/simulation/video_renderer.h"
#include "mvtrack/ui/frame_source.h"
#include "mvtrack/ui/web_server.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// A plate sliding 2 cm per frame across the view of one camera: every frame differs.
SimulatedTrial SlidingPlateTrial(int num_frames) {
  SimulatedTrial t;
  t.num_frames = num_frames;
  t.cameras.emplace_back("front", Intrinsics::Tsd(), WorldFromCamFromTsd({0.0, -3.0, 1.5, 0.0, -0.2, 0.0}));
  t.scene.cameras = t.cameras;
  t.scene.start_surface = {"counter", Eigen::Vector2d(2.0, 2.0), Eigen::Vector2d(3.0, 2.5), 0.9, Eigen::Vector2d(-1, 0)};
  t.scene.end_surface = {"table", Eigen::Vector2d(-0.5, -0.4), Eigen::Vector2d(0.5, 0.4), 0.735, Eigen::Vector2d(0, -1)};
  SimulatedObject plate;
  plate.class_name = "plate";
  plate.size_m = Eigen::Vector3d(0.1, 0.1, 0.03);
  t.scene.objects.push_back(plate);
  t.motion.num_frames = num_frames;
  t.motion.num_objects = 1;
  for (int f = 0; f < num_frames; ++f) {
    t.motion.object_positions.emplace_back(-0.4 + 0.02 * f, 0.0, 0.75);
    t.motion.person_xy.emplace_back(5.0, 5.0);
  }
  return t;
}

double MeanAbsDifference(const ImageBgr8& a, const ImageBgr8& b) {
  EXPECT_EQ(a.bgr.size(), b.bgr.size());
  double sum = 0.0;
  for (size_t i = 0; i < a.bgr.size() && i < b.bgr.size(); ++i) sum += std::abs(a.bgr[i] - b.bgr[i]);
  return sum / static_cast<double>(a.bgr.size());
}

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mvtrack_frames_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Renders the sliding plate's 40 frames as the `front` camera's video.
class RenderedVideo {
 public:
  explicit RenderedVideo(const std::string& name)
      : trial_(SlidingPlateTrial(40)), renderer_(trial_, SyntheticClassColours(BuiltinTsdConfig().scene), {}) {
    layout_.dir = TempDir(name);
    layout_.prefix = "s001t01";
    RenderSimulatedVideos(trial_, SyntheticClassColours(BuiltinTsdConfig().scene), layout_, VideoRenderOptions{});
  }
  ~RenderedVideo() { std::filesystem::remove_all(layout_.dir); }
  std::filesystem::path path() const { return layout_.VideoPath("front"); }
  // True when `decoded` is closer to the render of frame f than to those of f - 1 and f + 1.
  bool IsFrame(const ImageBgr8& decoded, int f) const {
    const double same = MeanAbsDifference(decoded, renderer_.Render(0, f));
    for (const int other : {f - 1, f + 1})
      if (other >= 0 && other < 40 && MeanAbsDifference(decoded, renderer_.Render(0, other)) <= same) return false;
    return true;
  }

 private:
  SimulatedTrial trial_;
  SimulatedVideoRenderer renderer_;
  TrialFiles layout_;
};

TEST(FrameSourceTest, DecodesTheRenderedVideoAtTheRequestedFrame) {
  const RenderedVideo video("frames");
  FrameSource source(video.path(), FrameSourceOptions{});
  EXPECT_TRUE(source.is_video());
  EXPECT_EQ(source.num_frames(), 40);
  EXPECT_EQ(source.width(), 640);
  // Playback order reads on without seeking; jumps back (and far ahead) seek.
  for (int f = 0; f < 10; ++f) source.Decode(f);
  EXPECT_EQ(source.stats().seeks, 0);
  for (const int f : {30, 4, 5, 6, 21, 39, 0, 17}) EXPECT_TRUE(video.IsFrame(source.Decode(f), f)) << "asked " << f;
  // Back to 4 and back to 0 seek; 30, 21, 39 and 17 lie within max_forward_skip ahead.
  EXPECT_EQ(source.stats().seeks, 2);
  EXPECT_THROW(source.Decode(40), NotFoundError);
  EXPECT_THROW(source.Decode(-1), NotFoundError);
  // JPEGs are cached.
  const std::string jpeg = source.Jpeg(12);
  ASSERT_GT(jpeg.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[1]), 0xD8);
  EXPECT_EQ(source.Jpeg(12), jpeg);
  EXPECT_EQ(source.stats().cache_hits, 1);
  EXPECT_EQ(source.stats().unreadable, 0);
}

// Frames 20 and 21 zeroed in the file (key frames at 0, 12, 24, 36: 22 and 23 decode from
// older pictures, smudged, and are not compared).
TEST(FrameSourceTest, CorruptFramesAreAPlaceholderAndTheOthersStillComeAtTheirIndex) {
  const RenderedVideo video("corrupt");
  test::CorruptMp4Samples(video.path(), {20, 21});
  FrameSource source(video.path(), FrameSourceOptions{});
  EXPECT_EQ(source.num_frames(), 40);
  const auto readable = [](int f) { return f < 20 || f >= 24; };
  // Playback reads on across the damage without losing count.
  for (int f = 0; f < 40; ++f) {
    if (f == 20 || f == 21) {
      try {
        source.Decode(f);
        ADD_FAILURE() << "frame " << f << " decoded";
      } catch (const FileError& e) {
        EXPECT_EQ(std::string(e.what()), video.path().string() + ": frame " + std::to_string(f) +
                                             " cannot be decoded (corrupt or missing in the file)");
      }
      continue;
    }
    const ImageBgr8 decoded = source.Decode(f);
    if (readable(f)) {
      EXPECT_TRUE(video.IsFrame(decoded, f)) << "playback, frame " << f;
    }
  }
  EXPECT_EQ(source.stats().seeks, 0);
  // Jumps, back and forth across the damage, into it and right after it.
  for (const int f : {25, 19, 30, 24, 0, 26, 39, 18, 27}) EXPECT_TRUE(video.IsFrame(source.Decode(f), f)) << "jump to " << f;
  EXPECT_THROW(source.Decode(21), FileError);
  EXPECT_TRUE(video.IsFrame(source.Decode(24), 24));
  EXPECT_THROW(source.Decode(20), FileError);
  EXPECT_TRUE(video.IsFrame(source.Decode(28), 28));
  // The page gets a picture that says so, logged and counted once per frame; the frames
  // around it are real pictures.
  const std::string placeholder = source.Jpeg(21);
  EXPECT_EQ(placeholder, source.PlaceholderJpeg("frame 21: cannot be decoded"));
  EXPECT_EQ(static_cast<unsigned char>(placeholder[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(placeholder[1]), 0xD8);
  EXPECT_EQ(source.Jpeg(21), placeholder);  // cached
  EXPECT_NE(source.Jpeg(19), placeholder);
  EXPECT_NE(source.Jpeg(24), placeholder);
  EXPECT_EQ(source.Jpeg(20), source.PlaceholderJpeg("frame 20: cannot be decoded"));
  EXPECT_EQ(source.unreadable_frames(), (std::vector<int>{21, 20}));
  EXPECT_EQ(source.stats().unreadable, 2);
  EXPECT_THROW(source.Jpeg(40), NotFoundError);
}

}  // namespace
}  // namespace mvtrack
