#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>

// Address and thread sanitizers own malloc (interposing it here as well
// crashes a TSan binary before main); both call the hooks below instead.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define STIFFRT_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define STIFFRT_TEST_ASAN 1
#endif
#endif

namespace {
thread_local std::size_t g_allocations = 0;
thread_local bool g_active = false;

inline void note_allocation() {
  if (g_active) ++g_allocations;
}
}  // namespace

#if defined(STIFFRT_TEST_ASAN)
// The sanitizer owns malloc; it calls this hook on every allocation.
extern "C" void __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                          void (*)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) { note_allocation(); }
void on_free(const volatile void*) {}
struct InstallHooks {
  InstallHooks() { __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free); }
} g_install_hooks;
}  // namespace
#else
// Without a sanitizer, interpose the C allocator through glibc's internal
// entry points; operator new ends in malloc, so it is counted too.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note_allocation();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note_allocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#endif

namespace stiffrt::test {

AllocationCounter::AllocationCounter() : start_(g_allocations), previously_active_(g_active) { g_active = true; }
AllocationCounter::~AllocationCounter() { g_active = previously_active_; }
std::size_t AllocationCounter::count() const { return g_allocations - start_; }
void AllocationCounter::reset() { start_ = g_allocations; }
std::size_t thread_allocation_count() { return g_allocations; }

}  // namespace stiffrt::test
