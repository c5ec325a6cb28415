#pragma once
// RFC 4180 CSV records (quoted fields with "" escapes, CRLF or LF) with strict typed field
// access; every error a ParseError naming the file, line and column. Internal to the io module.

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace mvtrack {

class CsvReader {
 public:
  CsvReader(std::istream& in, std::string source_name);

  // Reads the next record into fields(); false at the end of the input. Blank lines are skipped.
  bool Next();
  const std::vector<std::string>& fields() const { return fields_; }
  // 1-based line where the current record starts.
  int line() const { return record_line_; }
  const std::string& source_name() const { return source_name_; }

  // Reads the header record and requires exactly `columns`. An empty input is a ParseError.
  void ExpectHeader(const std::vector<std::string>& columns);
  // Same, accepting any of several namings of the same columns (the first is named in errors);
  // returns the index of the one found.
  size_t ExpectHeaderOneOf(const std::vector<std::vector<std::string>>& alternatives);
  // Requires the current record to have as many fields as the header.
  void CheckFieldCount() const;

  double Double(size_t column) const;  // finite number
  long long Integer(size_t column) const;
  const std::string& Text(size_t column) const { return fields_.at(column); }

  [[noreturn]] void Fail(size_t column, std::string_view what) const;

 private:
  std::string source_name_;
  std::string text_;
  size_t pos_ = 0;
  int line_ = 1;
  int record_line_ = 0;
  std::vector<std::string> fields_;
  std::vector<std::string> header_;
};

}  // namespace mvtrack
