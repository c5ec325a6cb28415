#pragma once
// A thin pull reader over libyaml's event API for the large TSD files (detections,
// trajectories): no document tree, one event at a time, every error a ParseError with the
// file and the 1-based line of the offending event. Internal to the io module.

#include <iosfwd>
#include <string>
#include <string_view>

#include <yaml.h>

namespace mvtrack {

class YamlEventReader {
 public:
  YamlEventReader(std::istream& in, std::string source_name);
  ~YamlEventReader();
  YamlEventReader(const YamlEventReader&) = delete;
  YamlEventReader& operator=(const YamlEventReader&) = delete;

  // Advances to the next event. Malformed YAML (including a truncated file) is a ParseError
  // at libyaml's problem mark.
  yaml_event_type_t Next();
  yaml_event_type_t type() const { return event_.type; }
  // 1-based line where the current event starts.
  int line() const { return static_cast<int>(event_.start_mark.line) + 1; }
  const std::string& source_name() const { return source_name_; }

  // The current event's scalar text (only valid while type() == YAML_SCALAR_EVENT).
  std::string_view scalar() const;
  // A quoted scalar is a string even when its text looks like a number.
  bool scalar_is_quoted() const;
  // A plain `null`, `~` or empty scalar.
  bool scalar_is_null() const;

  // Reads STREAM_START and DOCUMENT_START; false when the stream has no document (an empty
  // file or only comments).
  bool BeginDocument();
  // Reads DOCUMENT_END and STREAM_END; a second document is an error.
  void EndDocument();

  // Next() and require `type`, else ParseError "<what>: expected <expected>, got <event>".
  void Expect(yaml_event_type_t expected, std::string_view what);
  // Next() and require a plain scalar that is a finite number.
  double NextNumber(std::string_view what);
  // Next() and require a plain scalar that is an integer.
  long long NextInteger(std::string_view what);
  // Interprets the current scalar event as a finite number / integer.
  double CurrentNumber(std::string_view what) const;
  long long CurrentInteger(std::string_view what) const;

  // Prefix of every later error message (e.g. "frame '12'"); empty for none.
  void SetContext(std::string context) { context_ = std::move(context); }

  // Throws ParseError at the current event's line.
  [[noreturn]] void Fail(std::string_view what) const;
  // Name of the current event for messages ("a list", "a map", "'abc'", "end of file").
  std::string Describe() const;

 private:
  std::string source_name_;
  std::string context_;
  yaml_parser_t parser_{};
  yaml_event_t event_{};
  bool have_event_ = false;
};

// Name of an event type as a YAML user sees it ("a list", "the end of a list", …).
const char* DescribeYamlEvent(yaml_event_type_t type);

}  // namespace mvtrack
