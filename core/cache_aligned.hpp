#pragma once
// Storage that starts on a cache line (64 B), for arrays read in fixed-size rows (an
// event-driven grain's neighbour list, a cell's slots): a row whose size is a multiple of the
// line then spans whole lines, where malloc's 16-byte alignment makes a short row straddle two.
#include <cstddef>
#include <new>
#include <vector>

namespace granrheo::core {

inline constexpr std::size_t cache_line_bytes = 64;

template <class T>
struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U>
  CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{cache_line_bytes}));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t{cache_line_bytes}); }
  template <class U>
  bool operator==(const CacheAlignedAllocator<U>&) const noexcept { return true; }
};

template <class T>
using CacheAlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace granrheo::core
