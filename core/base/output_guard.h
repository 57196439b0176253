#pragma once
// What a command checks before it writes a file, so that no output destroys something the user
// still needs: an output that is one of the command's own inputs (compared as files, so a hard
// link, a symlink or "./x" against "x" are caught), two outputs that are the same file, and an
// existing file of another kind (a build aimed at a take, a screenshot aimed at a project).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mg {

/// The kinds of file the tools read or write, told from the first bytes of the file.
enum class FileKind {
  missing,    ///< nothing at the path
  empty,      ///< a file of 0 bytes (what `mktemp` or a failed export leaves)
  directory,  ///< a folder
  special,    ///< a device, FIFO or socket
  graph,      ///< .mggraph
  project,    ///< .mgproj
  walk,       ///< the walk JSON of `mgtool play --walk`
  trace,      ///< the search trace JSON of `mgtool play --trace`
  bvh,
  c3d,
  asf,
  amc,
  png,
  manifest,  ///< a manifest CSV (header starting with `take,`)
  csv,       ///< another CSV table (accelerometer, Nexus export)
  json,      ///< JSON that is none of ours
  text,      ///< other text
  binary,    ///< other binary data
};

/// "a motion graph (.mggraph)", "a BVH motion", "a folder", ... for messages.
std::string_view describe(FileKind kind);

/// Looks at the first bytes of `path` (at most 1 MiB; a link is followed) and says what it is.
FileKind sniff_file_kind(const std::filesystem::path& path);

/// Device and inode of an existing file (after links); empty when nothing is there.
struct FileIdentity {
  std::uint64_t device = 0, inode = 0;
  bool operator==(const FileIdentity&) const = default;
};
std::optional<FileIdentity> file_identity(const std::filesystem::path& path);

/// True when `a` and `b` are the same existing file.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// One file a command is about to write: its path, the option that named it (for messages)
/// and the kind it writes.
struct PlannedOutput {
  std::filesystem::path path;
  std::string option;  ///< "-o", "--walk", "OUT", ...
  FileKind kind;
};

/// Throws InvalidArgument, naming the file and the option, when an output
/// - is the same file as one of `inputs` (the files the command reads),
/// - is the same file as another output,
/// - is a folder or special file, or an existing file of another kind than it writes (an empty
///   file may be replaced).
/// Call it before any long work, so that a refused run costs nothing.
void check_outputs(const std::vector<PlannedOutput>& outputs, const std::vector<std::filesystem::path>& inputs);

/// Size, modification time and identity of a file, to notice that someone else changed it
/// while a long command ran (`mgtool sync` or `build` would otherwise save over those changes).
struct FileStamp {
  std::optional<FileIdentity> id;
  std::uintmax_t size = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const FileStamp&) const = default;
};
FileStamp file_stamp(const std::filesystem::path& path);

/// Throws InvalidArgument naming `path` when its stamp is no longer `before`: "changed on disk
/// since it was read; `what` was not saved so that those changes are kept".
void check_unchanged(const std::filesystem::path& path, const FileStamp& before, std::string_view what);

}  // namespace mg
