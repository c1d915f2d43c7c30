// A band's values as a worker left them in its job slot, copied into the image with every value
// checked: whatever the worker wrote, only finite values reach the image.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sandray::sandbox {

// From `slot` (the band's `rows` x `width` pixels of r g b a, then, when `depth` is not null,
// one depth each) into `rgba` and `depth`, whose rows are `rowStride` pixels apart. A pixel with
// a component that is not finite becomes 0 0 0 0 (black, transparent); a depth that is not
// finite becomes 0. Every other value is copied bit for bit. Returns the values replaced.
uint64_t copyCheckedBand(const float* slot, int width, int rows, float* rgba, float* depth, size_t rowStride);

}  // namespace sandray::sandbox
