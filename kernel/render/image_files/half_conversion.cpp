#include "render/image_files/half_conversion.h"

#include <immintrin.h>

namespace sandray::render {
namespace {

__attribute__((target("avx,f16c"))) void floatsToHalvesF16c(const float* in, half* out, size_t count) {
  size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m128i eight = _mm256_cvtps_ph(_mm256_loadu_ps(in + i), _MM_FROUND_TO_NEAREST_INT);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), eight);
  }
  for (; i < count; ++i) out[i] = half(in[i]);
}

}  // namespace

void floatsToHalves(const float* in, half* out, size_t count) {
  static const bool f16c = __builtin_cpu_supports("f16c") && __builtin_cpu_supports("avx");
  if (f16c) return floatsToHalvesF16c(in, out, count);
  for (size_t i = 0; i < count; ++i) out[i] = half(in[i]);
}

}  // namespace sandray::render
