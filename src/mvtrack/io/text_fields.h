#pragma once
// Strict number parsing for the line-based interoperability formats (MOTChallenge,
// ultralytics labels, projection-matrix text). Every failure is a ParseError that names the
// file, the line, the column (1-based field number) and what was expected.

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

}  // namespace mvtrack
