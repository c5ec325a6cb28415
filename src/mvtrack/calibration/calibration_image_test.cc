// The calibration picture has the camera's size and shows the landmark outline.

#include "mvtrack/calibration/calibration_image.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/image/image.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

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
