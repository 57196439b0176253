#include "core/base/file.h"

#include <cstdio>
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

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  const std::string name = path.string();
  std::filesystem::path tmp = path;
  tmp += ".tmp~";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw ParseError(name, {}, "cannot create a temporary file beside it");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignore;
      std::filesystem::remove(tmp, ignore);
      throw ParseError(name, {}, "write error (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignore;
    std::filesystem::remove(tmp, ignore);
    throw ParseError(name, {}, "cannot replace the file: " + ec.message());
  }
}

}  // namespace mg
