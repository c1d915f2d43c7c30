// Whether this kernel maps pages ahead (map_ahead.h): tests of it skip where it does not.
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include "base/map_ahead.h"

namespace sandray::test {

inline bool kernelMapsPagesAhead() {
  const size_t page = size_t(sysconf(_SC_PAGESIZE));
  void* p = mmap(nullptr, page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return false;
  const bool mapped = mapPagesAhead(p, page);
  munmap(p, page);
  return mapped;
}

}  // namespace sandray::test
