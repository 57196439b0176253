#include "tests/unit/alloc_probe.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<int> g_probes{0};
std::atomic<std::size_t> g_largest{0};

void note(std::size_t n) {
  if (g_probes.load(std::memory_order_relaxed) == 0) return;
  std::size_t seen = g_largest.load(std::memory_order_relaxed);
  while (n > seen && !g_largest.compare_exchange_weak(seen, n, std::memory_order_relaxed)) {
  }
}

void* allocate(std::size_t n) {
  note(n);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

// The replaceable global allocation functions (aligned forms keep their defaults, which call
// the aligned allocator directly: no reader here asks for over-aligned storage).
// The nothrow forms too: left to the default, std::stable_sort's temporary buffer (nothrow new)
// would be freed by the delete below, another allocator's block.
void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note(n);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note(n);
  return std::malloc(n ? n : 1);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace mg::test {

AllocationProbe::AllocationProbe() {
  g_largest.store(0);
  g_probes.fetch_add(1);
}
AllocationProbe::~AllocationProbe() { g_probes.fetch_sub(1); }
std::size_t AllocationProbe::largest() const { return g_largest.load(); }

}  // namespace mg::test
