// Letterbox mapping, YOLO decoding of each layout, NMS, ONNX metadata, and the tiny
// test model (tests/data/tiny_yolo_v8.onnx, see scripts/make_test_model.py) end to end.

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "mvtrack/detection/detector.h"
#include "mvtrack/detection/letterbox.h"
#include "mvtrack/detection/onnx_model_info.h"
#include "mvtrack/detection/yolo_decode.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

const std::filesystem::path kTinyModel =
    std::filesystem::path(MVTRACK_SOURCE_DIR) / "tests/data/tiny_yolo_v8.onnx";

TEST(Letterbox, FitsAndPadsLikeUltralytics) {
  // 1920x1080 into 1280x1280: scale 2/3, 1280x720 image, 280 px of grey top and bottom.
  const LetterboxTransform t = ComputeLetterbox({1920, 1080}, {1280, 1280}, false);
  EXPECT_DOUBLE_EQ(t.scale, 2.0 / 3.0);
  EXPECT_EQ(t.resized_width_px, 1280);
  EXPECT_EQ(t.resized_height_px, 720);
  EXPECT_EQ(t.pad_top_px, 280);
  EXPECT_EQ(t.height_px, 1280);
  // Rectangular (dynamic model): padded only to a multiple of 32 -> 1280x736.
  const LetterboxTransform r = ComputeLetterbox({1920, 1080}, {1280, 1280}, true);
  EXPECT_EQ(r.width_px, 1280);
  EXPECT_EQ(r.height_px, 736);
  EXPECT_EQ(r.pad_top_px, 8);
  EXPECT_DOUBLE_EQ(r.XToOriginal(640.0), 960.0);
  EXPECT_DOUBLE_EQ(r.YToOriginal(8.0 + 360.0), 540.0);
}

TEST(Letterbox, ImageHasGreyBorderAndScaledContent) {
  cv::Mat img(100, 200, CV_8UC3, cv::Scalar(0, 0, 255));
  const LetterboxTransform t = ComputeLetterbox(img.size(), {160, 160}, false);
  const cv::Mat lb = ApplyLetterbox(img, t);
  ASSERT_EQ(lb.size(), cv::Size(160, 160));
  EXPECT_EQ(t.pad_top_px, 40);
  EXPECT_EQ(lb.at<cv::Vec3b>(10, 80), cv::Vec3b(114, 114, 114));
  EXPECT_EQ(lb.at<cv::Vec3b>(80, 80), cv::Vec3b(0, 0, 255));
}

YoloBox Box(int c, float x, float y, float w, float h, float conf) { return {c, x, y, w, h, conf}; }

TEST(Nms, SuppressesOverlapsPerClassOnly) {
  std::vector<YoloBox> boxes = {Box(0, 50, 50, 20, 20, 0.6f), Box(0, 52, 50, 20, 20, 0.9f),
                                Box(1, 51, 50, 20, 20, 0.5f), Box(0, 100, 100, 20, 20, 0.3f)};
  EXPECT_NEAR(BoxIou(boxes[0], boxes[1]), 18.0f * 20 / (800 - 18 * 20), 1e-6);
  const auto kept = NonMaxSuppression(boxes, 0.5f, 300, false);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_FLOAT_EQ(kept[0].confidence, 0.9f);
  EXPECT_EQ(kept[1].class_id, 1);
  EXPECT_FLOAT_EQ(kept[2].x_centre_px, 100.f);
  EXPECT_EQ(NonMaxSuppression(boxes, 0.5f, 300, true).size(), 2u);
  EXPECT_EQ(NonMaxSuppression(boxes, 0.5f, 1, false).size(), 1u);
  // IoU 0.818 stays when the threshold is above it.
  EXPECT_EQ(NonMaxSuppression(boxes, 0.85f, 300, false).size(), 4u);
}

TEST(Decode, V8LayoutTakesBestClassAboveThreshold) {
  // 64x64 input: 64 + 16 + 4 = 84 candidates, 2 classes.
  const int n = 84;
  int sizes[] = {1, 6, n};
  cv::Mat out(3, sizes, CV_32F, cv::Scalar(0));
  float* d = out.ptr<float>();
  d[0 * n + 5] = 10; d[1 * n + 5] = 20; d[2 * n + 5] = 4; d[3 * n + 5] = 6;
  d[4 * n + 5] = 0.3f; d[5 * n + 5] = 0.7f;
  d[4 * n + 9] = 0.1f;  // below threshold
  EXPECT_EQ(DetectYoloLayout({1, 6, n}, {64, 64}, 2, ""), YoloLayout::kV8);
  const auto boxes = DecodeYoloOutput(out, YoloLayout::kV8, {64, 64}, 0.2f);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].class_id, 1);
  EXPECT_FLOAT_EQ(boxes[0].confidence, 0.7f);
  EXPECT_FLOAT_EQ(boxes[0].x_centre_px, 10);
  EXPECT_FLOAT_EQ(boxes[0].height_px, 6);
}

TEST(Decode, V5LayoutMultipliesObjectness) {
  int sizes[] = {1, 20, 7};  // 20 candidates, 2 classes
  cv::Mat out(3, sizes, CV_32F, cv::Scalar(0));
  float* r = out.ptr<float>() + 7;  // row 1
  r[0] = 30; r[1] = 40; r[2] = 10; r[3] = 12; r[4] = 0.5f; r[5] = 0.2f; r[6] = 0.8f;
  EXPECT_EQ(DetectYoloLayout({1, 20, 7}, {64, 64}, 0, ""), YoloLayout::kV5);
  const auto boxes = DecodeYoloOutput(out, YoloLayout::kV5, {64, 64}, 0.2f);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].class_id, 1);
  EXPECT_FLOAT_EQ(boxes[0].confidence, 0.4f);
  EXPECT_FLOAT_EQ(boxes[0].y_centre_px, 40);
}

TEST(Decode, DflHeadDecodesDistancesAtTheAnchor) {
  // 64x64 input, 1 class: channels 64 + 1. One-hot-ish logits put all mass on bin k.
  const int n = 84;
  int sizes[] = {1, 65, n};
  cv::Mat out(3, sizes, CV_32F, cv::Scalar(-30));
  float* d = out.ptr<float>();
  const int i = 64 + 16 + 2;  // stride 32, cell (0, 0); 2x2 cells -> index 82 is row 1 col 0
  const int bins[4] = {1, 0, 3, 2};  // l, t, r, b in stride units
  for (int side = 0; side < 4; ++side) d[(side * 16 + bins[side]) * n + i] = 30;
  d[64 * n + i] = 2.0f;  // class logit -> sigmoid 0.8808
  EXPECT_EQ(DetectYoloLayout({1, 65, n}, {64, 64}, 1, ""), YoloLayout::kV8Dfl);
  const auto boxes = DecodeYoloOutput(out, YoloLayout::kV8Dfl, {64, 64}, 0.5f);
  ASSERT_EQ(boxes.size(), 1u);
  // anchor (0.5, 1.5) cells; x from 0.5-1 to 0.5+3 -> centre 1.5 cells = 48 px, w 4 cells.
  EXPECT_NEAR(boxes[0].x_centre_px, 48.f, 1e-3);
  EXPECT_NEAR(boxes[0].width_px, 128.f, 1e-3);
  EXPECT_NEAR(boxes[0].y_centre_px, 80.f, 1e-3);  // y from 1.5 - 0 to 1.5 + 2 cells
  EXPECT_NEAR(boxes[0].height_px, 64.f, 1e-3);
  EXPECT_NEAR(boxes[0].confidence, 1.f / (1.f + std::exp(-2.f)), 1e-6);
}

TEST(Decode, EndToEndRowsAreBoxesWithoutNms) {
  // [1, 300, 6]: x1 y1 x2 y2 score class; not v5 (that has 3 boxes per anchor cell).
  int sizes[] = {1, 300, 6};
  cv::Mat out(3, sizes, CV_32F, cv::Scalar(0));
  float* d = out.ptr<float>();
  const float rows[3][6] = {{10, 20, 30, 60, 0.9f, 2}, {12, 20, 30, 60, 0.8f, 2}, {0, 0, 5, 5, 0.1f, 0}};
  std::copy(&rows[0][0], &rows[0][0] + 18, d);
  EXPECT_EQ(DetectYoloLayout({1, 300, 6}, {640, 640}, 3, ""), YoloLayout::kEndToEnd);
  EXPECT_EQ(DetectYoloLayout({1, 25200, 6}, {640, 640}, 1, ""), YoloLayout::kV5);  // 3 x 8400
  EXPECT_FALSE(YoloLayoutNeedsNms(YoloLayout::kEndToEnd));
  const auto boxes = DecodeYoloOutput(out, YoloLayout::kEndToEnd, {640, 640}, 0.2f);
  ASSERT_EQ(boxes.size(), 2u);  // overlapping boxes of one class both stay: no NMS
  EXPECT_EQ(boxes[0].class_id, 2);
  EXPECT_FLOAT_EQ(boxes[0].x_centre_px, 20.f);
  EXPECT_FLOAT_EQ(boxes[0].height_px, 40.f);
  EXPECT_FLOAT_EQ(boxes[1].confidence, 0.8f);
}

TEST(Decode, EndToEndRawHeadSelectsTopKAnchorsThenPairs) {
  // 64x64 input, 84 anchors, 2 classes; distances in strides. top_k 2: the two anchors with
  // the best scores, then the best two (anchor, class) pairs, one anchor twice.
  const int n = 84;
  int sizes[] = {1, 6, n};
  cv::Mat out(3, sizes, CV_32F, cv::Scalar(-10));
  float* d = out.ptr<float>();
  for (int side = 0; side < 4; ++side)
    for (int i = 0; i < n; ++i) d[side * n + i] = 1.f;
  d[4 * n + 0] = 3.f; d[5 * n + 0] = 2.5f;  // anchor 0: both classes high
  d[4 * n + 70] = 2.f;                       // anchor 70 (stride 16): third-best pair
  d[5 * n + 82] = 0.f;                       // below the others
  const auto boxes = DecodeYoloOutput(out, YoloLayout::kDistTopK, {64, 64}, 0.2f, 2);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0].class_id, 0);
  EXPECT_EQ(boxes[1].class_id, 1);
  EXPECT_FLOAT_EQ(boxes[1].x_centre_px, 4.f);  // anchor (0.5, 0.5) of stride 8, 1 stride each side
  EXPECT_FLOAT_EQ(boxes[1].width_px, 16.f);
  EXPECT_NEAR(boxes[0].confidence, 1.f / (1.f + std::exp(-3.f)), 1e-6);
  EXPECT_EQ(DecodeYoloOutput(out, YoloLayout::kDistTopK, {64, 64}, 0.2f, 3).size(), 3u);
}

TEST(Decode, ShapeThatFitsTwoLayoutsNeedsNamesOrALayout) {
  // 67 channels: v8 with 63 classes or the raw DFL head with 3.
  EXPECT_THROW(DetectYoloLayout({1, 67, 84}, {64, 64}, 0, ""), AmbiguousLayoutError);
  EXPECT_EQ(DetectYoloLayout({1, 67, 84}, {64, 64}, 3, ""), YoloLayout::kV8Dfl);
  EXPECT_EQ(DetectYoloLayout({1, 67, 84}, {64, 64}, 63, ""), YoloLayout::kV8);
  EXPECT_EQ(DetectYoloLayout({1, 67, 84}, {64, 64}, 0, "v8"), YoloLayout::kV8);
  EXPECT_EQ(DetectYoloLayout({1, 20, 84}, {64, 64}, 0, ""), YoloLayout::kV8);  // < 65: only v8
  EXPECT_THROW(DetectYoloLayout({1, 60, 84}, {64, 64}, 0, "v8-dfl"), DataError);  // no class channels
  EXPECT_THROW(DetectYoloLayout({1, 67, 84}, {64, 64}, 0, "yolo"), DataError);
}

TEST(Decode, RejectsShapesNoLayoutExplains) {
  EXPECT_THROW(DetectYoloLayout({1, 6, 100}, {64, 64}, 2, ""), DataError);
  EXPECT_THROW(DetectYoloLayout({1, 7, 84}, {64, 64}, 2, ""), DataError);
  EXPECT_THROW(DetectYoloLayout({6, 84}, {64, 64}, 2, ""), DataError);
}

TEST(Names, ParsesUltralyticsDict) {
  const auto names = ParseUltralyticsNames("{1: \"utensil-spoon, salad\", 0: 'person'}", "m");
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "person");
  EXPECT_EQ(names[1], "utensil-spoon, salad");
  EXPECT_THROW(ParseUltralyticsNames("{0: 'a', 2: 'b'}", "m"), ParseError);
  EXPECT_THROW(ParseUltralyticsNames("[a, b]", "m"), ParseError);
  EXPECT_THROW(ParseUltralyticsNames("{0: 'a' 1: 'b'}", "m"), ParseError);
}

TEST(OnnxInfo, ReadsMetadataAndStaticInputOfTheTestModel) {
  const OnnxModelInfo info = ReadOnnxModelInfo(kTinyModel);
  EXPECT_EQ(info.metadata.at("names"), "{0: 'sugar', 1: 'cup-coffee'}");
  ASSERT_EQ(info.input_shape, (std::vector<long long>{1, 3, 96, 160}));
  EXPECT_TRUE(info.HasStaticInputSize());
  EXPECT_THROW(ParseOnnxModelInfo(std::string("\x0a\x05" "ab", 4), "x"), ParseError);
}

// A frame of `size` (multiple of the 160x96 model input by `scale_up`) with solid cells.
struct Cell { int row, col; cv::Scalar bgr; };
cv::Mat CellFrame(cv::Size size, double cell_px, const std::vector<Cell>& cells) {
  cv::Mat img(size, CV_8UC3, cv::Scalar(0, 0, 0));
  for (const Cell& c : cells)
    img(cv::Rect(static_cast<int>(c.col * cell_px), static_cast<int>(c.row * cell_px),
                 static_cast<int>(cell_px), static_cast<int>(cell_px))).setTo(c.bgr);
  return img;
}

TEST(Detector, TinyModelGivesTheKnownBoxesInOriginalPixels) {
  ModelDescription model = DescribeOnnxModel(kTinyModel);
  ASSERT_EQ(model.class_names, (std::vector<std::string>{"sugar", "cup-coffee"}));
  ASSERT_EQ(model.static_input_size, cv::Size(160, 96));
  Detector detector(CreateOpenCvDnnBackend(kTinyModel), model, DetectionOptions{});
  // 320x192 -> scale 0.5 without padding; bilinear halving keeps solid 64 px cells exact.
  // Red cell -> class 0, 32 px box -> 64 px. Blue + G=128 -> class 1, w = 32 + 64 * 128/255.
  const cv::Mat frame = CellFrame({320, 192}, 64, {{0, 1, cv::Scalar(0, 0, 255)},
                                                   {2, 4, cv::Scalar(255, 128, 0)}});
  const auto dets = detector.Detect(frame);
  EXPECT_EQ(detector.layout(), YoloLayout::kV8);
  ASSERT_EQ(dets.size(), 2u);
  EXPECT_EQ(dets[0].class_id, 0);
  EXPECT_NEAR(dets[0].confidence, 1.0, 1e-5);
  EXPECT_NEAR(dets[0].x_centre_px, 96.0, 1e-3);
  EXPECT_NEAR(dets[0].y_centre_px, 32.0, 1e-3);
  EXPECT_NEAR(dets[0].width_px, 64.0, 1e-3);
  EXPECT_NEAR(dets[0].height_px, 64.0, 1e-3);
  EXPECT_EQ(dets[1].class_id, 1);
  EXPECT_NEAR(dets[1].confidence, 1.0, 1e-5);
  // Centre (288, 160), clipped to the 320x192 image on the right and bottom.
  const double half = (32.0 + 64.0 * 128.0 / 255.0) / 0.5 / 2.0;
  EXPECT_NEAR(dets[1].x_centre_px - dets[1].width_px / 2, 288.0 - half, 1e-3);
  EXPECT_NEAR(dets[1].x_centre_px + dets[1].width_px / 2, 320.0, 1e-3);
  EXPECT_NEAR(dets[1].y_centre_px - dets[1].height_px / 2, 160.0 - half, 1e-3);
  EXPECT_NEAR(dets[1].y_centre_px + dets[1].height_px / 2, 192.0, 1e-3);
}

}  // namespace
}  // namespace mvtrack
