#include "core/base/error.h"

#include <fmt/format.h>

namespace mg {
namespace {
std::string describe(const std::string& file, const FileLocation& where, const std::string& msg) {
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
