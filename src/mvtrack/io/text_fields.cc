#include "mvtrack/io/text_fields.h"

#include <charconv>
#include <cmath>
#include <istream>

#include <fmt/format.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

std::string_view Trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

[[noreturn]] void ThrowField(const FieldLocation& where, std::string_view field, const char* expected) {
  throw ParseError(where.source_name ? *where.source_name : std::string("<input>"), where.line,
                   fmt::format("column {} ({}): expected {}, got '{}'", where.column, where.what, expected,
                               field));
}

}  // namespace

std::vector<std::string_view> SplitFields(std::string_view line, bool comma_separated) {
  std::vector<std::string_view> fields;
  line = Trim(line);
  if (line.empty()) return fields;
  if (comma_separated) {
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      fields.push_back(Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return fields;
  }
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

double ParseFiniteDoubleField(std::string_view field, const FieldLocation& where) {
  double value = 0.0;
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  // from_chars rejects a leading '+', which some writers emit.
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (field.empty() || ec != std::errc() || ptr != end) ThrowField(where, field, "a number");
  if (!std::isfinite(value)) ThrowField(where, field, "a finite number");
  return value;
}

long ParseIntegerField(std::string_view field, const FieldLocation& where) {
  const double value = ParseFiniteDoubleField(field, where);
  if (value != std::floor(value) || std::abs(value) > 1e15) ThrowField(where, field, "an integer");
  return static_cast<long>(value);
}

std::string_view StripComment(std::string_view line) {
  const size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  return Trim(line);
}

int ForEachDataLine(std::istream& in, const std::string& source_name, FieldSeparator separator,
                    const std::function<void(const DataLine&)>& handle) {
  std::string line;
  DataLine data;
  while (std::getline(in, line)) {
    ++data.number;
    data.content = StripComment(line);
    if (data.content.empty()) continue;
    const bool commas = separator == FieldSeparator::kComma ||
                        (separator == FieldSeparator::kCommaOrWhitespace &&
                         data.content.find(',') != std::string_view::npos);
    data.fields = SplitFields(data.content, commas);
    handle(data);
  }
  if (in.bad()) throw FileError(source_name + ": read error");
  return data.number;
}

}  // namespace mvtrack
