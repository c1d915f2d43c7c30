#include "render/sample_pattern.h"

#include "base/bit_mix.h"

namespace sandray::render {

uint32_t sampleHash(int px, int py, uint32_t index, uint32_t dimension) {
  return mixBits(static_cast<uint32_t>(px) * 0x8da6b343u ^ static_cast<uint32_t>(py) * 0xd8163841u ^
                 index * 0xcb1ab31fu ^ dimension * 0x165667b1u);
}

float sampleRandom(int px, int py, uint32_t index, uint32_t dimension) {
  return static_cast<float>(sampleHash(px, py, index, dimension) >> 8) * (1.0f / 16777216.0f);
}

}  // namespace sandray::render
