// DetectVideo on videos written here with OpenCV: known boxes through a real codec,
// stride and frame ranges, resumption after an interruption (output equal to an
// uninterrupted run), a cut checkpoint line, and a truncated video.

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "mvtrack/detection/detection_checkpoint.h"
#include "mvtrack/detection/video_detection.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

const std::filesystem::path kTinyModel =
    std::filesystem::path(MVTRACK_SOURCE_DIR) / "tests/data/tiny_yolo_v8.onnx";
constexpr int kFrames = 30;
constexpr int kCellPx = 64;  // 320x192 frames, halved to the 160x96 model input

// Frame f: a red cell (class 0) walking over the 5x3 grid; on even frames also a blue
// cell (class 1) at row 2, column 0 unless the red one is there.
cv::Point RedCell(int f) { return {f % 5, (f / 5) % 3}; }
bool HasBlue(int f) { return f % 2 == 0 && RedCell(f) != cv::Point(0, 2); }

cv::Mat Frame(int f) {
  cv::Mat img(192, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Point c = RedCell(f);
  img(cv::Rect(c.x * kCellPx, c.y * kCellPx, kCellPx, kCellPx)).setTo(cv::Scalar(0, 0, 255));
  if (HasBlue(f)) img(cv::Rect(0, 2 * kCellPx, kCellPx, kCellPx)).setTo(cv::Scalar(255, 0, 0));
  return img;
}

void WriteVideo(const std::filesystem::path& path, const char* fourcc) {
  cv::VideoWriter writer(path.string(), cv::CAP_FFMPEG,
                         cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), 30.0,
                         cv::Size(320, 192));
  ASSERT_TRUE(writer.isOpened()) << path;
  for (int f = 0; f < kFrames; ++f) writer.write(Frame(f));
}

class VideoDetectionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mvtrack_video_det_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    video_ = dir_ / "video.cam1.data.mp4";
    WriteVideo(video_, "mp4v");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  Detector MakeDetector() {
    DetectionOptions options;
    options.checkpoint_interval_s = 0.0;
    return Detector(CreateOpenCvDnnBackend(kTinyModel), DescribeOnnxModel(kTinyModel), options);
  }
  VideoDetectionOptions Options() {
    VideoDetectionOptions o;
    o.checkpoint_interval_s = 0.0;
    o.output_class_names = MergedClassNames({"sugar", "cup-coffee"}, BuiltinTsdConfig().scene);
    return o;
  }

  std::filesystem::path dir_, video_;
};

TEST_F(VideoDetectionTest, FindsTheKnownBoxesInEveryFrame) {
  Detector detector = MakeDetector();
  const auto out = dir_ / "s001t01.mocap.objecttracking.cam1.yolodetections.yaml";
  const VideoDetectionResult r = DetectVideo(video_, out, detector, Options());
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(CheckpointPath(out)));
  EXPECT_EQ(r.frames_in_video, kFrames);
  EXPECT_EQ(r.frames_detected, kFrames);
  EXPECT_EQ(r.broken_at_frame, -1);
  ASSERT_EQ(r.detections.frames.size(), static_cast<size_t>(kFrames));
  // The rig config merges sugar into salt/sugar.
  const int red = r.detections.FindClass("salt/sugar");
  const int blue = r.detections.FindClass("cup-coffee");
  ASSERT_GE(red, 0);
  ASSERT_GE(blue, 0);
  for (int f = 0; f < kFrames; ++f) {
    const auto& dets = r.detections.frames[f];
    ASSERT_EQ(dets.size(), HasBlue(f) ? 2u : 1u) << "frame " << f;
    for (const Detection& d : dets) {
      const bool is_red = d.class_id == red;
      const cv::Point cell = is_red ? RedCell(f) : cv::Point(0, 2);
      // Codec noise moves the cell means by a few grey levels: within a pixel.
      EXPECT_NEAR(d.x_centre_px, (cell.x + 0.5) * kCellPx, 1.0) << "frame " << f;
      EXPECT_NEAR(d.y_centre_px, (cell.y + 0.5) * kCellPx, 1.0) << "frame " << f;
      EXPECT_NEAR(d.width_px, kCellPx, 1.0) << "frame " << f;
      EXPECT_NEAR(d.height_px, kCellPx, 1.0) << "frame " << f;
      EXPECT_GT(d.confidence, 0.95);
    }
  }
}

TEST_F(VideoDetectionTest, StrideAndFrameRange) {
  Detector detector = MakeDetector();
  VideoDetectionOptions o = Options();
  o.frame_stride = 3;
  o.first_frame = 5;
  o.end_frame = 20;
  const VideoDetectionResult r = DetectVideo(video_, dir_ / "out.yaml", detector, o);
  ASSERT_EQ(r.detections.frames.size(), 20u);
  EXPECT_EQ(r.frames_detected, 5);  // 5, 8, 11, 14, 17
  for (int f = 0; f < 20; ++f) {
    const bool detected = f >= 5 && (f - 5) % 3 == 0;
    EXPECT_EQ(r.detections.frames[f].empty(), !detected) << "frame " << f;
  }
}

TEST_F(VideoDetectionTest, InterruptedRunResumesToTheSameOutput) {
  Detector detector = MakeDetector();
  const auto full = dir_ / "full.yaml";
  DetectVideo(video_, full, detector, Options());

  const auto resumed = dir_ / "resumed.yaml";
  VideoDetectionOptions stop = Options();
  stop.should_stop = [](int done) { return done == 11; };
  const VideoDetectionResult first = DetectVideo(video_, resumed, detector, stop);
  EXPECT_TRUE(first.interrupted);
  EXPECT_FALSE(std::filesystem::exists(resumed));
  ASSERT_TRUE(std::filesystem::exists(CheckpointPath(resumed)));
  // A crash mid-write leaves a cut last line: drop its last bytes.
  std::string text = ReadFileToString(CheckpointPath(resumed));
  text.resize(text.size() - 7);
  std::ofstream(CheckpointPath(resumed), std::ios::trunc) << text;

  const VideoDetectionResult second = DetectVideo(video_, resumed, detector, Options());
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.frames_resumed, 10);  // the 11th record was cut
  EXPECT_EQ(second.frames_detected, kFrames - 10);
  EXPECT_EQ(ReadFileToString(resumed), ReadFileToString(full));
  EXPECT_FALSE(std::filesystem::exists(CheckpointPath(resumed)));
}

TEST_F(VideoDetectionTest, CheckpointOfOtherSettingsIsNotReused) {
  Detector detector = MakeDetector();
  const auto out = dir_ / "out.yaml";
  VideoDetectionOptions stop = Options();
  stop.should_stop = [](int done) { return done == 4; };
  DetectVideo(video_, out, detector, stop);
  VideoDetectionOptions strided = Options();
  strided.frame_stride = 2;
  const VideoDetectionResult r = DetectVideo(video_, out, detector, strided);
  EXPECT_EQ(r.frames_resumed, 0);
  EXPECT_EQ(r.frames_detected, kFrames / 2);
}

TEST_F(VideoDetectionTest, TruncatedVideoReportsTheFrameAndKeepsTheOnesBefore) {
  const auto avi = dir_ / "video.cam2.data.avi";
  WriteVideo(avi, "MJPG");
  const std::string bytes = ReadFileToString(avi);
  std::ofstream(avi, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size() * 6 / 10);
  Detector detector = MakeDetector();
  const auto out = dir_ / "cam2.yaml";
  const VideoDetectionResult r = DetectVideo(avi, out, detector, Options());
  ASSERT_GT(r.broken_at_frame, 5);
  ASSERT_LT(r.broken_at_frame, kFrames);
  EXPECT_NE(r.broken_reason.find(std::to_string(r.broken_at_frame)), std::string::npos);
  EXPECT_EQ(r.detections.frames.size(), static_cast<size_t>(r.broken_at_frame));
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST_F(VideoDetectionTest, MissingVideoIsAFileError) {
  Detector detector = MakeDetector();
  EXPECT_THROW(DetectVideo(dir_ / "none.mp4", dir_ / "o.yaml", detector, Options()), FileError);
}

}  // namespace
}  // namespace mvtrack
