// Writing a file so that a reader (or a crash) sees either the old or the new contents,
// never a mix: write a temporary file beside it, fsync it, rename it over the file, fsync
// the directory.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace kurmet::control::fuzzy {

/// The temporary file WriteFileAtomically uses: path + ".tmp" (one writer per file). A stale
/// one left by a crash is overwritten by the next write.
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);

/// Throws std::runtime_error naming the file and the system error; the file at path is then
/// unchanged.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

/// The whole file; throws std::runtime_error naming the file if it cannot be read.
std::string ReadWholeFile(const std::filesystem::path& path);

}  // namespace kurmet::control::fuzzy
