// The allocation counter must see the allocations it exists to catch, or every
// "does not allocate" test in the project would pass vacuously.
#include "alloc_counter.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <vector>

namespace {

// Keeps the optimiser from removing an allocation whose result is unused.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

TEST(AllocationCounter, SeesMallocAndNew) {
  stiffrt::test::AllocationCounter counter;
  void* p = std::malloc(64);
  escape(p);
  std::free(p);
  auto q = std::make_unique<int[]>(32);
  escape(q.get());
  EXPECT_GE(counter.count(), 2u);
}

TEST(AllocationCounter, SeesVectorGrowth) {
  stiffrt::test::AllocationCounter counter;
  std::vector<double> v;
  for (int i = 0; i < 100; ++i) v.push_back(i);
  escape(v.data());
  EXPECT_GE(counter.count(), 1u);
}

TEST(AllocationCounter, CountsNothingForStackWork) {
  double buffer[16] = {};
  stiffrt::test::AllocationCounter counter;
  for (double& b : buffer) b += 1.0;
  escape(buffer);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
