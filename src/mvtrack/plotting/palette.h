#pragma once
// Class colours and marker shapes for plots: a qualitative palette of 27 colours (tab10
// without grey, nine darker hues, then tab20's light partners), each group of nine with its
// own marker shape so that neighbouring hues stay apart even in greyscale print. Grey is left
// for landmarks and ground truth. A class keeps its colour across every trial: the style
// index is the class's tracked index in the rig config.

#include <map>
#include <string>
#include <vector>

namespace mvtrack {

struct SceneConfig;
struct Tracklet;

struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

enum class MarkerShape { kCircle, kSquare, kDiamond };

inline constexpr int kPaletteSize = 27;

// Colour and marker of a style index (any int >= 0; wraps around the palette).
Rgb StyleColour(int style_index);
MarkerShape StyleMarker(int style_index);
// A darker shade of a colour (for outlines of light markers and label text).
Rgb Darker(const Rgb& colour, double factor = 0.6);

// class name → style index: the tracked class index in the config for known classes
// (SceneConfig::TrackedClassIndex), then classes the config does not know, in name order.
std::map<std::string, int> ClassStyles(const SceneConfig& scene, const std::vector<Tracklet>& tracklets);

}  // namespace mvtrack
