#pragma once
// Options of the synthetic videos a simulated trial can be rendered to (`mvtrack simulate
// --render-videos`; rig config `simulation: {video: {...}}`). Kept apart from the renderer so
// SimulationOptions can hold them without pulling in OpenCV or the scene.

#include <string>

namespace mvtrack {

struct VideoRenderOptions {
  // Video size relative to the camera's image size (the 1280x720 TSD webcams → 640x360 at
  // 0.5): small and quick; pixels of the full image map to the video by this factor.
  double scale = 0.5;
  // FourCC of the codec written into the .mp4 through OpenCV's FFmpeg backend: "mp4v"
  // (MPEG-4 part 2) and "MJPG" both write and read back with Debian 12's OpenCV 4.6.
  std::string fourcc = "mp4v";
  // Spacing of the floor grid drawn for depth cues (metres; 0: no grid).
  double floor_grid_m = 0.5;
  // Opacity of the person (the occluder), 0 (invisible) … 1 (opaque).
  double person_opacity = 0.85;
  // Thickness of the table and counter tops drawn below their surface (metres).
  double surface_thickness_m = 0.04;

  template <typename V>
  void VisitFields(V& v) {
    v("scale", scale, "video size relative to the camera image size (0, 4]");
    v("fourcc", fourcc, "codec FourCC of the .mp4 (mp4v or MJPG)");
    v("floor_grid_m", floor_grid_m, "spacing of the floor grid (0: none) [m]");
    v("person_opacity", person_opacity, "opacity of the person, 0..1");
    v("surface_thickness_m", surface_thickness_m, "thickness of table and counter tops [m]");
  }
  // Throws OptionError for a scale outside (0, 4], a fourcc that is not 4 characters, a
  // negative grid or thickness, an opacity outside [0, 1].
  void Check() const;
};

}  // namespace mvtrack
