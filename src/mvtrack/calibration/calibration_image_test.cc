// Median background: a person passing through a minority of the frames disappears (a mean
// would leave a ghost); the calibration picture has the camera's size and shows the outline.

#include "mvtrack/calibration/background.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/calibration/calibration_image.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

ImageBgr8 Uniform(int w, int h, std::uint8_t value) {
  ImageBgr8 image;
  image.width = w;
  image.height = h;
  image.bgr.assign(static_cast<size_t>(w) * h * 3, value);
  return image;
}

TEST(MedianBackground, PassingObjectDisappears) {
  std::vector<ImageBgr8> frames;
  for (int k = 0; k < 15; ++k) {
    ImageBgr8 f = Uniform(8, 4, 100);
    // A dark "person" at a different column in 7 of 15 frames.
    if (k % 2 == 0 && k < 14) f.bgr[(1 * 8 + k / 2) * 3] = 0;
    frames.push_back(f);
  }
  const ImageBgr8 median = MedianOfFrames(frames);
  for (std::uint8_t v : median.bgr) EXPECT_EQ(v, 100);
}

TEST(MedianBackground, BadInputIsAClearError) {
  EXPECT_THROW(MedianOfFrames({}), DataError);
  EXPECT_THROW(MedianOfFrames({Uniform(4, 4, 1), Uniform(5, 4, 1)}), DataError);
  EXPECT_THROW(MedianBackground("/nonexistent/video.mp4", 15), FileError);
}

TEST(CalibrationImage, DrawsOnBlankCanvasAndEncodesPng) {
  const SceneConfig scene = BuiltinTsdConfig().scene;
  const ImageAnnotations annotations = ReadImageAnnotations(
      std::filesystem::path(MVTRACK_SHARED_DIR) / "data/tsd-s028t01/s028t01.mocap.objecttracking.imageannotations.yaml");
  const CalibrationResult result = CalibrateTrial(scene, annotations, {});
  const ImageBgr8 image = DrawCalibrationImage(scene, result, "ceiling", annotations.Find("ceiling"), nullptr);
  EXPECT_EQ(image.width, 1280);
  EXPECT_EQ(image.height, 720);
  // The outline colour (BGR 0, 220, 255) appears on the canvas.
  int outline_pixels = 0;
  for (size_t i = 0; i + 2 < image.bgr.size(); i += 3)
    outline_pixels += image.bgr[i] == 0 && image.bgr[i + 1] == 220 && image.bgr[i + 2] == 255;
  EXPECT_GT(outline_pixels, 500);
  const std::vector<std::uint8_t> png = EncodePng(image);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
}

}  // namespace
}  // namespace mvtrack
