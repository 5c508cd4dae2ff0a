// File: core/memory.h
//
// The allocator of large float buffers (Frames, and later activations). Blocks of 256 KiB
// and more are mapped with MAP_POPULATE, so the kernel provides all their pages in one call
// instead of one page fault per 4 KiB on first touch; on the virtual machines erd runs on,
// those faults cost more than parsing the data that fills the pages (bench_expmap_reader).
// Smaller blocks come from malloc as usual. Elements are default-initialised (see construct).
#pragma once

#include <cstddef>
#include <new>

namespace erd::core {

void* allocate_large(std::size_t bytes);
void deallocate_large(void* p, std::size_t bytes) noexcept;

template <typename T>
struct PopulatingAllocator {
  using value_type = T;
  PopulatingAllocator() = default;
  template <typename U>
  PopulatingAllocator(const PopulatingAllocator<U>&) noexcept {
  }  // NOLINT(google-explicit-constructor)
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_large(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { deallocate_large(p, n * sizeof(T)); }
  // Default-initialises: vector<float, ...>(n) leaves the floats unset, for buffers that a
  // parser or an op overwrites completely. Pass a value to get it filled.
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0) {
      ::new (static_cast<void*>(p)) U;
    } else {
      ::new (static_cast<void*>(p)) U(static_cast<Args&&>(args)...);
    }
  }
  template <typename U>
  bool operator==(const PopulatingAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace erd::core
