#pragma once
// File helpers: every output is written to a temporary file beside the target and renamed
// over it, so a crash never leaves half a file.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace mvtrack {

// Calls `write(stream)` on a temporary file in the target's folder, flushes, checks the
// stream and renames it to `path`. On any failure (including an exception thrown by
// `write`) the temporary file is removed, the target is left untouched and the error
// propagates (FileError for I/O failures). Creates the parent folder if needed.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);

// Opens `path` for reading or throws FileError naming it.
std::ifstream OpenForReading(const std::filesystem::path& path);

// Reads a whole file into a string or throws FileError.
std::string ReadFileToString(const std::filesystem::path& path);

}  // namespace mvtrack
