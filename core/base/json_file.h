#pragma once
// JSON as our files are read: one parser for projects and graphs that names the file and the
// byte of a syntax error, refuses a key given twice in one object (the standard leaves it open
// and nlohmann-json keeps the last, so a hand-edited file could silently lose a value), and
// turns running out of memory into an error naming the file.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace mg {

/// Throws ParseError naming `file`: "FILE:byte N: not valid JSON: ..." or "FILE: key "rate_hz"
/// appears twice in one object (in database)".
nlohmann::json parse_json_file(std::string_view text, const std::string& file);

}  // namespace mg
