#pragma once
// Generic reading and writing of XOptions structs from/to YAML.
//
// An options struct lists its fields once:
//
//   struct TrackerOptions {
//     double min_confidence = 0.5;
//     int max_missed_frames = 100;
//     template <typename V> void VisitFields(V& v) {
//       v("min_confidence", min_confidence, "detections below this confidence are ignored");
//       v("max_missed_frames", max_missed_frames);
//     }
//     void Check() const;
//   };
//
// The optional third argument is a one-line description (with the unit) that WriteOptions()
// emits as a YAML comment after the value, so `mvtrack config show` documents every option.
// ReadOptions() then fills it from a YAML map: unknown keys and wrong types are ParseErrors
// naming the file, line and key; missing keys keep their defaults. WriteOptions() emits every
// field, so a config round-trips. Supported field types: bool, int, double, std::string,
// std::vector<double>, std::vector<int>, std::vector<std::string>, and nested structs that
// have VisitFields themselves.

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mvtrack/util/error.h"

namespace mvtrack {

template <typename T>
concept HasVisitFields = requires(T& t) {
  t.VisitFields(std::declval<int (&)(const char*, int&)>());
};

// The shortest decimal that reads back as `value` (finite), always with a '.' in the mantissa
// ("750.0", "0.15", "1.0e-12") so YAML 1.1 readers (PyYAML) read a number. For files people
// read: yaml-cpp's own double output prints 17 digits ("0.14999999999999999").
inline std::string YamlDouble(double value) {
  std::string s = fmt::format("{}", value);
  const size_t exponent = s.find('e');
  if (s.find('.') == std::string::npos) s.insert(exponent == std::string::npos ? s.size() : exponent, ".0");
  return s;
}

// 1-based line of a node, 0 when unknown.
inline int YamlLine(const YAML::Node& node) {
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : 0;
}

namespace internal {

template <typename T>
const char* TypeName() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  else if constexpr (std::is_same_v<T, int>) return "an integer";
  else if constexpr (std::is_same_v<T, double>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else return "a list";
}

template <typename T>
T ConvertScalar(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node.IsScalar())
    throw ParseError(file, YamlLine(node), fmt::format("{}: expected {}", key, TypeName<T>()));
  T value{};
  if (!YAML::convert<T>::decode(node, value))
    throw ParseError(file, YamlLine(node),
                     fmt::format("{}: expected {}, got '{}'", key, TypeName<T>(), node.Scalar()));
  if constexpr (std::is_same_v<T, double>) {
    if (!std::isfinite(value))
      throw ParseError(file, YamlLine(node), fmt::format("{}: expected a finite number, got '{}'", key, node.Scalar()));
  }
  return value;
}

template <typename T>
void ReadValue(const YAML::Node& node, const std::string& file, const std::string& key, T& out);

class FieldReader {
 public:
  FieldReader(const YAML::Node& map, std::string file, std::string section)
      : map_(map), file_(std::move(file)), section_(std::move(section)) {}

  template <typename T>
  void operator()(const char* name, T& field, const char* /*doc*/) {
    (*this)(name, field);
  }
  template <typename T>
  void operator()(const char* name, T& field) {
    known_.emplace_back(name);
    const YAML::Node child = map_[name];
    if (!child) return;
    ReadValue(child, file_, section_.empty() ? std::string(name) : section_ + "." + name, field);
  }

  // Throws when the map has a key that no field claimed.
  void CheckNoUnknownKeys() const {
    for (const auto& kv : map_) {
      const std::string key = kv.first.as<std::string>();
      bool found = false;
      for (const auto& k : known_) found = found || (k == key);
      if (!found) {
        std::string list;
        for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
        throw ParseError(file_, YamlLine(kv.first),
                         fmt::format("unknown key '{}'{} (known keys: {})", key,
                                     section_.empty() ? "" : " in '" + section_ + "'", list));
      }
    }
  }

 private:
  const YAML::Node& map_;
  std::string file_;
  std::string section_;
  std::vector<std::string> known_;
};

template <typename T>
void ReadValue(const YAML::Node& node, const std::string& file, const std::string& key, T& out) {
  if constexpr (HasVisitFields<T>) {
    if (!node.IsMap())
      throw ParseError(file, YamlLine(node), fmt::format("{}: expected a map", key));
    FieldReader reader(node, file, key);
    out.VisitFields(reader);
    reader.CheckNoUnknownKeys();
  } else if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<int>> ||
                       std::is_same_v<T, std::vector<std::string>>) {
    if (!node.IsSequence())
      throw ParseError(file, YamlLine(node), fmt::format("{}: expected a list", key));
    out.clear();
    for (const auto& item : node)
      out.push_back(ConvertScalar<typename T::value_type>(item, file, key));
  } else {
    out = ConvertScalar<T>(node, file, key);
  }
}

class FieldWriter {
 public:
  explicit FieldWriter(YAML::Emitter& out) : out_(out) {}
  // The description follows the value (`key: value  # doc`); a nested struct's goes after its
  // key, before its own fields.
  template <typename T>
  void operator()(const char* name, T& field, const char* doc = nullptr) {
    const bool has_doc = doc != nullptr && *doc != '\0';
    out_ << YAML::Key << name << YAML::Value;
    if constexpr (HasVisitFields<T>) {
      if (has_doc) out_ << YAML::Comment(doc);
      Write(field);
    } else {
      Write(field);
      if (has_doc) out_ << YAML::Comment(doc);
    }
  }

 private:
  template <typename T>
  void Write(T& field) {
    if constexpr (HasVisitFields<T>) {
      out_ << YAML::BeginMap;
      field.VisitFields(*this);
      out_ << YAML::EndMap;
    } else if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<int>> ||
                         std::is_same_v<T, std::vector<std::string>>) {
      out_ << YAML::Flow << YAML::BeginSeq;
      for (const auto& v : field) WriteScalar(v);
      out_ << YAML::EndSeq;
    } else {
      WriteScalar(field);
    }
  }
  template <typename T>
  void WriteScalar(const T& value) {
    if constexpr (std::is_same_v<T, double>) out_ << YamlDouble(value);
    else out_ << value;
  }
  YAML::Emitter& out_;
};

}  // namespace internal

// Fills `options` from the YAML map `node` (missing keys keep their defaults). `file` names
// the source in errors; `section` prefixes keys in errors ("tracking.min_confidence").
template <typename Options>
void ReadOptions(const YAML::Node& node, const std::string& file, const std::string& section,
                 Options* options) {
  internal::ReadValue(node, file, section, *options);
}

// Emits `options` as a YAML map with every field.
template <typename Options>
void WriteOptions(YAML::Emitter& out, const Options& options) {
  Options copy = options;
  internal::FieldWriter writer(out);
  out << YAML::BeginMap;
  copy.VisitFields(writer);
  out << YAML::EndMap;
}

}  // namespace mvtrack
