#include "mvtrack/ui/embedded_assets.h"

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace mvtrack {
namespace {

TEST(EmbeddedAssets, TableIsSortedAndMatchesTheFilesOnDisk) {
  const auto assets = EmbeddedAssets();
  ASSERT_FALSE(assets.empty());
  for (size_t i = 1; i < assets.size(); ++i) EXPECT_LT(assets[i - 1].path, assets[i].path);
  for (const auto& asset : assets) {
    std::ifstream in(std::string(MVTRACK_SOURCE_DIR) + "/web/" + std::string(asset.path),
                     std::ios::binary);
    ASSERT_TRUE(in) << asset.path;
    std::stringstream contents;
    contents << in.rdbuf();
    EXPECT_EQ(contents.str(), asset.bytes) << asset.path;
  }
}

TEST(EmbeddedAssets, FindsByExactPathOnly) {
  const auto first = EmbeddedAssets().front();
  ASSERT_TRUE(FindEmbeddedAsset(first.path).has_value());
  EXPECT_FALSE(FindEmbeddedAsset("../CMakeLists.txt").has_value());
  EXPECT_FALSE(FindEmbeddedAsset("").has_value());
}

TEST(EmbeddedAssets, MimeTypes) {
  EXPECT_EQ(MimeTypeForPath("annotate/index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(MimeTypeForPath("common/app.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(MimeTypeForPath("x.bin"), "application/octet-stream");
}

}  // namespace
}  // namespace mvtrack
