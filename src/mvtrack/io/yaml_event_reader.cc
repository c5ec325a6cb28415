#include "mvtrack/io/yaml_event_reader.h"

#include <cmath>
#include <istream>

#include "mvtrack/io/format_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// libyaml's read callback: 1 on success (0 bytes at end of file), 0 on a stream error.
int ReadFromStream(void* data, unsigned char* buffer, size_t size, size_t* size_read) {
  auto* in = static_cast<std::istream*>(data);
  in->read(reinterpret_cast<char*>(buffer), static_cast<std::streamsize>(size));
  *size_read = static_cast<size_t>(in->gcount());
  return in->bad() ? 0 : 1;
}

std::string Shorten(std::string_view text) {
  constexpr size_t kMaxShown = 40;
  if (text.size() <= kMaxShown) return std::string(text);
  return std::string(text.substr(0, kMaxShown)) + "…";
}

}  // namespace

const char* DescribeYamlEvent(yaml_event_type_t type) {
  switch (type) {
    case YAML_NO_EVENT: return "nothing";
    case YAML_STREAM_START_EVENT: return "the start of the file";
    case YAML_STREAM_END_EVENT: return "the end of the file";
    case YAML_DOCUMENT_START_EVENT: return "a new document";
    case YAML_DOCUMENT_END_EVENT: return "the end of the document";
    case YAML_ALIAS_EVENT: return "an alias";
    case YAML_SCALAR_EVENT: return "a scalar";
    case YAML_SEQUENCE_START_EVENT: return "a list";
    case YAML_SEQUENCE_END_EVENT: return "the end of a list";
    case YAML_MAPPING_START_EVENT: return "a map";
    case YAML_MAPPING_END_EVENT: return "the end of a map";
  }
  return "an unknown event";
}

YamlEventReader::YamlEventReader(std::istream& in, std::string source_name)
    : source_name_(std::move(source_name)) {
  MVTRACK_CHECK(yaml_parser_initialize(&parser_) == 1);
  yaml_parser_set_input(&parser_, &ReadFromStream, &in);
}

YamlEventReader::~YamlEventReader() {
  if (have_event_) yaml_event_delete(&event_);
  yaml_parser_delete(&parser_);
}

yaml_event_type_t YamlEventReader::Next() {
  if (have_event_) {
    yaml_event_delete(&event_);
    have_event_ = false;
  }
  if (yaml_parser_parse(&parser_, &event_) != 1) {
    const yaml_mark_t& mark = parser_.problem_mark;
    std::string what = parser_.error == YAML_READER_ERROR ? "cannot read the file (I/O error or invalid UTF-8)"
                                                          : "invalid YAML";
    if (parser_.problem) what += fmt::format(": {}", parser_.problem);
    if (parser_.context) what += fmt::format(" {}", parser_.context);
    what += fmt::format(" (column {})", mark.column + 1);
    throw ParseError(source_name_, static_cast<int>(mark.line) + 1, what);
  }
  have_event_ = true;
  return event_.type;
}

std::string_view YamlEventReader::scalar() const {
  MVTRACK_CHECK(have_event_ && event_.type == YAML_SCALAR_EVENT);
  return std::string_view(reinterpret_cast<const char*>(event_.data.scalar.value), event_.data.scalar.length);
}

bool YamlEventReader::scalar_is_quoted() const {
  const yaml_scalar_style_t style = event_.data.scalar.style;
  return style == YAML_SINGLE_QUOTED_SCALAR_STYLE || style == YAML_DOUBLE_QUOTED_SCALAR_STYLE ||
         style == YAML_LITERAL_SCALAR_STYLE || style == YAML_FOLDED_SCALAR_STYLE;
}

bool YamlEventReader::scalar_is_null() const {
  if (scalar_is_quoted()) return false;
  const std::string_view s = scalar();
  return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL";
}

std::string YamlEventReader::Describe() const {
  if (!have_event_) return "nothing";
  if (event_.type == YAML_SCALAR_EVENT) {
    if (scalar_is_null()) return "null";
    return scalar_is_quoted() ? fmt::format("the string '{}'", Shorten(scalar()))
                              : fmt::format("'{}'", Shorten(scalar()));
  }
  return DescribeYamlEvent(event_.type);
}

void YamlEventReader::Fail(std::string_view what) const {
  const std::string message = context_.empty() ? std::string(what) : fmt::format("{}: {}", context_, what);
  throw ParseError(source_name_, have_event_ ? line() : 0, message);
}

bool YamlEventReader::BeginDocument() {
  Expect(YAML_STREAM_START_EVENT, "file");
  if (Next() == YAML_STREAM_END_EVENT) return false;
  if (type() != YAML_DOCUMENT_START_EVENT) Fail(fmt::format("expected a YAML document, got {}", Describe()));
  return true;
}

void YamlEventReader::EndDocument() {
  Expect(YAML_DOCUMENT_END_EVENT, "document");
  if (Next() != YAML_STREAM_END_EVENT) Fail("expected the end of the file, got a second YAML document");
}

void YamlEventReader::Expect(yaml_event_type_t expected, std::string_view what) {
  if (Next() != expected) Fail(fmt::format("{}: expected {}, got {}", what, DescribeYamlEvent(expected), Describe()));
}

double YamlEventReader::CurrentNumber(std::string_view what) const {
  if (type() != YAML_SCALAR_EVENT) Fail(fmt::format("{}: expected a number, got {}", what, Describe()));
  const std::string_view text = scalar();
  const std::optional<double> value = scalar_is_quoted() ? std::nullopt : TryParseDouble(text);
  if (!value) {
    // YAML spells infinities and NaN with a dot; name them so the user sees why.
    const bool non_finite = !scalar_is_quoted() && (text.find("inf") != std::string_view::npos ||
                                                    text.find("Inf") != std::string_view::npos ||
                                                    text.find("nan") != std::string_view::npos ||
                                                    text.find("NaN") != std::string_view::npos);
    if (non_finite) Fail(fmt::format("{}: expected a finite number, got '{}'", what, Shorten(text)));
    Fail(fmt::format("{}: expected a number, got {}", what, Describe()));
  }
  if (!std::isfinite(*value)) Fail(fmt::format("{}: expected a finite number, got '{}'", what, Shorten(text)));
  return *value;
}

long long YamlEventReader::CurrentInteger(std::string_view what) const {
  if (type() != YAML_SCALAR_EVENT) Fail(fmt::format("{}: expected an integer, got {}", what, Describe()));
  const std::optional<long long> value = scalar_is_quoted() ? std::nullopt : TryParseInteger(scalar());
  if (!value) Fail(fmt::format("{}: expected an integer, got {}", what, Describe()));
  return *value;
}

double YamlEventReader::NextNumber(std::string_view what) {
  Next();
  return CurrentNumber(what);
}

long long YamlEventReader::NextInteger(std::string_view what) {
  Next();
  return CurrentInteger(what);
}

}  // namespace mvtrack
