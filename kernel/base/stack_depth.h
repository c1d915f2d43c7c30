// How much of the calling thread's stack is left, for guards against runaway recursion
// (a ray tree as deep as the trace depths allow, through shaders that call back in).
#pragma once

#include <cstddef>

namespace sandray {

// Bytes between the caller's frame and the low end of its thread's stack. The thread's
// bounds are looked up once per thread; where they cannot be (no pthread attributes),
// returns a number larger than any stack.
size_t stackBytesLeft();

// The caller's frame address, as stackBytesLeft() measures from.
inline const char* stackPosition() { return static_cast<const char*>(__builtin_frame_address(0)); }

}  // namespace sandray
