// An allocator whose blocks start on a cache line and end on one: nothing else shares their
// lines. For the per-thread containers written at every shader call (call stacks, cached
// results): allocated from the same heap as the scene's shared, read-mostly data, their
// stores would otherwise make other threads' loads of a neighbouring object miss (measured:
// an area-light render on two threads took twice its time, depending on the heap's layout).
// A large block's pages are mapped as it is allocated, in one system call: these vectors grow
// with the batches of a render's first rows, and their pages would otherwise fault one by one
// (about 11 us each on the machine measured, 0.5 us each this way).
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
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
    if (n > (PTRDIFF_MAX - kCacheLine) / sizeof(T)) throw std::bad_array_new_length();
    const size_t bytes = rounded(n);
    void* p = ::operator new(bytes, std::align_val_t(kCacheLine));
    if (bytes >= kMapAheadBytes) {
      // The whole pages inside the block; a kernel without MADV_POPULATE_WRITE (before Linux
      // 5.14) leaves them to fault.
      const uintptr_t first = (reinterpret_cast<uintptr_t>(p) + kPage - 1) / kPage * kPage;
      const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) / kPage * kPage;
      if (end > first) madvise(reinterpret_cast<void*>(first), end - first, MADV_POPULATE_WRITE);
    }
    return static_cast<T*>(p);
  }
  // Not the sized delete: clang leaves it out of C++17 unless -fsized-deallocation is given.
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(kCacheLine)); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const { return false; }

 private:
  static constexpr size_t kPage = 4096, kMapAheadBytes = 64 * 1024;
  static size_t rounded(size_t n) { return (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine; }
};

// A thread's scratch vector, written while other threads read the scene.
template <class T>
using PerThreadVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace sandray
