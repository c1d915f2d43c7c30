// An allocator whose blocks start on a cache line and end on one: nothing else shares their
// lines. For the per-thread containers written at every shader call (call stacks, cached
// results): allocated from the same heap as the scene's shared, read-mostly data, their
// stores would otherwise make other threads' loads of a neighbouring object miss (measured:
// an area-light render on two threads took twice its time, depending on the heap's layout).
// A large block's pages are mapped as it is allocated (map_ahead.h): these vectors grow with
// the batches of a render's first rows, and their pages would otherwise fault one by one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "base/map_ahead.h"

namespace sandray {

constexpr size_t kCacheLine = 64;

template <class T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(size_t n) {
    if (n > (PTRDIFF_MAX - kCacheLine) / sizeof(T)) throw std::bad_array_new_length();
    const size_t bytes = rounded(n);
    void* p = ::operator new(bytes, std::align_val_t(kCacheLine));
    if (bytes >= kMapAheadBytes) mapPagesAhead(p, bytes);
    return static_cast<T*>(p);
  }
  // Not the sized delete: clang leaves it out of C++17 unless -fsized-deallocation is given.
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(kCacheLine)); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const { return false; }

 private:
  static constexpr size_t kMapAheadBytes = 64 * 1024;
  static size_t rounded(size_t n) { return (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine; }
};

// A thread's scratch vector, written while other threads read the scene.
template <class T>
using PerThreadVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace sandray
