// An allocator whose blocks start on a cache line and end on one: nothing else shares their
// lines. For the per-thread containers written at every shader call (call stacks, cached
// results): allocated from the same heap as the scene's shared, read-mostly data, their
// stores would otherwise make other threads' loads of a neighbouring object miss (measured:
// an area-light render on two threads took twice its time, depending on the heap's layout).
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace sandray {

constexpr size_t kCacheLine = 64;

template <class T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(size_t n) {
    return static_cast<T*>(::operator new(rounded(n), std::align_val_t(kCacheLine)));
  }
  // Not the sized delete: clang leaves it out of C++17 unless -fsized-deallocation is given.
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(kCacheLine)); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const { return false; }

 private:
  static size_t rounded(size_t n) { return (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine; }
};

// A thread's scratch vector, written while other threads read the scene.
template <class T>
using PerThreadVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace sandray
