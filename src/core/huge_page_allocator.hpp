#pragma once
// A std::allocator replacement for large arrays (roadmap edge lists, tens to hundreds of MB):
// blocks of 4 MB and more are 2 MB aligned and advised as transparent huge pages, so the kernel
// maps them with one fault per 2 MB instead of one per 4 KB. Measured on the 20k-node
// cast_arena roadmap build (6M edges) on this 2-core VM: 1.93 s -> 1.11 s, nearly all of it
// page-fault time. Best effort: where THP is disabled madvise fails and nothing changes.
// Smaller blocks come from the ordinary allocator.

#include <sys/mman.h>

#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace morphnav::core {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kThresholdBytes = std::size_t{4} << 20;
  static constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

  HugePageAllocator() noexcept = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThresholdBytes) return std::allocator<T>{}.allocate(n);
    const std::size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    void* p = nullptr;
    if (posix_memalign(&p, kHugePageBytes, rounded) != 0) throw std::bad_alloc();
    (void)madvise(p, rounded, MADV_HUGEPAGE);  // advisory: failure only loses the speed-up
    return static_cast<T*>(p);
  }
  /// Default-initialises: resize() of a trivial type leaves the memory as the kernel gave it
  /// (zero pages) instead of writing every element, which would fault each page in early.
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kThresholdBytes) {
      std::allocator<T>{}.deallocate(p, n);
    } else {
      std::free(p);
    }
  }
};

template <typename T, typename U>
bool operator==(const HugePageAllocator<T>&, const HugePageAllocator<U>&) noexcept {
  return true;
}

/// A vector for arrays that may grow to many megabytes.
template <typename T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace morphnav::core
