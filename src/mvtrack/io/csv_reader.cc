#include "mvtrack/io/csv_reader.h"

#include <cmath>
#include <sstream>

#include "mvtrack/io/format_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {

CsvReader::CsvReader(std::istream& in, std::string source_name) : source_name_(std::move(source_name)) {
  std::ostringstream ss;
  ss << in.rdbuf();
  text_ = ss.str();
}

bool CsvReader::Next() {
  fields_.clear();
  // Skip blank lines (a trailing newline, or CRLF files opened elsewhere).
  while (pos_ < text_.size() && (text_[pos_] == '\n' || text_[pos_] == '\r')) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  if (pos_ >= text_.size()) return false;
  record_line_ = line_;
  std::string field;
  bool in_quotes = false;
  bool was_quoted = false;
  while (pos_ < text_.size()) {
    const char c = text_[pos_++];
    if (in_quotes) {
      if (c == '"') {
        if (pos_ < text_.size() && text_[pos_] == '"') {
          field += '"';
          ++pos_;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line_;
        field += c;
      }
      continue;
    }
    if (c == '"') {
      if (!field.empty() || was_quoted)
        throw ParseError(source_name_, line_, fmt::format("column {}: quote inside an unquoted field", fields_.size() + 1));
      in_quotes = was_quoted = true;
    } else if (c == ',') {
      fields_.push_back(std::move(field));
      field.clear();
      was_quoted = false;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
      ++line_;
      break;
    } else {
      if (was_quoted)
        throw ParseError(source_name_, line_, fmt::format("column {}: text after a closing quote", fields_.size() + 1));
      field += c;
    }
  }
  if (in_quotes) throw ParseError(source_name_, record_line_, "unterminated quoted field (is the file truncated?)");
  fields_.push_back(std::move(field));
  return true;
}

void CsvReader::ExpectHeader(const std::vector<std::string>& columns) {
  std::string expected;
  for (const auto& c : columns) expected += (expected.empty() ? "" : ",") + c;
  if (!Next()) throw ParseError(source_name_, 0, "empty file: expected the header " + expected);
  if (fields_ != columns) throw ParseError(source_name_, record_line_, "expected the header " + expected);
  header_ = columns;
}

size_t CsvReader::ExpectHeaderOneOf(const std::vector<std::vector<std::string>>& alternatives) {
  MVTRACK_CHECK(!alternatives.empty());
  std::string expected;
  for (const auto& c : alternatives.front()) expected += (expected.empty() ? "" : ",") + c;
  if (!Next()) throw ParseError(source_name_, 0, "empty file: expected the header " + expected);
  for (size_t i = 0; i < alternatives.size(); ++i) {
    if (fields_ != alternatives[i]) continue;
    header_ = alternatives[i];
    return i;
  }
  throw ParseError(source_name_, record_line_, "expected the header " + expected);
}

void CsvReader::CheckFieldCount() const {
  if (fields_.size() != header_.size())
    throw ParseError(source_name_, record_line_,
                     fmt::format("expected {} fields, got {} (is the file truncated?)", header_.size(), fields_.size()));
}

void CsvReader::Fail(size_t column, std::string_view what) const {
  const std::string name = column < header_.size() ? header_[column] : fmt::format("column {}", column + 1);
  throw ParseError(source_name_, record_line_, fmt::format("{}: {}", name, what));
}

double CsvReader::Double(size_t column) const {
  const std::string& text = fields_.at(column);
  const std::optional<double> v = TryParseDouble(text);
  if (!v) Fail(column, fmt::format("expected a number, got '{}'", text));
  if (!std::isfinite(*v)) Fail(column, fmt::format("expected a finite number, got '{}'", text));
  return *v;
}

long long CsvReader::Integer(size_t column) const {
  const std::string& text = fields_.at(column);
  const std::optional<long long> v = TryParseInteger(text);
  if (!v) Fail(column, fmt::format("expected an integer, got '{}'", text));
  return *v;
}

}  // namespace mvtrack
