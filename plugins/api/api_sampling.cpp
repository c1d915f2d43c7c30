// mi_sample: quasi-Monte Carlo points for shaders that integrate (occlusion, glossy rays,
// their own area lights). Dimension d of point i is the radical inverse of i in the d-th
// prime base (a Halton sequence), shifted by a rotation keyed to the pixel, the ray's depth
// and the dimension: low discrepancy within a loop, no pattern shared between pixels, and
// the same points on any thread.

#include <cmath>
#include <cstdint>
#include <cstring>

#include "base/bit_mix.h"
#include "shader.h"

namespace {

constexpr unsigned kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53,
                                59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};
constexpr unsigned kDimensions = sizeof kPrimes / sizeof kPrimes[0];

double radicalInverse(uint32_t i, unsigned base) {
  double inverse = 1.0 / base, scale = inverse, value = 0;
  for (; i > 0; i /= base, scale *= inverse) value += double(i % base) * scale;
  return value;
}

// The rotation of dimension d for this state: from the raster position's bits and the depth.
double rotation(const miState* state, unsigned d) {
  uint32_t x = 0, y = 0;
  if (state) {
    std::memcpy(&x, &state->raster_x, sizeof x);
    std::memcpy(&y, &state->raster_y, sizeof y);
  }
  uint32_t depth = state ? uint32_t(state->reflection_level * 31 + state->refraction_level) : 0;
  return sandray::mixBits(x * 0x9e3779b9u ^ sandray::mixBits(y + 0x85ebca6bu) ^ depth * 0xc2b2ae35u ^ (d + 1) * 0x27d4eb2fu) /
         4294967296.0;
}

}  // namespace

extern "C" miBoolean mi_sample(double* sample, int* instance, miState* state, const miUshort dimension,
                               const miUint* n) {
  if (!sample || !instance || *instance < 0) return miFALSE;
  if (n && uint32_t(*instance) >= *n) return miFALSE;  // the loop's points are used up
  const uint32_t i = uint32_t((*instance)++);
  for (unsigned d = 0; d < dimension; ++d) {
    // Dimensions past the prime table reuse it, with their own rotation.
    double value = radicalInverse(i, kPrimes[d % kDimensions]) + rotation(state, d);
    sample[d] = value - std::floor(value);
  }
  return miTRUE;
}
