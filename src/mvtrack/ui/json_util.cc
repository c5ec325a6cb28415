#include "mvtrack/ui/json_util.h"

#include <cmath>

namespace mvtrack {
namespace {

std::string Name(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

}  // namespace

Json ParseJsonBody(std::string_view body) {
  try {
    return Json::parse(body);
  } catch (const Json::exception& e) {
    // parse_error, and out_of_range for a number beyond double ("1e400"): both bad input.
    throw InputError(std::string("request body is not valid JSON: ") + e.what());
  }
}

std::string DumpJson(const Json& json) { return json.dump(-1, ' ', false, Json::error_handler_t::replace); }

const Json& JsonField(const Json& object, const std::string& key, const std::string& where) {
  if (!object.is_object()) throw InputError((where.empty() ? "request body" : where) + ": expected an object");
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(Name(where, key) + ": missing");
  return *it;
}

std::string JsonString(const Json& object, const std::string& key, const std::string& where) {
  const Json& value = JsonField(object, key, where);
  if (!value.is_string()) throw InputError(Name(where, key) + ": expected a string");
  return value.get<std::string>();
}

double JsonNumber(const Json& object, const std::string& key, const std::string& where) {
  const Json& value = JsonField(object, key, where);
  if (!value.is_number() || !std::isfinite(value.get<double>()))
    throw InputError(Name(where, key) + ": expected a finite number");
  return value.get<double>();
}

bool JsonBool(const Json& object, const std::string& key, const std::string& where) {
  const Json& value = JsonField(object, key, where);
  if (!value.is_boolean()) throw InputError(Name(where, key) + ": expected true or false");
  return value.get<bool>();
}

const Json& JsonArray(const Json& object, const std::string& key, const std::string& where) {
  const Json& value = JsonField(object, key, where);
  if (!value.is_array()) throw InputError(Name(where, key) + ": expected a list");
  return value;
}

std::optional<Eigen::Vector2d> JsonPixelOrNull(const Json& value, const std::string& where) {
  if (value.is_null()) return std::nullopt;
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number() ||
      !std::isfinite(value[0].get<double>()) || !std::isfinite(value[1].get<double>()))
    throw InputError(where + ": expected a pair of finite numbers or null");
  return Eigen::Vector2d(value[0].get<double>(), value[1].get<double>());
}

Json PixelToJson(const std::optional<Eigen::Vector2d>& pixel) {
  if (!pixel) return nullptr;
  return Json::array({pixel->x(), pixel->y()});
}

}  // namespace mvtrack
