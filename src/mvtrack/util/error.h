#pragma once
// Typed errors. Bad input (a user's file or option) throws one of these, naming the file,
// the line or key and what was expected; `main` catches them once and exits 1. Bugs fail
// an MVTRACK_CHECK instead, which throws InternalError and exits 2.

#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace mvtrack {

// Base of every error that is the user's input's fault (exit code 1).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that does not exist or cannot be read/written.
class FileError : public InputError {
 public:
  using InputError::InputError;
};

// A file whose content is malformed. The message reads "file:line: key: expected X, got Y".
class ParseError : public InputError {
 public:
  ParseError(const std::string& file, int line, const std::string& what)
      : InputError(line > 0 ? fmt::format("{}:{}: {}", file, line, what)
                            : fmt::format("{}: {}", file, what)),
        file_(file),
        line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

// An option value out of range, or options that contradict each other.
class OptionError : public InputError {
 public:
  using InputError::InputError;
};

// Data that is well-formed but cannot be processed (too few points, frame counts that disagree).
class DataError : public InputError {
 public:
  using InputError::InputError;
};

// Bad content of data that came from `source` (a file; empty when the data was built in memory):
// a ParseError naming the file and line when there is a file, else a DataError.
[[noreturn]] inline void ThrowDataError(const std::string& source, int line, const std::string& what) {
  if (!source.empty()) throw ParseError(source, line, what);
  throw DataError(what);
}

// A violated internal invariant: a bug in mvtrack (exit code 2).
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace mvtrack

#define MVTRACK_CHECK(cond)                                                               \
  do {                                                                                    \
    if (!(cond))                                                                          \
      throw ::mvtrack::InternalError(                                                     \
          ::fmt::format("{}:{}: check failed: {}", __FILE__, __LINE__, #cond));           \
  } while (false)

#define MVTRACK_CHECK_MSG(cond, ...)                                                      \
  do {                                                                                    \
    if (!(cond))                                                                          \
      throw ::mvtrack::InternalError(::fmt::format("{}:{}: check failed: {}: {}",         \
                                                   __FILE__, __LINE__, #cond,             \
                                                   ::fmt::format(__VA_ARGS__)));          \
  } while (false)

// Throws OptionError when an option check fails: for XOptions::Check().
#define MVTRACK_CHECK_OPTION(cond, ...)                                                   \
  do {                                                                                    \
    if (!(cond)) throw ::mvtrack::OptionError(::fmt::format(__VA_ARGS__));                \
  } while (false)
