// DetectVideo on videos written here with OpenCV: known boxes through a real codec,
// stride and frame ranges, resumption after an interruption (output equal to an
// uninterrupted run), a cut checkpoint line, a truncated video and corrupt frames.

#include <unistd.h>
#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "mvtrack/detection/detection_checkpoint.h"
#include "mvtrack/detection/video_detection.h"
#include "mvtrack/image/corrupt_video_test.h"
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
           ("mvtrack_video_det_" + std::to_string(::getpid()) +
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
  EXPECT_TRUE(r.unreadable_frames.empty());
  EXPECT_EQ(r.ends_early_at_frame, -1);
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

TEST_F(VideoDetectionTest, ACheckpointOfAnotherModelOrLetterboxIsRefusedUnlessRestarted) {
  Detector detector = MakeDetector();
  const auto out = dir_ / "out.yaml";
  VideoDetectionOptions stop = Options();
  stop.should_stop = [](int done) { return done == 4; };
  DetectVideo(video_, out, detector, stop);
  const std::string checkpoint = ReadFileToString(CheckpointPath(out));
  EXPECT_NE(checkpoint.find("fingerprint=" + DescribeOnnxModel(kTinyModel).fingerprint), std::string::npos);
  EXPECT_NE(checkpoint.find("letterbox=rect"), std::string::npos);
  EXPECT_NE(checkpoint.find("input=160x96"), std::string::npos);

  DetectionOptions square;
  square.letterbox = LetterboxMode::kSquare;
  square.checkpoint_interval_s = 0.0;
  Detector other(CreateOpenCvDnnBackend(kTinyModel), DescribeOnnxModel(kTinyModel), square);
  try {
    DetectVideo(video_, out, other, Options());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("letterbox=rect"), std::string::npos) << what;
    EXPECT_NE(what.find("letterbox=square"), std::string::npos) << what;
    EXPECT_NE(what.find("--force"), std::string::npos) << what;
  }
  EXPECT_EQ(ReadFileToString(CheckpointPath(out)), checkpoint);  // nothing lost
  EXPECT_FALSE(std::filesystem::exists(out));

  VideoDetectionOptions restart = Options();
  restart.restart = true;
  const VideoDetectionResult r = DetectVideo(video_, out, other, restart);
  EXPECT_EQ(r.frames_resumed, 0);
  EXPECT_EQ(r.frames_detected, kFrames);
  // The output names the model and what the frames ran at; a later run reads it back.
  EXPECT_NE(ReadFileToString(out).find("# mvtrack detect model: tiny_yolo_v8.onnx fingerprint="), std::string::npos);
  EXPECT_NE(ReadFileToString(out).find("letterbox=square"), std::string::npos);  // a static 160x96 export: its own size
  EXPECT_EQ(RecordedDetectionSettings(out), other.Record());
  EXPECT_EQ(RecordedDetectionSettings(video_), "");
}

TEST_F(VideoDetectionTest, TruncatedVideoKeepsTheFramesBeforeAndReportsTheRest) {
  const auto avi = dir_ / "video.cam2.data.avi";
  WriteVideo(avi, "MJPG");
  const std::string bytes = ReadFileToString(avi);
  std::ofstream(avi, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size() * 6 / 10);
  Detector detector = MakeDetector();
  const auto out = dir_ / "cam2.yaml";
  const VideoDetectionResult r = DetectVideo(avi, out, detector, Options());
  // The cut falls at 60 % of the bytes (18 of 30 equal-sized frames, give or take the header).
  ASSERT_GE(r.ends_early_at_frame, 15);
  ASSERT_LE(r.ends_early_at_frame, 18);
  const int cut = r.ends_early_at_frame;
  EXPECT_EQ(r.frames_in_video, kFrames);  // the stated length: every camera keeps the same count
  EXPECT_EQ(r.frames_detected, cut);
  ASSERT_EQ(r.unreadable_frames.size(), static_cast<size_t>(kFrames - cut));
  EXPECT_EQ(r.unreadable_frames.front(), cut);
  EXPECT_EQ(r.unreadable_frames.back(), kFrames - 1);
  // MJPG: every frame is a key frame; only the one the cut went through is damaged.
  EXPECT_EQ(r.damaged_frames, std::vector<int>{cut - 1});
  EXPECT_EQ(r.SkippedSummary(), fmt::format("{0} of 30 frames skipped: {1} could not be decoded ({2}-29), 1 "
                                            "decoded from damaged data ({3}); the video ends at frame {2}",
                                            kFrames - cut + 1, kFrames - cut, cut, cut - 1));
  ASSERT_EQ(r.detections.frames.size(), static_cast<size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f)
    EXPECT_EQ(r.detections.frames[f].size(), f < cut - 1 ? (HasBlue(f) ? 2u : 1u) : 0u) << f;
  // The file says why its last frames are empty, and reads back the same.
  const std::string text = ReadFileToString(out);
  EXPECT_EQ(text.rfind("# mvtrack detect: " + r.SkippedSummary() + " in video.cam2.data.avi; written as []\n", 0), 0u)
      << text.substr(0, 200);
  EXPECT_EQ(ReadTsdDetections(out).frames.size(), static_cast<size_t>(kFrames));
}

// Whole MPEG-4 samples overwritten with zeros (the mp4 sample table read here): FFmpeg fails
// those frames and decodes the rest. OpenCV's writer puts a key frame every 12 frames (0, 12,
// 24): 10-11 and 22-23 decode from the lost pictures' predecessors (objects where they were
// frames ago) and are dropped as well.
TEST_F(VideoDetectionTest, CorruptFramesInTheMiddleAreSkippedAndTheRestDetected) {
  const std::vector<int> corrupt = {7, 8, 9, 21};
  test::CorruptMp4Samples(video_, corrupt);
  Detector detector = MakeDetector();
  const auto out = dir_ / "corrupt.yaml";
  const VideoDetectionResult r = DetectVideo(video_, out, detector, Options());
  EXPECT_EQ(r.unreadable_frames, corrupt);
  EXPECT_EQ(r.damaged_frames, (std::vector<int>{10, 11, 22, 23}));
  EXPECT_EQ(r.ends_early_at_frame, -1);
  EXPECT_EQ(r.frames_in_video, kFrames);
  EXPECT_EQ(r.frames_detected, kFrames - 4);
  EXPECT_EQ(r.SkippedSummary(), "8 of 30 frames skipped: 4 could not be decoded (7-9, 21), 4 decoded from damaged "
                                "data (10-11, 22-23)");
  ASSERT_EQ(r.detections.frames.size(), static_cast<size_t>(kFrames));
  const std::vector<int> skipped = r.SkippedFrames();
  for (int f = 0; f < kFrames; ++f) {
    const auto& dets = r.detections.frames[f];
    if (std::find(skipped.begin(), skipped.end(), f) != skipped.end()) {
      EXPECT_TRUE(dets.empty()) << f;
      continue;
    }
    // Every other frame keeps its number and its exact boxes.
    ASSERT_EQ(dets.size(), HasBlue(f) ? 2u : 1u) << "frame " << f;
    for (const Detection& d : dets) {
      const cv::Point cell = d.class_id == r.detections.FindClass("salt/sugar") ? RedCell(f) : cv::Point(0, 2);
      EXPECT_NEAR(d.x_centre_px, (cell.x + 0.5) * kCellPx, 1.0) << "frame " << f;
      EXPECT_NEAR(d.y_centre_px, (cell.y + 0.5) * kCellPx, 1.0) << "frame " << f;
    }
  }
  EXPECT_EQ(ReadFileToString(out).rfind("# mvtrack detect: 8 of 30 frames skipped:", 0), 0u);
}

TEST_F(VideoDetectionTest, CorruptFramesResumeToTheSameOutput) {
  test::CorruptMp4Samples(video_, {12, 13});
  Detector detector = MakeDetector();
  const auto full = dir_ / "full.yaml";
  const VideoDetectionResult whole = DetectVideo(video_, full, detector, Options());
  const auto resumed = dir_ / "resumed.yaml";
  VideoDetectionOptions stop = Options();
  stop.should_stop = [](int done) { return done == 15; };  // past the corrupt frames
  EXPECT_TRUE(DetectVideo(video_, resumed, detector, stop).interrupted);
  const VideoDetectionResult second = DetectVideo(video_, resumed, detector, Options());
  EXPECT_EQ(second.frames_resumed, 15);
  EXPECT_EQ(second.unreadable_frames, (std::vector<int>{12, 13}));
  EXPECT_EQ(second.unreadable_frames, whole.unreadable_frames);
  EXPECT_EQ(ReadFileToString(resumed), ReadFileToString(full));
}

TEST_F(VideoDetectionTest, VideoWithoutAnyDecodableFrameIsRefused) {
  std::vector<int> all(kFrames);
  for (int f = 0; f < kFrames; ++f) all[f] = f;
  test::CorruptMp4Samples(video_, all);
  Detector detector = MakeDetector();
  const auto out = dir_ / "none.yaml";
  try {
    DetectVideo(video_, out, detector, Options());
    ADD_FAILURE() << "no error";
  } catch (const UnreadableVideoError& e) {
    EXPECT_EQ(std::string(e.what()), video_.string() + ": no frame could be decoded (the file says 30)");
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(FormatFrameRanges, RangesAndALimit) {
  EXPECT_EQ(FormatFrameRanges({}), "");
  EXPECT_EQ(FormatFrameRanges({3}), "3");
  EXPECT_EQ(FormatFrameRanges({3, 30, 31, 32, 59}), "3, 30-32, 59");
  EXPECT_EQ(FormatFrameRanges({1, 3, 5, 6, 7, 9}, 2), "1, 3, … (4 more frames)");
}

TEST_F(VideoDetectionTest, MissingVideoIsAFileError) {
  Detector detector = MakeDetector();
  EXPECT_THROW(DetectVideo(dir_ / "none.mp4", dir_ / "o.yaml", detector, Options()), FileError);
}

}  // namespace
}  // namespace mvtrack
