// Counts the heap allocations of a whole binary by replacing the global operator new and
// delete (bench_runtime and rsc_runtime_alloc_tests: "observe + next allocate nothing").
// Include it in exactly ONE source file of a binary: it defines the replacement operators.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace rsc::support {
/// Calls of operator new / new[] since the program started.
inline std::atomic<long> heap_allocations{0};
}  // namespace rsc::support

void* operator new(std::size_t n) {
  ++rsc::support::heap_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
// GCC pairs the replaced operator new with free() inlined into delete and warns; the pair is
// this file's own malloc/free.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
