#pragma once
// Measures the largest single heap request made while a probe is alive (on any thread), so a
// test can check that a reader refuses an absurd size claim before it allocates for it. The
// core test executable replaces the global operator new (alloc_probe.cpp) to count; outside a
// probe the count costs one relaxed atomic load.
#include <cstddef>

namespace mg::test {

class AllocationProbe {
 public:
  AllocationProbe();
  ~AllocationProbe();
  AllocationProbe(const AllocationProbe&) = delete;
  AllocationProbe& operator=(const AllocationProbe&) = delete;
  /// The largest single request, bytes, since the probe began.
  std::size_t largest() const;
};

}  // namespace mg::test
