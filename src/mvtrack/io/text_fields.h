#pragma once
// Strict number parsing for the line-based interoperability formats (MOTChallenge,
// ultralytics labels, projection-matrix text). Every failure is a ParseError that names the
// file, the line, the column (1-based field number) and what was expected.

#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace mvtrack {

// Where a field came from, for error messages.
struct FieldLocation {
  const std::string* source_name = nullptr;
  int line = 0;
  int column = 0;        // 1-based field number on the line
  const char* what = "";  // e.g. "bb_left"
};

// Splits `line` at any of `separators` (runs of whitespace count as one separator; a comma
// is one separator each, so "1,,2" has an empty middle field). Leading/trailing whitespace
// of each field is removed.
std::vector<std::string_view> SplitFields(std::string_view line, bool comma_separated);

// The whole field as a finite double; throws ParseError otherwise ("nan", "1e999", "abc").
double ParseFiniteDoubleField(std::string_view field, const FieldLocation& where);
// The whole field as an integer (a number with a fractional part such as "3.5" is an error;
// "3.0" is accepted because MOT files written by numpy often carry it).
long ParseIntegerField(std::string_view field, const FieldLocation& where);

// Removes a '#' comment and surrounding whitespace.
std::string_view StripComment(std::string_view line);

// How the fields of a data line are separated.
enum class FieldSeparator {
  kComma,              // "1,,2" has three fields
  kWhitespace,         // runs of blanks/tabs are one separator
  kCommaOrWhitespace,  // per line: commas when the line has one, else whitespace (MOT files)
};

// One non-empty line of a line-based text file, after its comment was removed.
struct DataLine {
  int number = 0;                        // 1-based line number in the file
  std::string_view content;              // without comment and surrounding whitespace
  std::vector<std::string_view> fields;  // `content` split at the separator
};

// The one reading loop of the line-based formats: calls `handle` for every line that is not
// empty after StripComment (CR of CRLF files removed), in file order, then throws FileError
// when the stream failed. Returns the number of the last line read (0 for an empty file).
int ForEachDataLine(std::istream& in, const std::string& source_name, FieldSeparator separator,
                    const std::function<void(const DataLine&)>& handle);

}  // namespace mvtrack
