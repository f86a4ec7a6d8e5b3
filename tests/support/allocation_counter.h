// tests/support/allocation_counter.h — counts heap allocations, for the tests that prove a
// stage does not allocate in its steady state. It REPLACES the global operator new and delete:
// include it in exactly one source file of a test executable (each steady-state test is one
// file), never in a library.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace hotrack_test {
inline std::atomic<long> g_allocations{0};
}  // namespace hotrack_test

[[gnu::noinline]] void* operator new(std::size_t size) {
  ++hotrack_test::g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  ++hotrack_test::g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// None inlined: GCC's -Wmismatched-new-delete would otherwise see malloc()/free() meet new/delete.
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hotrack_test {
/// Allocations since the program started.
inline long allocationCount() { return g_allocations.load(); }
}  // namespace hotrack_test
