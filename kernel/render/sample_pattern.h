// Deterministic random numbers for sampling, keyed by a position and an index, never by
// the thread or the order of work.
#pragma once

#include <cstdint>

namespace sandray::render {

// A well-mixed 32-bit hash of a position, an index and a dimension.
uint32_t sampleHash(int px, int py, uint32_t index, uint32_t dimension);
float sampleRandom(int px, int py, uint32_t index, uint32_t dimension);  // in [0, 1)

}  // namespace sandray::render
