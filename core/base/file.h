#pragma once
// Whole-file reading and atomic writing shared by all formats.
#include <cstddef>
#include <filesystem>
#include <new>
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

/// Throws ParseError(path, "not enough memory to read it").
[[noreturn]] void throw_out_of_memory(const std::filesystem::path& path);

/// Reads a file with `parse(text)` and turns running out of memory into a ParseError naming the
/// file, so that no reader ends a command with a bare "std::bad_alloc".
template <class Parse>
auto parse_file(const std::filesystem::path& path, Parse&& parse) -> decltype(parse(std::string())) {
  try {
    return parse(read_file(path));
  } catch (const std::bad_alloc&) {
    throw_out_of_memory(path);
  }
}

}  // namespace mg
