#include "mvtrack/plotting/palette.h"

#include <algorithm>
#include <array>
#include <set>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"

namespace mvtrack {
namespace {

constexpr Rgb Hex(unsigned rgb) {
  return {((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0};
}

// Three groups of nine: tab10 without its grey, nine darker hues (Dark2 and deep primaries)
// that sit between them, then the tab20 light partners of the first group (last, because
// light colours read worst on white); tab20b light olive replaces light cyan, too near
// light blue.
constexpr std::array<Rgb, kPaletteSize> kPalette = {
    Hex(0x1f77b4), Hex(0xff7f0e), Hex(0x2ca02c), Hex(0xd62728), Hex(0x9467bd),
    Hex(0x8c564b), Hex(0xe377c2), Hex(0xbcbd22), Hex(0x17becf),
    Hex(0x1b9e77), Hex(0x7570b3), Hex(0xe7298a), Hex(0x66a61e), Hex(0xe6ab02),
    Hex(0xa6761d), Hex(0x08306b), Hex(0x7f0000), Hex(0x006d6f),
    Hex(0xaec7e8), Hex(0xffbb78), Hex(0x98df8a), Hex(0xff9896), Hex(0xc5b0d5),
    Hex(0xc49c94), Hex(0xf7b6d2), Hex(0xdbdb8d), Hex(0xb5cf6b),
};

int Wrap(int style_index) { return ((style_index % kPaletteSize) + kPaletteSize) % kPaletteSize; }

}  // namespace

Rgb StyleColour(int style_index) { return kPalette[static_cast<size_t>(Wrap(style_index))]; }

MarkerShape StyleMarker(int style_index) {
  switch (Wrap(style_index) / 9) {
    case 0: return MarkerShape::kCircle;
    case 1: return MarkerShape::kSquare;
    default: return MarkerShape::kDiamond;
  }
}

Rgb Darker(const Rgb& colour, double factor) {
  return {colour.r * factor, colour.g * factor, colour.b * factor};
}

std::map<std::string, int> ClassStyles(const SceneConfig& scene, const std::vector<Tracklet>& tracklets) {
  std::map<std::string, int> styles;
  std::set<std::string> unknown;
  for (const auto& t : tracklets) {
    const int index = scene.TrackedClassIndex(t.class_name);
    if (index >= 0)
      styles[t.class_name] = index;
    else
      unknown.insert(t.class_name);
  }
  int next = static_cast<int>(scene.TrackedClasses().size());
  for (const auto& name : unknown) styles[name] = next++;
  return styles;
}

}  // namespace mvtrack
