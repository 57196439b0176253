#include "core/graph/packed_column.h"

#include <bit>
#include <cstring>
#include <stdexcept>

#include <zstd.h>

namespace mg {
namespace {

static_assert(std::endian::native == std::endian::little, "the packed columns are written as the machine holds them");

// zstd level: 3, zstd's default (other levels were not measured here).
constexpr int kLevel = 3;

// Byte planes: plane b holds byte b of every value.
std::string to_planes(const unsigned char* bytes, std::size_t count, std::size_t width) {
  std::string out(count * width, '\0');
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t b = 0; b < width; ++b) out[b * count + i] = static_cast<char>(bytes[i * width + b]);
  return out;
}

void from_planes(const std::string& planes, unsigned char* bytes, std::size_t count, std::size_t width) {
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t b = 0; b < width; ++b) bytes[i * width + b] = static_cast<unsigned char>(planes[b * count + i]);
}

std::string compress(const std::string& raw) {
  std::string out(ZSTD_compressBound(raw.size()), '\0');
  ZSTD_CCtx* c = ZSTD_createCCtx();
  if (!c) throw std::bad_alloc();
  ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, kLevel);
  ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
  const std::size_t n = ZSTD_compress2(c, out.data(), out.size(), raw.data(), raw.size());
  ZSTD_freeCCtx(c);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

// The raw bytes of a column of `bytes` bytes, which must be one whole frame saying so.
std::string decompress(std::string_view packed, std::size_t bytes) {
  if (ZSTD_findFrameCompressedSize(packed.data(), packed.size()) != packed.size())
    throw std::invalid_argument("is not one zstd frame");
  const unsigned long long size = ZSTD_getFrameContentSize(packed.data(), packed.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN)
    throw std::invalid_argument("does not say its size");
  if (size != bytes)
    throw std::invalid_argument("holds " + std::to_string(size) + " bytes, not the " + std::to_string(bytes) +
                                " its rows need");
  std::string out(bytes, '\0');
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), packed.data(), packed.size());
  if (ZSTD_isError(n)) throw std::invalid_argument(std::string("is damaged (") + ZSTD_getErrorName(n) + ")");
  if (n != bytes) throw std::invalid_argument("is shorter than it says");
  return out;
}

template <typename T>
std::string pack(const std::vector<T>& values) {
  return compress(to_planes(reinterpret_cast<const unsigned char*>(values.data()), values.size(), sizeof(T)));
}

template <typename T>
std::vector<T> unpack(std::string_view packed, std::size_t count) {
  const std::string planes = decompress(packed, count * sizeof(T));
  std::vector<T> out(count);
  from_planes(planes, reinterpret_cast<unsigned char*>(out.data()), count, sizeof(T));
  return out;
}

}  // namespace

std::string pack_column(const std::vector<std::uint8_t>& values) { return pack(values); }

std::string pack_column(const std::vector<std::int32_t>& values) {
  // Differences modulo 2^32 (so any value round-trips).
  std::vector<std::uint32_t> d(values.size());
  std::uint32_t prev = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto v = static_cast<std::uint32_t>(values[i]);
    d[i] = v - prev;
    prev = v;
  }
  return pack(d);
}

std::string pack_column(const std::vector<double>& values) { return pack(values); }

std::vector<std::uint8_t> unpack_u8(std::string_view packed, std::size_t count) {
  return unpack<std::uint8_t>(packed, count);
}

std::vector<std::int32_t> unpack_i32(std::string_view packed, std::size_t count) {
  const auto d = unpack<std::uint32_t>(packed, count);
  std::vector<std::int32_t> out(count);
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < count; ++i) {
    v += d[i];
    out[i] = static_cast<std::int32_t>(v);
  }
  return out;
}

std::vector<double> unpack_f64(std::string_view packed, std::size_t count) { return unpack<double>(packed, count); }

}  // namespace mg
