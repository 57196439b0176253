#pragma once
// Small text-scanning helpers shared by the text formats (BVH, ASF/AMC, CSV). They never throw;
// readers turn failures into ParseErrors with the file and line.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mg::text {

/// Parses the whole of `s` as a finite number; leading '+' and surrounding blanks allowed.
std::optional<double> to_double(std::string_view s);
/// Parses the whole of `s` as an integer.
std::optional<std::int64_t> to_int(std::string_view s);

std::string_view trim(std::string_view s);
/// The text without a leading UTF-8 byte order mark (spreadsheet exports start with one).
std::string_view strip_utf8_bom(std::string_view s);
bool iequals(std::string_view a, std::string_view b);
bool istarts_with(std::string_view s, std::string_view prefix);
std::string to_lower(std::string_view s);

/// Splits on blanks (space, tab, CR, vertical tab, form feed).
std::vector<std::string_view> split_ws(std::string_view line);
/// Splits a list such as "a, b,c" on `sep`, each item trimmed of blanks; empty items are dropped
/// when `skip_empty` ("a,,b" -> {"a", "b"}), else kept ("a,,b" -> {"a", "", "b"}; "" -> {}).
std::vector<std::string> split_list(std::string_view s, char sep = ',', bool skip_empty = true);
/// Splits one CSV record on commas; double quotes protect commas and "" is a quote. Fields are
/// trimmed of blanks and CR.
std::vector<std::string> split_csv(std::string_view line);

/// One CSV field: as it is, or in double quotes (quotes doubled) when it holds a comma, a quote,
/// a line break or leading or trailing blanks.
std::string csv_field(std::string_view s);
/// Text safe inside HTML elements and quoted attributes (& < > " ' escaped).
std::string html_escape(std::string_view s);
/// Standard base64 (RFC 4648, padded), for data: URIs.
std::string base64(std::string_view bytes);

/// Replaces bytes that are not valid UTF-8, and control characters (but tab), by '?', so names
/// and messages from hostile files can be printed to a terminal and stored in JSON safely.
std::string sanitize_utf8(std::string_view s);

/// Iterates over the lines of a text, 1-based line numbers, without the line terminator
/// (LF, CRLF or lone CR).
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  /// Returns false at the end of the text.
  bool next(std::string_view& line);
  std::int64_t line_number() const { return line_; }
  std::size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 0;
};

/// Whitespace-separated tokens with the line each one starts on (for BVH).
class Tokenizer {
 public:
  explicit Tokenizer(std::string_view text) : text_(text) {}
  /// Returns an empty view at the end of the text.
  std::string_view next();
  std::string_view peek();
  /// Line of the last token returned by next() (at the end of the text: of the last token).
  std::int64_t line() const { return token_line_; }
  bool at_end();
  /// Bytes not consumed yet (used to bound allocations against what the text can hold).
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  void skip_blanks();
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
  std::int64_t token_line_ = 1;
};

}  // namespace mg::text
