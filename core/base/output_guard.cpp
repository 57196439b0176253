#include "core/base/output_guard.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include <fmt/format.h>

#include "core/base/error.h"

namespace mg {
namespace {

constexpr std::size_t kSniffBytes = std::size_t{1} << 20;

// Collects the top-level keys of a JSON object (and the value of "format") from a prefix of a
// file; a prefix that ends mid-document is fine, parsing just stops there.
class TopLevelKeys : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::set<std::string> keys;
  std::string format;
  bool object = false;

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t& s) override {
    if (depth_ == 1 && last_key_ == "format") format = s;
    return true;
  }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override {
    if (depth_ == 0) object = true;
    ++depth_;
    return true;
  }
  bool key(string_t& k) override {
    if (depth_ == 1) {
      keys.insert(k);
      last_key_ = k;
    }
    return true;
  }
  bool end_object() override {
    --depth_;
    return true;
  }
  bool start_array(std::size_t) override {
    ++depth_;
    return depth_ > 1 || object;  // a top-level array is no file of ours; stop
  }
  bool end_array() override {
    --depth_;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  int depth_ = 0;
  std::string last_key_;
};

FileKind sniff_json(const std::string& head) {
  TopLevelKeys k;
  nlohmann::json::sax_parse(head, &k, nlohmann::json::input_format_t::json, false);
  if (k.format == "motion-graph-studio.graph") return FileKind::graph;
  if (k.format == "motion-graph-studio.walk") return FileKind::walk;
  if (k.format == "motion-graph-studio.search-trace") return FileKind::trace;
  if (k.format.empty() && k.keys.count("format_version") && k.keys.count("takes")) return FileKind::project;
  return FileKind::json;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

std::string_view describe(FileKind kind) {
  switch (kind) {
    case FileKind::missing:
      return "nothing";
    case FileKind::empty:
      return "an empty file";
    case FileKind::directory:
      return "a folder";
    case FileKind::special:
      return "a device, FIFO or socket";
    case FileKind::graph:
      return "a motion graph (.mggraph)";
    case FileKind::project:
      return "a project (.mgproj)";
    case FileKind::walk:
      return "a walk (JSON of mgtool play --walk)";
    case FileKind::trace:
      return "a search trace (JSON of mgtool play --trace)";
    case FileKind::bvh:
      return "a BVH motion";
    case FileKind::c3d:
      return "a C3D motion";
    case FileKind::asf:
      return "an Acclaim skeleton (ASF)";
    case FileKind::amc:
      return "an Acclaim motion (AMC)";
    case FileKind::png:
      return "a PNG image";
    case FileKind::manifest:
      return "a manifest CSV";
    case FileKind::csv:
      return "a CSV table";
    case FileKind::json:
      return "a JSON file";
    case FileKind::text:
      return "a text file";
    case FileKind::binary:
      return "a binary file";
  }
  return "a file";
}

FileKind sniff_file_kind(const std::filesystem::path& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return FileKind::missing;
  if (std::filesystem::is_directory(st)) return FileKind::directory;
  if (!std::filesystem::is_regular_file(st)) return FileKind::special;
  std::ifstream in(path, std::ios::binary);
  std::string head(kSniffBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  if (head.empty()) return std::filesystem::file_size(path, ec) == 0 ? FileKind::empty : FileKind::binary;

  if (head.size() >= 8 && head.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return FileKind::png;
  // C3D: the first word points at the parameter block, the second byte is the key 0x50.
  if (head.size() >= 512 && static_cast<unsigned char>(head[1]) == 0x50) return FileKind::c3d;
  const std::size_t first = head.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first == std::string::npos) return FileKind::text;
  if (head[first] == '{' || head[first] == '[') return sniff_json(head);
  const std::string start = lower(head.substr(first, 256));
  if (start.rfind("hierarchy", 0) == 0) return FileKind::bvh;
  if (start.rfind(":version", 0) == 0 || head.find(":bonedata") != std::string::npos) return FileKind::asf;
  if (start.find(":fully-specified") != std::string::npos || start.find(":degrees") != std::string::npos ||
      start.find(":radians") != std::string::npos)
    return FileKind::amc;
  if (head.find('\0') != std::string::npos) return FileKind::binary;
  const std::string line = lower(head.substr(first, head.find('\n', first) - first));
  if (line.rfind("take,", 0) == 0) return FileKind::manifest;
  // A table within its first lines (a Nexus export starts with a section name and a rate).
  std::size_t at = first;
  for (int n = 0; n < 5 && at < head.size(); ++n) {
    const std::size_t end = std::min(head.find('\n', at), head.size());
    if (head.find(',', at) < end) return FileKind::csv;
    at = end + 1;
  }
  return FileKind::text;
}

namespace {
std::optional<struct stat> stat_of(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return st;
}
FileIdentity identity_of(const struct stat& st) {
  return FileIdentity{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}
}  // namespace

std::optional<FileIdentity> file_identity(const std::filesystem::path& path) {
  const auto st = stat_of(path);
  if (!st) return std::nullopt;
  return identity_of(*st);
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto ia = file_identity(a);
  return ia && ia == file_identity(b);
}

void check_outputs(const std::vector<PlannedOutput>& outputs, const std::vector<std::filesystem::path>& inputs) {
  std::vector<std::optional<FileIdentity>> input_ids, output_ids;
  for (const auto& in : inputs) input_ids.push_back(file_identity(in));
  for (const auto& out : outputs) output_ids.push_back(file_identity(out.path));
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const PlannedOutput& o = outputs[i];
    const std::string name = o.path.string();
    if (name.empty()) throw InvalidArgument(o.option + ": no file name given");
    const auto& id = output_ids[i];
    // A link whose target is missing: the atomic writer would replace the link itself with a new
    // file, which is neither what the link pointed at nor a file the user named. Refuse it.
    std::error_code ec;
    if (!id && std::filesystem::is_symlink(std::filesystem::symlink_status(o.path, ec)))
      throw InvalidArgument(
          fmt::format("{} {}: is a link to a file that does not exist; refusing to replace it", o.option, name));
    if (!id) {
      for (std::size_t k = 0; k < i; ++k)
        if (std::filesystem::absolute(outputs[k].path).lexically_normal() ==
            std::filesystem::absolute(o.path).lexically_normal())
          throw InvalidArgument(
              fmt::format("{} and {} name the same file {}; give each its own", outputs[k].option, o.option, name));
      continue;
    }
    for (std::size_t k = 0; k < inputs.size(); ++k)
      if (input_ids[k] == id)
        throw InvalidArgument(
            inputs[k].string() == name
                ? fmt::format("{} {}: is also an input of this command; refusing to write over it", o.option, name)
                : fmt::format("{} {}: is the same file as the input {}; refusing to write over it", o.option, name,
                              inputs[k].string()));
    for (std::size_t k = 0; k < i; ++k)
      if (output_ids[k] == id)
        throw InvalidArgument(
            fmt::format("{} and {} name the same file {}; give each its own", outputs[k].option, o.option, name));
    const FileKind found = sniff_file_kind(o.path);
    if (found == o.kind || found == FileKind::empty) continue;
    throw InvalidArgument(fmt::format(
        "{} {}: already exists and is {}, not {}; refusing to replace it (remove it or choose another name)", o.option,
        name, describe(found), describe(o.kind)));
  }
}

FileStamp file_stamp(const std::filesystem::path& path) {
  FileStamp s;
  const auto st = stat_of(path);
  if (!st) return s;
  s.id = identity_of(*st);
  s.size = static_cast<std::uintmax_t>(st->st_size);
  s.mtime_ns = static_cast<std::int64_t>(st->st_mtim.tv_sec) * 1'000'000'000 + st->st_mtim.tv_nsec;
  return s;
}

void check_unchanged(const std::filesystem::path& path, const FileStamp& before, std::string_view what) {
  if (file_stamp(path) == before) return;
  throw InvalidArgument(fmt::format(
      "{}: changed on disk since it was read (another program saved it?); {} was not saved, so that those changes are "
      "kept. Run the command again.",
      path.string(), what));
}

}  // namespace mg
