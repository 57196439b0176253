#pragma once
// Columns of numbers packed for a file: little-endian values, integer columns stored as the
// differences of consecutive values, the bytes of each value split into planes (all first
// bytes, then all second bytes, ...) so that the slowly changing high bytes compress to almost
// nothing, then one zstd frame with its checksum. Used by the version-2 graph file, whose bulk
// (a node or edge per row) is numbers.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mg {

std::string pack_column(const std::vector<std::uint8_t>& values);
std::string pack_column(const std::vector<std::int32_t>& values);
std::string pack_column(const std::vector<double>& values);

/// The inverses, for a column that must hold exactly `count` values. Throw std::invalid_argument
/// saying what is wrong (not one zstd frame, a failed checksum, another size than `count`
/// values) without allocating more than `count` values.
std::vector<std::uint8_t> unpack_u8(std::string_view packed, std::size_t count);
std::vector<std::int32_t> unpack_i32(std::string_view packed, std::size_t count);
std::vector<double> unpack_f64(std::string_view packed, std::size_t count);

}  // namespace mg
