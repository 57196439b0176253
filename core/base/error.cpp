#include "core/base/error.h"

#include <fmt/format.h>

#include "core/base/text.h"

namespace mg {
namespace {
// A message quotes names and bytes from files: none of them reaches a terminal raw.
std::string describe(const std::string& raw_file, const FileLocation& where, const std::string& raw_msg) {
  const std::string file = text::sanitize_utf8(raw_file), msg = text::sanitize_utf8(raw_msg);
  if (where.line) return fmt::format("{}:line {}: {}", file, *where.line, msg);
  if (where.byte_offset) return fmt::format("{}:byte {}: {}", file, *where.byte_offset, msg);
  return fmt::format("{}: {}", file, msg);
}
}  // namespace

ParseError::ParseError(std::string file, FileLocation where, std::string message)
    : std::runtime_error(describe(file, where, message)),
      file_(std::move(file)),
      where_(where),
      message_(std::move(message)) {}

}  // namespace mg
