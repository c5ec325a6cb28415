#pragma once
// Text helpers shared by the io module's hand-written readers and writers (detections,
// trajectories, CSV files): exact number formatting and parsing, and quoting of names for
// YAML and CSV. Internal to the io module.

#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace mvtrack {

// Appends the shortest decimal form that reads back as the same double. Exponent forms get a
// '.' ("1.0e-05"), because PyYAML (YAML 1.1) reads "1e-05" as a string. A non-finite
// `value` throws DataError (writers check their records first to name the culprit).
void AppendDouble(fmt::memory_buffer& out, double value);
std::string FormatDouble(double value);
// 17 significant digits, also PyYAML-safe: for files people diff across tools.
void AppendDouble17(fmt::memory_buffer& out, double value);

// `text` as a YAML scalar that reads back as the same string in block and flow context:
// plain when that is unambiguous (letters first, then letters, digits, '-', '_', '.', '/',
// and not a YAML 1.1 boolean/null word), else double-quoted with escapes.
std::string YamlScalar(std::string_view text);

// `text` without a leading '+' (which from_chars does not take) unless another sign follows:
// "+-1" and "++1" stay, and are then no number.
std::string_view WithoutLeadingPlus(std::string_view text);

// Parses the whole of `text` as a number (decimal or exponent form, optional sign); nullopt
// for anything else, including YAML's ".inf"/".nan" spellings. May return non-finite values
// for "inf"/"nan": callers reject those with their own message.
std::optional<double> TryParseDouble(std::string_view text);
// Parses the whole of `text` as a decimal integer (optional sign).
std::optional<long long> TryParseInteger(std::string_view text);

// `text` as a CSV field (RFC 4180): quoted when it holds a comma, quote, CR or LF.
std::string CsvField(std::string_view text);

}  // namespace mvtrack
