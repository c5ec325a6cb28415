#pragma once
// Internal to the plotting module: a thin layer over Cairo that draws in points, measures
// and records text, and renders one drawing function to PNG (image surface, `scale` pixels
// per point) or SVG (vector surface in points) in memory, then writes the file atomically.
// Cairo's SVG surface turns text into glyph outlines; the recorded labels are appended as an
// invisible text layer so the SVG stays searchable and selectable.

#include <cairo.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mvtrack/plotting/palette.h"

namespace mvtrack {

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

struct TextSize {
  double width = 0.0;
  double ascent = 0.0;   // above the baseline
  double descent = 0.0;  // below the baseline
  double height() const { return ascent + descent; }
};

struct TextStyle {
  double size_pt = 8.0;
  bool bold = false;
  Rgb colour{0.1, 0.1, 0.1};
  double alpha = 1.0;
};

// Size of `text` in points (font metrics without hinting, so PNG and SVG agree).
TextSize MeasureText(const std::string& text, const TextStyle& style);

class Canvas {
 public:
  explicit Canvas(cairo_t* cr) : cr_(cr) {}
  cairo_t* cr() const { return cr_; }

  void SetColour(const Rgb& colour, double alpha = 1.0);
  // Draws `text` aligned at (x, y); `angle_rad` rotates about the anchor (counter-clockwise
  // on the page for positive angles). Returns the box it covers when not rotated.
  void Text(const std::string& text, double x, double y, const TextStyle& style, HAlign h = HAlign::kLeft,
            VAlign v = VAlign::kBaseline, double angle_rad = 0.0);
  void Marker(MarkerShape shape, double x, double y, double radius, const Rgb& fill, double fill_alpha,
              const Rgb& stroke, double stroke_width);

  struct TextRecord {
    std::string text;
    double x, y;  // baseline start
    double size_pt;
    bool bold;
    double angle_rad;
  };
  const std::vector<TextRecord>& texts() const { return texts_; }

 private:
  cairo_t* cr_;
  std::vector<TextRecord> texts_;
};

// Renders `draw` on a white canvas of width_pt × height_pt points and writes it to `path`
// (.png: scale pixels per point; .svg: points). OptionError for another extension.
void RenderFigure(const std::filesystem::path& path, double width_pt, double height_pt, double scale,
                  const std::function<void(Canvas&)>& draw);

// "&", "<", ">", '"' escaped for XML text and attributes.
std::string XmlEscape(const std::string& text);

}  // namespace mvtrack
