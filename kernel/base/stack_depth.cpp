#include "base/stack_depth.h"

#include <pthread.h>

#include <cstdint>
#include <limits>

namespace sandray {

namespace {

// The lowest address of this thread's stack; null where it is unknown.
const char* findStackLow() {
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) return nullptr;
  void* low = nullptr;
  size_t size = 0;
  const bool known = pthread_attr_getstack(&attr, &low, &size) == 0;
  pthread_attr_destroy(&attr);
  return known ? static_cast<const char*>(low) : nullptr;
}

}  // namespace

size_t stackBytesLeft() {
  thread_local const char* low = findStackLow();
  const char* here = stackPosition();
  if (!low || here < low) return std::numeric_limits<size_t>::max();
  return size_t(here - low);
}

}  // namespace sandray
