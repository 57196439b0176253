#include "core/base/file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>

#include "core/base/error.h"

namespace mg {

std::string read_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw ParseError(name, {}, "file not found");
  if (!std::filesystem::is_regular_file(status)) throw ParseError(name, {}, "not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ParseError(name, {}, "cannot determine the file size: " + ec.message());
  if (size > kMaxInputFileBytes) throw ParseError(name, {}, "file is larger than 2 GiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(name, {}, "cannot open the file for reading");
  std::string data(static_cast<std::size_t>(size), '\0');
  in.read(data.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw ParseError(name, {}, "read error (file changed while reading?)");
  return data;
}

void throw_out_of_memory(const std::filesystem::path& path) {
  throw ParseError(path.string(), {}, "not enough memory to read it (is a count or a duration in it absurd?)");
}

namespace {

// The process's umask, read without changing it (umask(2) would, for every thread at once).
mode_t current_umask() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
  return 022;
}

// Writes all of `content` to `fd`; false on an error (errno set).
bool write_all(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  const std::string name = path.string();
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  // mkstemp: O_CREAT | O_EXCL under a random name, so nothing planted there is ever opened.
  std::string tmp = (dir / ("." + path.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0)
    throw ParseError(name, {}, std::string("cannot create a temporary file beside it: ") + std::strerror(errno));
  auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw ParseError(name, {}, what + ": " + std::strerror(err));
  };
  // The permissions of the file replaced (not of a link's target), else what the umask allows.
  struct stat old {};
  const mode_t mode =
      ::lstat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode) ? (old.st_mode & 07777) : (0666 & ~current_umask());
  if (::fchmod(fd, mode) != 0) fail("cannot set the permissions of the temporary file");
  if (!write_all(fd, content)) fail("write error (disk full?)");
  if (::fsync(fd) != 0) fail("write error (disk full?)");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw ParseError(name, {}, std::string("write error (disk full?): ") + std::strerror(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw ParseError(name, {}, std::string("cannot replace the file: ") + std::strerror(err));
  }
}

}  // namespace mg
