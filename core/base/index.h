#pragma once
// Ids and counts are ints throughout (frames, joints, nodes, edges, takes, sensors); containers
// are indexed by std::size_t. `v[ix(i)]` says "position i" where `v[static_cast<std::size_t>(i)]`
// said how. A negative position is a bug: debug builds (the asan preset) stop on it, other
// builds pay nothing.
#include <cassert>
#include <concepts>
#include <cstddef>
#include <type_traits>

namespace mg {

template <std::integral I>
constexpr std::size_t ix(I i) noexcept {
  if constexpr (std::is_signed_v<I>) assert(i >= 0 && "negative container index");
  return static_cast<std::size_t>(i);
}

}  // namespace mg
