#pragma once
// Whole-file reading and atomic writing shared by all formats.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace mg {

/// Largest file any reader accepts (studio takes are far smaller; this bounds memory on
/// hostile input such as a device file or a sparse file claiming terabytes).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{2} << 30;

/// Reads a whole file into memory. Throws ParseError naming the file when it is missing,
/// not a regular file, unreadable, or larger than kMaxInputFileBytes.
std::string read_file(const std::filesystem::path& path);

/// Writes to a temporary file beside `path` and renames it over `path`, so a crash or an error
/// never leaves a half-written file. The temporary file is created exclusively under a name no
/// one can guess (a link planted beside `path` is never followed), and a link at `path` itself
/// is replaced, not written through. A new file gets the permissions the umask gives, a
/// replaced one keeps its own. Throws ParseError naming the file on failure, leaving `path` as
/// it was.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace mg
