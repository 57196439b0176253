#pragma once
// The file names fuzz_detect picks from by its input's first byte (make_seeds writes that byte
// for each seed, by the seed's extension).
#include <array>

namespace mg::fuzz {
inline constexpr std::array<const char*, 8> kDetectNames{"take.bvh", "skel.asf", "take.amc", "take.c3d",
                                                         "take.csv", "take.txt", "take",     "manifest.csv"};
}  // namespace mg::fuzz
