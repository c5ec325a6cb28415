#include "mvtrack/plotting/canvas.h"

#include <cairo-svg.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <ostream>

#include <fmt/format.h>

#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

constexpr const char* kFontFamily = "DejaVu Sans";

void SelectFont(cairo_t* cr, const TextStyle& style) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         style.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, style.size_pt);
  // Unhinted metrics: the layout must not depend on the output resolution.
  cairo_font_options_t* font_options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(font_options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(font_options, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, font_options);
  cairo_font_options_destroy(font_options);
}

TextSize MeasureWith(cairo_t* cr, const std::string& text, const TextStyle& style) {
  SelectFont(cr, style);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  return {extents.x_advance, font.ascent, font.descent};
}

// Collects what Cairo writes into a string.
cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

void CheckCairo(cairo_status_t status, const std::filesystem::path& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw FileError(fmt::format("{}: cannot render plot: {}", path.string(), cairo_status_to_string(status)));
}

// The recorded labels as an invisible SVG text layer, inserted before </svg>.
std::string WithTextLayer(std::string svg, const std::vector<Canvas::TextRecord>& texts) {
  std::string layer = fmt::format("<g id=\"text-layer\" fill-opacity=\"0\" stroke=\"none\" font-family=\"{}\">\n",
                                  kFontFamily);
  for (const auto& t : texts) {
    std::string transform;
    if (t.angle_rad != 0.0)
      transform = fmt::format(" transform=\"rotate({:.3f} {:.2f} {:.2f})\"", -t.angle_rad * 180.0 / M_PI, t.x, t.y);
    layer += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"{:.2f}\"{}{}>{}</text>\n", t.x, t.y,
                         t.size_pt, t.bold ? " font-weight=\"bold\"" : "", transform, XmlEscape(t.text));
  }
  layer += "</g>\n";
  const auto end = svg.rfind("</svg>");
  MVTRACK_CHECK(end != std::string::npos);
  svg.insert(end, layer);
  return svg;
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

TextSize MeasureText(const std::string& text, const TextStyle& style) {
  // One scratch context per thread: measuring needs a context but no real surface.
  thread_local SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
  thread_local ContextPtr cr(cairo_create(surface.get()));
  return MeasureWith(cr.get(), text, style);
}

void Canvas::SetColour(const Rgb& colour, double alpha) {
  cairo_set_source_rgba(cr_, colour.r, colour.g, colour.b, alpha);
}

void Canvas::Text(const std::string& text, double x, double y, const TextStyle& style, HAlign h, VAlign v,
                  double angle_rad) {
  const TextSize size = MeasureWith(cr_, text, style);
  double dx = 0.0;
  if (h == HAlign::kCentre) dx = -size.width / 2.0;
  if (h == HAlign::kRight) dx = -size.width;
  double dy = 0.0;
  if (v == VAlign::kTop) dy = size.ascent;
  if (v == VAlign::kMiddle) dy = (size.ascent - size.descent) / 2.0;
  if (v == VAlign::kBottom) dy = -size.descent;
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  cairo_rotate(cr_, -angle_rad);
  cairo_move_to(cr_, dx, dy);
  SetColour(style.colour, style.alpha);
  cairo_show_text(cr_, text.c_str());
  cairo_restore(cr_);
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  texts_.push_back({text, x + dx * c + dy * s, y - dx * s + dy * c, style.size_pt, style.bold, angle_rad});
}

void Canvas::Marker(MarkerShape shape, double x, double y, double radius, const Rgb& fill, double fill_alpha,
                    const Rgb& stroke, double stroke_width) {
  cairo_new_path(cr_);
  switch (shape) {
    case MarkerShape::kCircle:
      cairo_arc(cr_, x, y, radius, 0.0, 2.0 * M_PI);
      break;
    case MarkerShape::kSquare: {
      const double r = radius * 0.88;  // equal visual weight to the circle
      cairo_rectangle(cr_, x - r, y - r, 2.0 * r, 2.0 * r);
      break;
    }
    case MarkerShape::kDiamond: {
      const double r = radius * 1.25;
      cairo_move_to(cr_, x, y - r);
      cairo_line_to(cr_, x + r, y);
      cairo_line_to(cr_, x, y + r);
      cairo_line_to(cr_, x - r, y);
      cairo_close_path(cr_);
      break;
    }
  }
  if (fill_alpha > 0.0) {
    SetColour(fill, fill_alpha);
    cairo_fill_preserve(cr_);
  }
  if (stroke_width > 0.0) {
    SetColour(stroke);
    cairo_set_line_width(cr_, stroke_width);
    cairo_stroke(cr_);
  }
  cairo_new_path(cr_);
}

void RenderFigure(const std::filesystem::path& path, double width_pt, double height_pt, double scale,
                  const std::function<void(Canvas&)>& draw) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  const bool svg = ext == ".svg";
  if (!svg && ext != ".png")
    throw OptionError(fmt::format("{}: plot files must end in .png or .svg", path.string()));

  std::string bytes;
  std::vector<Canvas::TextRecord> texts;
  {
    SurfacePtr surface(svg ? cairo_svg_surface_create_for_stream(AppendToString, &bytes, width_pt, height_pt)
                           : cairo_image_surface_create(CAIRO_FORMAT_ARGB32,
                                                        static_cast<int>(std::lround(width_pt * scale)),
                                                        static_cast<int>(std::lround(height_pt * scale))));
    CheckCairo(cairo_surface_status(surface.get()), path);
    if (svg) cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
    {
      ContextPtr cr(cairo_create(surface.get()));
      if (!svg) cairo_scale(cr.get(), scale, scale);
      cairo_set_source_rgb(cr.get(), 1.0, 1.0, 1.0);
      cairo_paint(cr.get());
      Canvas canvas(cr.get());
      draw(canvas);
      CheckCairo(cairo_status(cr.get()), path);
      texts = canvas.texts();
    }
    if (!svg) CheckCairo(cairo_surface_write_to_png_stream(surface.get(), AppendToString, &bytes), path);
    cairo_surface_finish(surface.get());
    CheckCairo(cairo_surface_status(surface.get()), path);
  }
  if (svg) bytes = WithTextLayer(std::move(bytes), texts);
  WriteFileAtomically(path, [&bytes](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

}  // namespace mvtrack
