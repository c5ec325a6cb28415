#pragma once
// The files under web/ compiled into the binary (cmake/mvtrack_embed.cmake), so `mvtrack
// annotate` and `mvtrack view` serve their pages without an install step.

#include <optional>
#include <span>
#include <string_view>

namespace mvtrack {

struct EmbeddedAsset {
  std::string_view path;  // relative to web/, '/'-separated, e.g. "annotate/index.html"
  std::string_view bytes;
};

// Every embedded file, sorted by path.
std::span<const EmbeddedAsset> EmbeddedAssets();

// The asset at `path` (exact match), or nullopt.
std::optional<EmbeddedAsset> FindEmbeddedAsset(std::string_view path);

// MIME type from the file extension (html, js, mjs, css, svg, png, json; else octet-stream).
std::string_view MimeTypeForPath(std::string_view path);

}  // namespace mvtrack
