#pragma once
// Typed access to the fields of a JSON request body. Each function throws InputError (HTTP
// 400 through WebServer) naming the field and what was expected, e.g.
// "cameras[2].pixel: expected a pair of finite numbers".

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "mvtrack/ui/web_server.h"

namespace mvtrack {

// A request body as JSON; throws InputError ("request body is not valid JSON: ...") for
// anything else, invalid UTF-8 included.
Json ParseJsonBody(std::string_view body);

// `json` as text, with invalid UTF-8 in its strings replaced by U+FFFD (an error message may
// quote the bytes of a request, and nlohmann::json refuses to write them as they are).
std::string DumpJson(const Json& json);

// `object[key]`; throws when `object` is not an object or lacks `key`. `where` prefixes the
// message ("" at the top level).
const Json& JsonField(const Json& object, const std::string& key, const std::string& where = "");
std::string JsonString(const Json& object, const std::string& key, const std::string& where = "");
double JsonNumber(const Json& object, const std::string& key, const std::string& where = "");  // finite
bool JsonBool(const Json& object, const std::string& key, const std::string& where = "");
// The field as an array; throws when it is not one.
const Json& JsonArray(const Json& object, const std::string& key, const std::string& where = "");
// [u, v] as two finite numbers, or nullopt for JSON null.
std::optional<Eigen::Vector2d> JsonPixelOrNull(const Json& value, const std::string& where);

// Inverse of JsonPixelOrNull.
Json PixelToJson(const std::optional<Eigen::Vector2d>& pixel);

}  // namespace mvtrack
