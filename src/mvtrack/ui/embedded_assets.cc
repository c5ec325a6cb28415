#include "mvtrack/ui/embedded_assets.h"

#include <algorithm>
#include <array>
#include <utility>

namespace mvtrack {

std::optional<EmbeddedAsset> FindEmbeddedAsset(std::string_view path) {
  const auto assets = EmbeddedAssets();
  const auto it = std::lower_bound(assets.begin(), assets.end(), path,
                                   [](const EmbeddedAsset& a, std::string_view p) { return a.path < p; });
  if (it == assets.end() || it->path != path) return std::nullopt;
  return *it;
}

std::string_view MimeTypeForPath(std::string_view path) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kTypes = {{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".json", "application/json"},
      {".ico", "image/x-icon"},
  }};
  for (const auto& [ext, type] : kTypes) {
    if (path.size() >= ext.size() && path.substr(path.size() - ext.size()) == ext) return type;
  }
  return "application/octet-stream";
}

}  // namespace mvtrack
