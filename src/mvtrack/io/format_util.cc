#include "mvtrack/io/format_util.h"

#include <array>
#include <charconv>
#include <cmath>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// Inserts ".0" before the exponent of "1e-05"-like output (PyYAML needs the '.').
void FixExponentForm(fmt::memory_buffer& out, size_t start) {
  const std::string_view written(out.data() + start, out.size() - start);
  const size_t e = written.find_first_of("eE");
  if (e == std::string_view::npos || written.find('.') != std::string_view::npos) return;
  const std::string exponent(written.substr(e));
  out.resize(start + e);
  out.append(std::string_view(".0"));
  out.append(exponent);
}

bool IsPlainSafeChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_' || c == '.' || c == '/';
}

bool IsYamlReservedWord(std::string_view text) {
  static constexpr std::array<std::string_view, 22> kWords = {
      "y", "Y", "n", "N", "yes", "Yes", "YES", "no", "No", "NO", "true", "True", "TRUE",
      "false", "False", "FALSE", "on", "On", "ON", "off", "Off", "OFF"};
  for (const auto& w : kWords)
    if (text == w) return true;
  return text == "null" || text == "Null" || text == "NULL";
}

// Writers check their records first and name the record (CheckFiniteTracklets, ...); this is
// the backstop for a value no such check covers: still the user's data, so a typed error.
[[noreturn]] void ThrowNonFinite(double value) {
  throw DataError(fmt::format("cannot write the non-finite number {}; nothing was written", value));
}

}  // namespace

void AppendDouble(fmt::memory_buffer& out, double value) {
  if (!std::isfinite(value)) ThrowNonFinite(value);
  const size_t start = out.size();
  fmt::format_to(std::back_inserter(out), "{}", value);
  FixExponentForm(out, start);
}

std::string FormatDouble(double value) {
  fmt::memory_buffer out;
  AppendDouble(out, value);
  return fmt::to_string(out);
}

void AppendDouble17(fmt::memory_buffer& out, double value) {
  if (!std::isfinite(value)) ThrowNonFinite(value);
  const size_t start = out.size();
  fmt::format_to(std::back_inserter(out), "{:.17g}", value);
  FixExponentForm(out, start);
}

std::string YamlScalar(std::string_view text) {
  bool plain = !text.empty() && ((text[0] >= 'a' && text[0] <= 'z') || (text[0] >= 'A' && text[0] <= 'Z')) &&
               !IsYamlReservedWord(text);
  for (const char c : text) plain = plain && IsPlainSafeChar(c);
  if (plain) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (u < 0x20 || u == 0x7f) {
      quoted += fmt::format("\\x{:02x}", u);
    } else {
      quoted += c;
    }
  }
  quoted += '"';
  return quoted;
}

std::string_view WithoutLeadingPlus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '+' && text[1] != '-') text.remove_prefix(1);
  return text;
}

std::optional<double> TryParseDouble(std::string_view text) {
  // from_chars rejects a leading '+', which YAML and CSV writers may emit.
  text = WithoutLeadingPlus(text);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<long long> TryParseInteger(std::string_view text) {
  text = WithoutLeadingPlus(text);
  if (text.empty()) return std::nullopt;
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string CsvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

}  // namespace mvtrack
