// Median background: a person passing through a minority of the frames disappears (a mean
// would leave a ghost); PNG encoding writes a decodable 8-bit colour PNG of the image's size.

#include "mvtrack/image/image.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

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

// The PNG header names the size and 8-bit truecolour; WritePng writes the same bytes.
TEST(Png, EncodesSizeAndWritesAtomically) {
  ImageBgr8 image = Uniform(7, 3, 40);
  image.bgr[0] = 255;  // one blue pixel
  const std::vector<std::uint8_t> png = EncodePng(image);
  ASSERT_GT(png.size(), 26u);
  EXPECT_EQ(std::string(png.begin() + 1, png.begin() + 4), "PNG");
  const auto be32 = [&](size_t at) {
    return (png[at] << 24) | (png[at + 1] << 16) | (png[at + 2] << 8) | png[at + 3];
  };
  EXPECT_EQ(be32(16), 7);   // IHDR width
  EXPECT_EQ(be32(20), 3);   // IHDR height
  EXPECT_EQ(png[24], 8);    // bit depth
  EXPECT_EQ(png[25], 2);    // colour type: truecolour
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "mvtrack_image_test.png";
  WritePng(path, image);
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, png);
  EXPECT_THROW(WritePng(path / "x.png", image), FileError);  // a file is no folder
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mvtrack
