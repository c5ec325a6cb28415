#pragma once
// File helpers: every output is written to a temporary file beside the target and renamed
// over it, so a crash never leaves half a file.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace mvtrack {

// Calls `write(stream)` on a temporary file in the target's folder, flushes, checks the
// stream and renames it to `path`. On any failure (including an exception thrown by
// `write`) the temporary file is removed, the target is left untouched and the error
// propagates (FileError for I/O failures). Creates the parent folder if needed.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);

// The first half of WriteFileAtomically, for outputs that must change together (a YAML and its
// CSV): Write() fills the temporary file, Commit() renames it over the target. A StagedFile
// destroyed uncommitted removes its temporary file and leaves the target untouched, so a
// failure in either of two files keeps both old ones.
class StagedFile {
 public:
  explicit StagedFile(std::filesystem::path path);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  // Throws FileError (naming the target and the system's reason) when the file cannot be written.
  void Write(const std::function<void(std::ostream&)>& write);
  void Commit();  // after a successful Write()
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  bool written_ = false;
};

// Opens `path` for reading or throws FileError naming it.
std::ifstream OpenForReading(const std::filesystem::path& path);

// Reads a whole file into a string or throws FileError.
std::string ReadFileToString(const std::filesystem::path& path);

// 16 hex digits (64-bit FNV-1a) that tell two files' contents apart: what a record names a
// model by, so that output of one model is never resumed or mixed with another's. Not for
// security (anyone can make two files with one fingerprint).
std::string ContentFingerprint(std::string_view bytes);

}  // namespace mvtrack
