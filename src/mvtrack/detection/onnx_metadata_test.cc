// What mvtrack reads from an ONNX model before OpenCV sees it, on the onnx_metadata fuzzer's
// seeds (fuzz/corpus/onnx_metadata/, from fuzz/make_onnx_seeds.py): each reaches the path it
// was made for. And its findings (fuzz/regressions/onnx_metadata/) and their kin, refused as
// ParseErrors naming the model instead of reading out of bounds, recursing off the stack or
// throwing what the CLI calls an internal error.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "mvtrack/detection/detector.h"
#include "mvtrack/detection/onnx_graph_rewrite.h"
#include "mvtrack/detection/onnx_model_info.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

const std::filesystem::path kFuzz = std::filesystem::path(MVTRACK_SOURCE_DIR) / "fuzz";

std::string Seed(const std::string& name) { return ReadFileToString(kFuzz / "corpus/onnx_metadata" / name); }

OnnxRewriteReport Rewrite(const std::string& bytes) { return RewriteOnnxForOpenCv(bytes, "seed.onnx", nullptr); }

// The ParseError message of `f()`, or "" when it does not throw one.
template <typename F>
std::string ParseErrorOf(F f) {
  try {
    f();
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(OnnxMetadataSeeds, MetadataAndInputShape) {
  const ModelDescription fixed = DescribeOnnxModelBytes(Seed("metadata_static.onnx"), "static.onnx");
  EXPECT_EQ(fixed.static_input_size, cv::Size(96, 64));
  EXPECT_EQ(fixed.class_names, (std::vector<std::string>{"sugar", "cup-coffee"}));
  EXPECT_EQ(fixed.source, "static.onnx");
  const OnnxModelInfo info = ParseOnnxModelInfo(Seed("metadata_static.onnx"), "static.onnx");
  EXPECT_EQ(info.metadata.at("stride"), "32");
  EXPECT_EQ(info.metadata.at("imgsz"), "[64, 96]");
  // Symbolic height and width; the initializer listed first among the inputs is skipped.
  const ModelDescription dynamic = DescribeOnnxModelBytes(Seed("metadata_dynamic.onnx"), "dynamic.onnx");
  EXPECT_TRUE(dynamic.static_input_size.empty());
  EXPECT_EQ(ParseOnnxModelInfo(Seed("metadata_dynamic.onnx"), "d").input_shape, (std::vector<long long>{-1, 3, -1, -1}));
  EXPECT_EQ(dynamic.head_hint, "v8");
  EXPECT_EQ(dynamic.class_names, std::vector<std::string>{"person"});
}

TEST(OnnxMetadataSeeds, EachRewritePath) {
  const OnnxRewriteReport v83 = Rewrite(Seed("head_v83.onnx"));
  EXPECT_TRUE(v83.cut_before_decode) << v83.Summary();
  EXPECT_FALSE(v83.box_logits_joined);
  EXPECT_EQ(v83.reg_max, 16);
  EXPECT_EQ(v83.cut_tensor, "head_cat");
  EXPECT_EQ(DescribeOnnxModelBytes(Seed("head_v83.onnx"), "v83").head_hint, "dfl");
  const OnnxRewriteReport v84 = Rewrite(Seed("head_v84_e2e.onnx"));
  EXPECT_TRUE(v84.cut_before_decode) << v84.Summary();
  EXPECT_TRUE(v84.box_logits_joined);
  EXPECT_EQ(v84.reg_max, 1);
  EXPECT_TRUE(v84.end_to_end);
  EXPECT_EQ(v84.HeadHint(), "dist-e2e");
  EXPECT_EQ(Rewrite(Seed("attention.onnx")).attention_scales_folded, 1);
  const OnnxRewriteReport small = Rewrite(Seed("identity_split.onnx"));
  EXPECT_EQ(small.identities_inlined, 1);
  EXPECT_EQ(small.splits_rewritten, 1);
  // The exports without their weights keep their graphs: cut as the full models are.
  EXPECT_EQ(Rewrite(Seed("ultralytics83_yolov8.stripped.onnx")).HeadHint(), "dfl");
  EXPECT_EQ(Rewrite(Seed("ultralytics84_yolo26.stripped.onnx")).HeadHint(), "dist-e2e");
}

std::string Regression(const std::string& name) {
  return ReadFileToString(kFuzz / "regressions/onnx_metadata" / name);
}

// Finding 1 (the first seconds of the first run, on the YOLO11 seed stripped of its weights):
// the attention scale folding wrote past the end of a bias shorter than its qkv convolution's
// output channels. Weights and bias must now hold one row (one number) per output channel.
TEST(OnnxMetadataRegressions, AttentionBiasShorterThanItsConvolution) {
  const std::string found = Regression("attention_bias_cut_short.onnx");
  EXPECT_EQ(ParseErrorOf([&] { Rewrite(found); }),
            "seed.onnx: ONNX rewrite: the attention's qkv weights 't249' hold 4 numbers for 32 output channels");
  EXPECT_EQ(ParseErrorOf([&] { DescribeOnnxModelBytes(found, "m.onnx"); }).rfind("m.onnx: ONNX rewrite: ", 0), 0u);
  EXPECT_EQ(ParseErrorOf([&] { Rewrite(Regression("attention_bias_shorter_than_conv.onnx")); }),
            "seed.onnx: ONNX rewrite: the attention's qkv bias 'qkv.bias' holds 3 numbers for 8 output channels");
}

// Found reading the code before the first run (no fuzzer input yet; reproducers written by
// fuzz/make_onnx_seeds.py): ultralytics' `names` dict was matched with std::regex, whose
// recursion per character overflowed the stack on a 60 kB class name (a segfault, measured),
// and its ids converted with std::stoi (std::out_of_range: "internal error"); a static input
// of 2^40 x 2^40 pixels went on to the detector's allocation.
TEST(OnnxMetadataRegressions, NamesAndInputSizeOfAnyLength) {
  const ModelDescription long_name = DescribeOnnxModelBytes(Regression("names_60k_class_name.onnx"), "m.onnx");
  ASSERT_EQ(long_name.class_names.size(), 1u);
  EXPECT_EQ(long_name.class_names[0], std::string(60000, 'a'));
  EXPECT_EQ(ParseErrorOf([&] { DescribeOnnxModelBytes(Regression("names_id_out_of_range.onnx"), "m.onnx"); }),
            "m.onnx (metadata 'names'): class names: class id '99999999999' is not in 0..100000");
  EXPECT_EQ(ParseErrorOf([&] { DescribeOnnxModelBytes(Regression("input_size_absurd.onnx"), "m.onnx"); }),
            "m.onnx: input shape [1, 3, 1099511627776, 1099511627776]: expected a height and width of at most "
            "16384 px");
  // The dict's grammar is unchanged: both quotes, any order, spaces, a trailing comma.
  EXPECT_EQ(ParseUltralyticsNames("{ 1 : \"b, 'c'\" ,0:'a', }", "m"), (std::vector<std::string>{"a", "b, 'c'"}));
  for (const char* bad : {"{0: 'a' 1: 'b'}", "{-1: 'a'}", "{+0: 'a'}", "{0 'a'}", "{0: a}", "{0: 'a}", "{x: 'a'}"})
    EXPECT_NE(ParseErrorOf([&] { ParseUltralyticsNames(bad, "m"); }).find("m: class names: "), std::string::npos)
        << bad;
}

// Found by CI's 10 s run (UBSan, "null pointer passed as argument 1"): a Split whose sizes
// constant is an INT64 tensor without data copied 0 bytes into an empty vector's null data. An
// empty constant now gives an empty split list; raw data that stops inside a number is refused.
TEST(OnnxMetadataRegressions, SplitSizesWithoutWholeValues) {
  const OnnxRewriteReport empty = Rewrite(Regression("split_sizes_without_data.onnx"));
  EXPECT_EQ(empty.splits_rewritten, 1);
  EXPECT_EQ(ParseErrorOf([&] { Rewrite(Regression("split_sizes_cut_mid_value.onnx")); }),
            "seed.onnx: ONNX rewrite: constant sizes holds 7 bytes, not a whole number of 8-byte values");
}

}  // namespace
}  // namespace mvtrack
