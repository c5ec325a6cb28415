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
// std::vector<double>, std::vector<int>, std::vector<std::string>, nested structs that
// have VisitFields themselves, and enums (and lists of them) that name their values with an
// `EnumNames(E)` function found by argument-dependent lookup:
//
//   enum class MotionKind { kRestMove, kConstantVelocity };
//   constexpr std::span<const EnumName<MotionKind>> EnumNames(MotionKind) { ... }
//
// read and written by name ("rest_move"); any other name is a ParseError listing the allowed
// ones. A struct that moved keys lists them in `static std::span<const RenamedKey>
// RenamedKeys()`: an old key in a file is an error naming its new place, so an old config never
// silently changes meaning. Any other unknown key suggests the nearest known one.

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mvtrack/util/error.h"

namespace mvtrack {

template <typename T>
concept HasVisitFields = requires(T& t) {
  t.VisitFields(std::declval<int (&)(const char*, int&)>());
};

// One value of an enum option and its name in files.
template <typename E>
struct EnumName {
  E value;
  const char* name;
};

template <typename T>
concept NamedEnum = std::is_enum_v<T> && requires(T t) {
  { EnumNames(t) } -> std::convertible_to<std::span<const EnumName<T>>>;
};

// The file name of an enum value ("?" for a value without one: a bug).
template <NamedEnum E>
const char* EnumToString(E value) {
  for (const EnumName<E>& n : EnumNames(value))
    if (n.value == value) return n.name;
  return "?";
}

// The value named `name`, or nullopt for a name the enum does not have.
template <NamedEnum E>
std::optional<E> EnumFromString(std::string_view name) {
  for (const EnumName<E>& n : EnumNames(E{}))
    if (name == n.name) return n.value;
  return std::nullopt;
}

// "a, b or c": the allowed names, for messages and option descriptions.
template <NamedEnum E>
std::string EnumNameList() {
  const auto names = EnumNames(E{});
  std::string list;
  for (size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string(names[i].name);
  return list;
}

// A key that moved: `old_key` of this struct's section is now `new_key` (a dotted path from the
// same section, e.g. "measurement.sigma_px"); `note` says what else changed (may be empty).
struct RenamedKey {
  const char* old_key;
  const char* new_key;
  const char* note = "";
};

template <typename T>
concept HasRenamedKeys = requires {
  { T::RenamedKeys() } -> std::convertible_to<std::span<const RenamedKey>>;
};

// Edit distance (insertions, deletions, substitutions), for "did you mean" suggestions.
inline size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The candidate nearest to `key` when it is near enough to be a slip (at most a third of its
// letters, at least 2, differ; or one contains the other); empty otherwise.
inline std::string NearestKey(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, key.size() / 3) + 1;
  for (const std::string& c : candidates) {
    size_t d = EditDistance(key, c);
    if (d >= best_distance && key.size() >= 4 && (c.find(key) != std::string::npos || key.find(c) != std::string::npos))
      d = best_distance - 1;
    if (d < best_distance) best_distance = d, best = c;
  }
  return best;
}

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
  FieldReader(const YAML::Node& map, std::string file, std::string section,
              std::span<const RenamedKey> renamed = {})
      : map_(map), file_(std::move(file)), section_(std::move(section)), renamed_(renamed) {}

  template <typename T>
  void operator()(const char* name, T& field, const char* /*doc*/) {
    (*this)(name, field);
  }
  template <typename T>
  void operator()(const char* name, T& field) {
    known_.emplace_back(name);
    const YAML::Node child = map_[name];
    // An absent key, or one with no value (`hypotheses:`), keeps the defaults.
    if (!child || child.IsNull()) return;
    // A key that was a value and is now a section (`hypotheses: 32` -> `hypotheses: {count: 32}`).
    if constexpr (HasVisitFields<T>) {
      if (!child.IsMap() && !child.IsNull())
        for (const RenamedKey& r : renamed_)
          if (name == std::string(r.old_key)) throw Moved(child, r);
    }
    ReadValue(child, file_, Path(name), field);
  }

  // Throws when the map has a key that no field claimed: naming its new place when it moved,
  // else the nearest known key.
  void CheckNoUnknownKeys() const {
    for (const auto& kv : map_) {
      if (!kv.first.IsScalar())
        throw ParseError(file_, YamlLine(kv.first),
                         fmt::format("{}: expected a key name, got a {}", section_.empty() ? "map" : section_,
                                     kv.first.IsSequence() ? "list" : kv.first.IsMap() ? "map" : "null"));
      const std::string key = kv.first.Scalar();
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      for (const RenamedKey& r : renamed_)
        if (key == r.old_key) throw Moved(kv.first, r);
      const std::string nearest = NearestKey(key, known_);
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      throw ParseError(file_, YamlLine(kv.first),
                       fmt::format("unknown key '{}'{}{} (known keys: {})", key,
                                   section_.empty() ? "" : " in '" + section_ + "'",
                                   nearest.empty() ? "" : fmt::format(": did you mean '{}'?", nearest), list));
    }
  }

 private:
  std::string Path(const std::string& key) const { return section_.empty() ? key : section_ + "." + key; }
  ParseError Moved(const YAML::Node& at, const RenamedKey& r) const {
    return ParseError(file_, YamlLine(at),
                      fmt::format("'{}' has moved: it is now '{}'{}{}", Path(r.old_key),
                                  std::string(r.new_key).find(' ') == std::string::npos ? Path(r.new_key) : r.new_key,
                                  *r.note ? "; " : "", r.note));
  }

  const YAML::Node& map_;
  std::string file_;
  std::string section_;
  std::span<const RenamedKey> renamed_;
  std::vector<std::string> known_;
};

template <NamedEnum E>
E ConvertEnum(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node.IsScalar())
    throw ParseError(file, YamlLine(node), fmt::format("{}: expected one of {}", key, EnumNameList<E>()));
  if (const std::optional<E> value = EnumFromString<E>(node.Scalar())) return *value;
  throw ParseError(file, YamlLine(node),
                   fmt::format("{}: expected {}, got '{}'", key, EnumNameList<E>(), node.Scalar()));
}

template <typename T>
struct IsEnumList : std::false_type {};
template <NamedEnum E>
struct IsEnumList<std::vector<E>> : std::true_type {};

template <typename T>
void ReadValue(const YAML::Node& node, const std::string& file, const std::string& key, T& out) {
  if constexpr (HasVisitFields<T>) {
    if (!node.IsMap())
      throw ParseError(file, YamlLine(node), fmt::format("{}: expected a map", key));
    std::span<const RenamedKey> renamed;
    if constexpr (HasRenamedKeys<T>) renamed = T::RenamedKeys();
    FieldReader reader(node, file, key, renamed);
    out.VisitFields(reader);
    reader.CheckNoUnknownKeys();
  } else if constexpr (NamedEnum<T>) {
    out = ConvertEnum<T>(node, file, key);
  } else if constexpr (IsEnumList<T>::value) {
    if (!node.IsSequence())
      throw ParseError(file, YamlLine(node), fmt::format("{}: expected a list", key));
    out.clear();
    for (const auto& item : node) out.push_back(ConvertEnum<typename T::value_type>(item, file, key));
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
                         std::is_same_v<T, std::vector<std::string>> || IsEnumList<T>::value) {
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
    else if constexpr (NamedEnum<T>) out_ << EnumToString(value);
    else out_ << value;
  }
  YAML::Emitter& out_;
};

}  // namespace internal

// Fills `options` from the YAML map `node` (missing keys keep their defaults). `file` names
// the source in errors; `section` prefixes keys in errors ("tracking.input.min_confidence").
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
