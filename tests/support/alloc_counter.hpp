#pragma once
// Counts heap allocations made by the calling thread, so a test can prove that
// a real-time call path never touches the heap:
//
//   stiffrt::test::AllocationCounter counter;   // starts counting
//   step(...);
//   EXPECT_EQ(counter.count(), 0u);
//
// Every malloc/calloc/realloc/aligned_alloc/posix_memalign and every
// operator new in this thread is counted: Eigen allocates through malloc, the
// standard library through operator new. Under AddressSanitizer the count
// comes from the sanitizer's allocation hook instead of interposed functions.
#include <cstddef>

namespace stiffrt::test {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  // Allocations made by this thread since construction (or the last reset).
  std::size_t count() const;
  void reset();

 private:
  std::size_t start_;
  bool previously_active_;
};

// Total allocations seen on this thread since the program started.
std::size_t thread_allocation_count();

}  // namespace stiffrt::test
