// An integer finalizer: every input bit reaches every output bit. The base of the
// deterministic random numbers that sampling keys by position and index.
#pragma once

#include <cstdint>

namespace sandray {

inline uint32_t mixBits(uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

}  // namespace sandray
