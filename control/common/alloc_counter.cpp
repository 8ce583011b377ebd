// The replaced global allocation functions of alloc_counter.hpp. Every form of operator new allocates with malloc
// (aligned_alloc for the over-aligned forms), so every form of operator delete frees with free, and counts while
// armed.
#include "control/common/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace forcebot::test {
namespace {

std::atomic<int> g_armed{0};
std::atomic<long> g_count{0};

void* Counted(std::size_t n) noexcept {
  if (g_armed.load(std::memory_order_relaxed) > 0) g_count.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}

// aligned_alloc wants the size a multiple of the alignment.
void* CountedAligned(std::size_t n, std::align_val_t a) noexcept {
  if (g_armed.load(std::memory_order_relaxed) > 0) g_count.fetch_add(1, std::memory_order_relaxed);
  const auto align = static_cast<std::size_t>(a);
  const std::size_t rounded = (n == 0 ? 1 : n) + align - 1;
  return std::aligned_alloc(align, rounded - rounded % align);
}

void* OrThrow(void* p) {
  if (p) return p;
  throw std::bad_alloc();
}

}  // namespace

long AllocationCount() noexcept { return g_count.load(std::memory_order_relaxed); }
void ArmAllocationCounter() noexcept { g_armed.fetch_add(1, std::memory_order_relaxed); }
void DisarmAllocationCounter() noexcept { g_armed.fetch_sub(1, std::memory_order_relaxed); }

}  // namespace forcebot::test

using forcebot::test::Counted;
using forcebot::test::CountedAligned;
using forcebot::test::OrThrow;

void* operator new(std::size_t n) { return OrThrow(Counted(n)); }
void* operator new[](std::size_t n) { return OrThrow(Counted(n)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return Counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return Counted(n); }
void* operator new(std::size_t n, std::align_val_t a) { return OrThrow(CountedAligned(n, a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return OrThrow(CountedAligned(n, a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return CountedAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return CountedAligned(n, a); }

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
