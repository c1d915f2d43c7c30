// Mapping a block's pages before it is written: the pages that hold [start, start + bytes)
// are mapped in one system call (MADV_POPULATE_WRITE, Linux 5.14 and later) instead of
// faulting one by one as they are first touched. A fault cost about 11 us on the machine
// measured, a page mapped this way 0.5 us (docs/benchmarks.md). The contents are unchanged;
// on an older kernel nothing happens and the pages fault as before.
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>

#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // linux/mman.h since 5.14; older C library headers lack it
#endif

namespace sandray {

// True when the pages were mapped (or there were none). Every page that holds a byte of the
// block is the block's owner's to map, so the range is rounded out to whole pages.
inline bool mapPagesAhead(void* start, size_t bytes) {
  if (bytes == 0) return true;
  static const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  const auto at = reinterpret_cast<uintptr_t>(start);
  const uintptr_t first = at / page * page, end = (at + bytes + page - 1) / page * page;
  return madvise(reinterpret_cast<void*>(first), end - first, MADV_POPULATE_WRITE) == 0;
}

}  // namespace sandray
