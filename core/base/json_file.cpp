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

// A reading of the text without building it that stops at the first key an object has twice.
// (nlohmann's parser callback could do this while parsing, but with a callback its DOM builder
// rescans the enclosing array at the end of every object: quadratic, 70 s for a 143 MB graph.)
class DuplicateKeys : public nlohmann::json_sax<nlohmann::json> {
 public:
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override {
    seen_.emplace_back();
    path_.push_back(last_key_);
    return true;
  }
  bool end_object() override {
    if (!seen_.empty()) seen_.pop_back();
    if (!path_.empty()) path_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    last_key_.clear();  // objects in an array are no key's value
    return true;
  }
  bool end_array() override { return true; }
  bool key(string_t& k) override {
    last_key_ = k;
    if (!seen_.empty() && !seen_.back().insert(k).second) {
      std::string inside;
      for (std::size_t i = 1; i < path_.size(); ++i)
        if (!path_[i].empty()) inside += (inside.empty() ? "" : " > ") + path_[i];
      throw DuplicateKey{k, inside};
    }
    return true;
  }
  // Syntax errors are reported by the parse that follows, with the byte.
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  // The keys seen in each object being read, and the key each one is the value of.
  std::vector<std::set<std::string>> seen_;
  std::vector<std::string> path_;
  std::string last_key_;
};

}  // namespace

nlohmann::json parse_json_file(std::string_view text, const std::string& file) {
  using json = nlohmann::json;
  try {
    DuplicateKeys check;
    json::sax_parse(text.begin(), text.end(), &check);
    return json::parse(text.begin(), text.end());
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
