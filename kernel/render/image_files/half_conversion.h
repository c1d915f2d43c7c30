// Float to OpenEXR's half, for a whole image at once: with the processor's F16C
// instructions where it has them (eight values an instruction; Imath's per-value conversion
// took about a sixth of writing a 1920 x 1080 half image), Imath's conversion elsewhere. Both
// round to nearest even and keep infinities and NaNs, so the bits are the same.
#pragma once

#include <half.h>

#include <cstddef>

namespace sandray::render {

void floatsToHalves(const float* in, half* out, size_t count);

}  // namespace sandray::render
