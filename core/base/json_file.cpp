#include "core/base/json_file.h"

#include <new>
#include <set>
#include <vector>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/text.h"

namespace mg {
namespace {

struct DuplicateKey {
  std::string key, inside;
};

}  // namespace

nlohmann::json parse_json_file(std::string_view text, const std::string& file) {
  using json = nlohmann::json;
  // The keys seen in each object being read, and the key each one is the value of.
  std::vector<std::set<std::string>> seen;
  std::vector<std::string> path;
  std::string last_key;
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        seen.emplace_back();
        path.push_back(last_key);
        break;
      case json::parse_event_t::object_end:
        if (!seen.empty()) seen.pop_back();
        if (!path.empty()) path.pop_back();
        break;
      case json::parse_event_t::key: {
        last_key = parsed.get<std::string>();
        if (!seen.empty() && !seen.back().insert(last_key).second) {
          std::string inside;
          for (std::size_t i = 1; i < path.size(); ++i)
            if (!path[i].empty()) inside += (inside.empty() ? "" : " > ") + path[i];
          throw DuplicateKey{last_key, inside};
        }
        break;
      }
      case json::parse_event_t::array_start:
        last_key.clear();  // objects in an array are no key's value
        break;
      default:
        break;
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), check);
  } catch (const DuplicateKey& d) {
    throw ParseError(file, {},
                     fmt::format("key \"{}\" appears twice in one object{}; keep one", text::sanitize_utf8(d.key),
                                 d.inside.empty() ? "" : " (in " + text::sanitize_utf8(d.inside) + ")"));
  } catch (const json::parse_error& e) {
    throw ParseError(file, FileLocation::at_byte(static_cast<std::int64_t>(e.byte)),
                     "not valid JSON: " + std::string(e.what()));
  } catch (const json::exception& e) {  // e.g. a number too large for any type (found by fuzz_project)
    throw ParseError(file, {}, "not valid JSON: " + std::string(e.what()));
  } catch (const std::bad_alloc&) {
    throw ParseError(file, {}, "not enough memory to read it");
  }
}

}  // namespace mg
