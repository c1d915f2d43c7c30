// Float to OpenEXR's half, for a whole image at once (`in` and `out` must not overlap; safe on
// any thread): with the processor's F16C instructions where it has them, eight values an
// instruction, and Imath's conversion elsewhere. Both round to nearest even and give the same
// bits for every finite value, infinity and quiet NaN; a signalling NaN comes out quieted by
// F16C, where Imath keeps its bits.
#pragma once

#include <half.h>

#include <cstddef>

namespace sandray::render {

void floatsToHalves(const float* in, half* out, size_t count);

}  // namespace sandray::render
