// Unmodified ultralytics exports (tests/data/ultralytics{83,84}_*.onnx, made by
// scripts/ultralytics_graphs.py with ultralytics' module tree, forward code and export
// settings per release) load through the in-memory rewrite, and mvtrack's boxes equal the
// reference decode computed there in torch (ultralytics' NMS or end-to-end selection) on
// tests/data/ultralytics_input.ppm. Also: the layout refusals.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "mvtrack/detection/detector.h"
#include "mvtrack/detection/onnx_graph_rewrite.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

const std::filesystem::path kData = std::filesystem::path(MVTRACK_SOURCE_DIR) / "tests/data";
const std::vector<std::string> kNames = {"sugar", "cup-coffee", "plate-dinner"};

struct RefBox {
  int class_id;
  double conf, x1, y1, x2, y2;
};

std::vector<RefBox> ReadReference(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<RefBox> boxes;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    RefBox b{};
    s >> b.class_id >> b.conf >> b.x1 >> b.y1 >> b.x2 >> b.y2;
    boxes.push_back(b);
  }
  return boxes;
}

double MaxCornerError(const RefBox& r, const FrameDetection& d) {
  const double x1 = d.x_centre_px - d.width_px / 2, x2 = d.x_centre_px + d.width_px / 2;
  const double y1 = d.y_centre_px - d.height_px / 2, y2 = d.y_centre_px + d.height_px / 2;
  return std::max({std::abs(x1 - r.x1), std::abs(y1 - r.y1), std::abs(x2 - r.x2), std::abs(y2 - r.y2)});
}

// mvtrack's detections on `image_path` equal the reference: same count, each reference box
// has a box of its class within 0.1 px (corners) and 1e-3 (confidence). `network_input` is the
// letterbox the frame must run at ("rect 640x384").
void ExpectBoxesMatchReference(const std::filesystem::path& model_path, const std::filesystem::path& image_path,
                               const std::filesystem::path& ref_path, const std::string& network_input,
                               size_t num_names = kNames.size(), LetterboxMode letterbox = LetterboxMode::kRect) {
  const ModelDescription model = DescribeOnnxModel(model_path);
  if (num_names == kNames.size()) {
    EXPECT_EQ(model.class_names, kNames);
  }
  EXPECT_EQ(model.class_names.size(), num_names);
  DetectionOptions options;  // conf 0.2, IoU 0.7, 300 detections: the reference's settings
  options.letterbox = letterbox;
  Detector detector(CreateOpenCvDnnBackend(model_path), model, options);
  const cv::Mat image = cv::imread(image_path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << image_path;
  const std::vector<FrameDetection> dets = detector.Detect(image);
  EXPECT_EQ(detector.InputDescription(image.size()), network_input);
  const std::vector<RefBox> ref = ReadReference(ref_path);
  ASSERT_GE(ref.size(), 10u);
  EXPECT_EQ(dets.size(), ref.size());  // none extra, none missing
  std::vector<bool> used(dets.size(), false);
  double worst_px = 0.0, worst_conf = 0.0;
  for (const RefBox& r : ref) {
    int best = -1;
    for (size_t i = 0; i < dets.size(); ++i) {
      if (used[i] || dets[i].class_id != r.class_id) continue;
      if (best < 0 || MaxCornerError(r, dets[i]) < MaxCornerError(r, dets[best])) best = static_cast<int>(i);
    }
    ASSERT_GE(best, 0) << "no mvtrack box of class " << r.class_id << " for reference conf " << r.conf;
    used[best] = true;
    worst_px = std::max(worst_px, MaxCornerError(r, dets[best]));
    worst_conf = std::max(worst_conf, std::abs(dets[best].confidence - r.conf));
  }
  EXPECT_LT(worst_px, 0.1);
  EXPECT_LT(worst_conf, 1e-3);
  std::cout << model_path.filename().string() << ": " << ref.size() << " boxes, max corner difference "
            << worst_px << " px, max conf difference " << worst_conf << "\n";
}

struct ExportCase {
  std::string name;
  std::string head_hint;
  bool joined;           // 8.4: box and class logits concatenated apart
  int attention_scales;  // C2PSA (and YOLO26's attention C3k2) blocks
};

void PrintTo(const ExportCase& c, std::ostream* os) { *os << c.name; }

class UltralyticsExport : public ::testing::TestWithParam<ExportCase> {};

TEST_P(UltralyticsExport, LoadsAndMatchesTheReferenceDecode) {
  const ExportCase& c = GetParam();
  const std::filesystem::path model_path = kData / (c.name + ".onnx");
  std::string rewritten;
  const OnnxRewriteReport report =
      RewriteOnnxForOpenCv(ReadFileToString(model_path), model_path.string(), &rewritten);
  EXPECT_TRUE(report.cut_before_decode) << report.Summary();
  EXPECT_EQ(report.HeadHint(), c.head_hint);
  EXPECT_EQ(report.box_logits_joined, c.joined);
  EXPECT_EQ(report.attention_scales_folded, c.attention_scales);
  EXPECT_GT(report.identities_inlined, 10);  // untrained BN: all-zero biases, deduplicated
  EXPECT_GT(report.splits_rewritten, 0);
  EXPECT_NE(rewritten.find("Ultralytics"), std::string::npos);  // the metadata stays

  ExpectBoxesMatchReference(model_path, kData / "ultralytics_input.ppm", kData / (c.name + ".ref.txt"),
                            "rect 128x128");
}

INSTANTIATE_TEST_SUITE_P(
    Versions, UltralyticsExport,
    ::testing::Values(ExportCase{"ultralytics83_yolov8", "dfl", false, 0},
                      ExportCase{"ultralytics83_yolo11", "dfl", false, 1},
                      ExportCase{"ultralytics84_yolov8", "dfl", true, 0},
                      ExportCase{"ultralytics84_yolo11", "dfl", true, 1},
                      ExportCase{"ultralytics84_yolo26", "dist-e2e", true, 2}),
    [](const auto& test) { return test.param.name; });

// The same at ultralytics' n-scale width and 640 px (two attention heads in C2PSA), from
// `scripts/ultralytics_graphs.py --bench --out DIR` (36 MB, not committed): lookalikes of the
// releases' graphs with 29 classes.
TEST(UltralyticsExport, FullWidthExportsMatchTheirReference) {
  const char* dir = std::getenv("MVTRACK_ULTRALYTICS_BENCH_MODELS");
  if (!dir) GTEST_SKIP() << "set MVTRACK_ULTRALYTICS_BENCH_MODELS (scripts/ultralytics_graphs.py --bench)";
  const std::filesystem::path d(dir);
  for (const char* name : {"ultralytics83_yolov8n_640", "ultralytics84_yolo11n_640", "ultralytics84_yolo26n_640"}) {
    const std::filesystem::path model = d / (std::string(name) + ".onnx");
    ExpectBoxesMatchReference(model, d / "ultralytics_input_640.ppm", d / (std::string(name) + ".ref.txt"),
                              "rect 640x640", DescribeOnnxModel(model).class_names.size());
  }
}

// Genuine exports of the ultralytics package and its own predictor's boxes
// (../shared/data/ultralytics, README there): a 640x640 input, and a whole 1280x720 frame with
// the predictor's rectangular letterbox (640x384), which mvtrack reproduces by running the
// static 640x640 graph at 640x384.
std::filesystem::path UltralyticsDataDir() {
  if (const char* dir = std::getenv("MVTRACK_ULTRALYTICS_DATA")) return dir;
  return std::filesystem::path(MVTRACK_SOURCE_DIR) / "../shared/data/ultralytics";
}

class GenuineExport : public ::testing::TestWithParam<std::string> {};

TEST_P(GenuineExport, SquareInputMatchesUltralyticsPredictor) {
  const std::filesystem::path d = UltralyticsDataDir();
  const std::filesystem::path model = d / (GetParam() + ".onnx");
  if (!std::filesystem::exists(model)) GTEST_SKIP() << "no " << model << " (the shared data is not beside the clone)";
  ExpectBoxesMatchReference(model, d / "ultralytics_input_640.ppm", d / (GetParam() + ".ref.txt"), "rect 640x640",
                            29);
  ExpectBoxesMatchReference(model, d / "ultralytics_input_640.ppm", d / (GetParam() + ".ref.txt"),
                            "square 640x640", 29, LetterboxMode::kSquare);
}

TEST_P(GenuineExport, WholeFrameWithTheRectLetterboxMatchesUltralyticsPredictor) {
  const std::filesystem::path d = UltralyticsDataDir();
  const std::filesystem::path model = d / (GetParam() + ".onnx");
  if (!std::filesystem::exists(model)) GTEST_SKIP() << "no " << model << " (the shared data is not beside the clone)";
  ExpectBoxesMatchReference(model, d / "ultralytics_input_1280x720.ppm", d / (GetParam() + ".rect1280x720.ref.txt"),
                            "rect 640x384", 29);
}

INSTANTIATE_TEST_SUITE_P(Ultralytics83, GenuineExport,
                         ::testing::Values("ultralytics83_yolov8n_640", "ultralytics83_yolo11n_640"),
                         [](const auto& test) { return test.param; });

TEST(OnnxRewrite, ResizesTheInputAndTheAttentionReshapesThatBakeItsGrid) {
  // YOLO11's C2PSA views q, k, v as [1, heads, dims, H*W] and back as [1, C, H, W] with the
  // export's grid as constants; YOLOv8 has no such reshape.
  for (const auto& [name, reshapes] : {std::pair{"ultralytics83_yolo11", 3}, std::pair{"ultralytics83_yolov8", 0}}) {
    const std::filesystem::path path = kData / (std::string(name) + ".onnx");
    const OnnxRewriteReport report = RewriteOnnxForOpenCv(ReadFileToString(path), path.string(), nullptr, 128, 96);
    EXPECT_EQ(report.input_width_from, 128) << name;
    EXPECT_EQ(report.input_height_from, 128) << name;
    EXPECT_EQ(report.input_height, 96) << name;
    EXPECT_EQ(report.reshapes_resized, reshapes) << name;
    EXPECT_NE(report.Summary().find("input 128x128 -> 128x96"), std::string::npos) << report.Summary();
  }
}

TEST(RectLetterbox, EveryReleasesGraphRunsAtTheRectSize) {
  // YOLO11's and YOLO26's attention reshapes follow the input; none falls back to square.
  for (const char* name : {"ultralytics83_yolov8", "ultralytics83_yolo11", "ultralytics84_yolov8", "ultralytics84_yolo11",
                           "ultralytics84_yolo26"}) {
    const std::filesystem::path path = kData / (std::string(name) + ".onnx");
    Detector detector(CreateOpenCvDnnBackend(path), DescribeOnnxModel(path), DetectionOptions{});
    const cv::Mat frame(720, 1280, CV_8UC3, cv::Scalar(90, 120, 150));
    detector.Detect(frame);
    EXPECT_EQ(detector.InputDescription(frame.size()), "rect 128x96") << name;
  }
}

// A backend that cannot run another input size than the export's.
class FixedSizeBackend : public DetectorBackend {
 public:
  explicit FixedSizeBackend(std::unique_ptr<DetectorBackend> inner) : inner_(std::move(inner)) {}
  cv::Mat Infer(const cv::Mat& letterboxed) override { return inner_->Infer(letterboxed); }
  bool SetInputSize(cv::Size input_size, std::string* why) override {
    if (input_size.empty()) return inner_->SetInputSize(input_size, why);
    if (why) *why = "a size baked into the graph";
    return false;
  }

 private:
  std::unique_ptr<DetectorBackend> inner_;
};

TEST(RectLetterbox, AStaticGraphThatCannotTakeTheRectSizeRunsSquare) {
  const std::filesystem::path path = kData / "ultralytics83_yolo11.onnx";
  const ModelDescription model = DescribeOnnxModel(path);
  cv::Mat frame(720, 1280, CV_8UC3, cv::Scalar::all(60));
  Detector rect(CreateOpenCvDnnBackend(path), model, DetectionOptions{});
  rect.PrepareFor(frame.size());
  EXPECT_EQ(rect.InputDescription(frame.size()), "rect 128x96");
  EXPECT_EQ(rect.LetterboxFor(frame.size()).pad_top_px, 12);  // 72 px of image in 96
  Detector fixed(std::make_unique<FixedSizeBackend>(CreateOpenCvDnnBackend(path)), model, DetectionOptions{});
  fixed.Detect(frame);
  EXPECT_EQ(fixed.InputDescription(frame.size()), "square 128x128");
  // Another frame size than the one prepared for runs square too (never at a wrong size).
  EXPECT_EQ(rect.InputDescription(cv::Size(640, 480)), "square 128x128");
  DetectionOptions square;
  square.letterbox = LetterboxMode::kSquare;
  Detector asked(CreateOpenCvDnnBackend(path), model, square);
  asked.PrepareFor(frame.size());
  EXPECT_EQ(asked.InputDescription(frame.size()), "square 128x128");
}

TEST(UltralyticsExport, ClassCountDifferentFromTheNamesIsRefused) {
  const std::filesystem::path path = kData / "ultralytics84_yolo11.onnx";
  ModelDescription model = DescribeOnnxModel(path);
  model.class_names.push_back("fork");
  try {
    Detector detector(CreateOpenCvDnnBackend(path), model, DetectionOptions{});
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 classes"), std::string::npos) << e.what();
  }
}

TEST(AmbiguousLayout, IsRefusedNamingTheFileAndWhatToPass) {
  // [1, 67, 336] and no metadata: v8 with 63 classes or a raw DFL head with 3.
  const std::filesystem::path path = kData / "ambiguous_layout.onnx";
  const ModelDescription model = DescribeOnnxModel(path);
  EXPECT_TRUE(model.class_names.empty());
  try {
    Detector detector(CreateOpenCvDnnBackend(path), model, DetectionOptions{});
    FAIL() << "expected an AmbiguousLayoutError";
  } catch (const AmbiguousLayoutError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("--names"), std::string::npos) << what;
    EXPECT_NE(what.find("--layout"), std::string::npos) << what;
  }
  // Either answer settles it.
  DetectionOptions dfl;
  dfl.layout = "v8-dfl";
  EXPECT_EQ(Detector(CreateOpenCvDnnBackend(path), model, dfl).layout(), YoloLayout::kV8Dfl);
  ModelDescription named = model;
  named.class_names = kNames;
  EXPECT_EQ(Detector(CreateOpenCvDnnBackend(path), named, DetectionOptions{}).layout(), YoloLayout::kV8Dfl);
  named.class_names.resize(2);
  EXPECT_THROW(Detector(CreateOpenCvDnnBackend(path), named, DetectionOptions{}), DataError);
}

TEST(OnnxRewrite, LeavesAGraphThatNeedsNothingUnchanged) {
  const std::string bytes = ReadFileToString(kData / "tiny_yolo_v8.onnx");
  std::string out;
  const OnnxRewriteReport report = RewriteOnnxForOpenCv(bytes, "tiny", &out);
  EXPECT_FALSE(report.Changed());
  EXPECT_EQ(out, bytes);
  EXPECT_THROW(RewriteOnnxForOpenCv("not a model", "junk.onnx", nullptr), ParseError);
}

}  // namespace
}  // namespace mvtrack
