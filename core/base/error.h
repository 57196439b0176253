#pragma once
// Errors raised by every reader and writer in core. A ParseError always names the file, the
// place in it (a line, or a byte offset for binary formats) and what was expected there, so
// that one line of output is enough for a user to find the problem.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace mg {

/// Where in a file a problem was found. Text formats give a 1-based line, binary formats a
/// 0-based byte offset; both may be absent when the problem concerns the whole file.
struct FileLocation {
  std::optional<std::int64_t> line;
  std::optional<std::int64_t> byte_offset;

  static FileLocation at_line(std::int64_t l) { return {l, std::nullopt}; }
  static FileLocation at_byte(std::int64_t b) { return {std::nullopt, b}; }
};

/// A file could not be read (missing, unreadable, too large) or its content is not what the
/// format requires. what() reads "FILE:line N: MESSAGE" or "FILE:byte N: MESSAGE".
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, FileLocation where, std::string message);

  const std::string& file() const noexcept { return file_; }
  const FileLocation& where() const noexcept { return where_; }
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  FileLocation where_;
  std::string message_;
};

/// A value given by the caller (not a file) is out of range.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Long work stopped because its progress callback asked it to. Nothing it was writing is kept.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace mg
