// An allocator for large buffers that are filled at once, such as the image sampler's
// lattice rows: blocks of 2 MB or more are mapped on their own and asked for transparent huge
// pages, so filling one takes a few page faults instead of one per 4 KB. A fault costs some
// microseconds on this machine, and the first band of a 1920-wide image touches 5 MB before
// anything is traced (measured: 7-15 ms of the render phase; docs/benchmarks.md).
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>

namespace sandray {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kHugePage = size_t(2) << 20;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return std::allocator<T>().allocate(n);
    // Mapped a huge page larger, then trimmed to start on a huge-page boundary.
    const size_t length = rounded(bytes);
    void* mapped = mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    const auto base = reinterpret_cast<uintptr_t>(mapped);
    const uintptr_t start = (base + kHugePage - 1) / kHugePage * kHugePage;
    if (start > base) munmap(mapped, start - base);
    if (start < base + kHugePage) munmap(reinterpret_cast<void*>(start + length), base + kHugePage - start);
    madvise(reinterpret_cast<void*>(start), length, MADV_HUGEPAGE);
    return reinterpret_cast<T*>(start);
  }
  void deallocate(T* p, size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return std::allocator<T>().deallocate(p, n);
    munmap(p, rounded(bytes));
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const { return false; }

 private:
  static size_t rounded(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }
};

// Gives a vector of HugePageAllocator one huge page at least, for a buffer that is filled again
// and again whatever its size: below a huge page it would come from the heap, and its first
// filling would take a page fault per 4 KB (some microseconds each on the machine measured: 5 ms
// of a sandbox worker's first band, docs/benchmarks.md).
template <class V>
void reserveAHugePage(V& v) {
  v.reserve(HugePageAllocator<typename V::value_type>::kHugePage / sizeof(typename V::value_type));
}

}  // namespace sandray
