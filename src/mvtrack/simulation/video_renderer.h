#pragma once
// Synthetic videos of a simulated trial, one `video.<camera>.data.mp4` per camera, so the
// video paths of mvtrack (background images, the viewer, detection) can be exercised and
// looked at without recordings. Each frame shows the floor (with a grid), the table and the
// counter as shaded boxes, the person as a translucent cylinder and every object as a
// class-coloured blob (the silhouette of its box) at its true position, drawn far to near
// with the camera's real projection (distortion included), scaled by options.scale.
// OpenCV stays private to the .cc.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mvtrack/image/image.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/simulation/video_render_options.h"

namespace mvtrack {

// Size of the rendered video of a camera: the image size times options.scale, rounded to even
// numbers (codecs want even sizes).
void RenderedVideoSize(const Camera& camera, const VideoRenderOptions& options, int* width, int* height);

// BGR colour (0–255) of tracked class `class_index`: golden-angle hue steps, so each class
// keeps one colour across trials and neighbours differ.
std::array<std::uint8_t, 3> SyntheticClassColourBgr(int class_index);

// The colour an object of a class is drawn in (BGR). The CLI passes the plots' class palette
// (plotting/palette.h, a layer above) so the videos match the viewer's overlays.
using ClassColourBgr = std::function<std::array<std::uint8_t, 3>(const std::string& class_name)>;
// SyntheticClassColourBgr of the class's tracked index in `scene`.
ClassColourBgr SyntheticClassColours(const SceneConfig& scene);

// Renders frames of one simulated trial; the static part of each camera's picture (floor,
// table, counter) is drawn once at construction. A moving camera (trial.pov) is drawn from its
// true pose at every frame, without the person it is worn by. The trial must outlive the renderer.
class SimulatedVideoRenderer {
 public:
  // Throws OptionError for bad options.
  SimulatedVideoRenderer(const SimulatedTrial& trial, const ClassColourBgr& class_colour,
                         const VideoRenderOptions& options);

  int num_cameras() const { return static_cast<int>(backgrounds_.size()); }
  // Frame `frame` (0 ≤ frame < num_frames) of camera `camera_index` (into trial.cameras).
  ImageBgr8 Render(int camera_index, int frame) const;

 private:
  const SimulatedTrial& trial_;
  VideoRenderOptions options_;
  std::vector<ImageBgr8> backgrounds_;         // per camera
  std::vector<std::array<std::uint8_t, 3>> object_bgr_;  // per object
};

struct VideoRenderReport {
  std::vector<std::filesystem::path> videos;  // camera order
  int width = 0;                             // of the first camera's video
  int height = 0;
  int num_frames = 0;
  double seconds = 0.0;
};

// Writes every camera's video into the trial folder (layout.VideoPath), each through a
// temporary file renamed at the end, cameras in parallel over the machine's cores, logging
// progress. Throws OptionError for bad options and FileError when OpenCV cannot write the
// codec or the file.
VideoRenderReport RenderSimulatedVideos(const SimulatedTrial& trial, const ClassColourBgr& class_colour,
                                        const TrialFiles& layout, const VideoRenderOptions& options);

}  // namespace mvtrack
