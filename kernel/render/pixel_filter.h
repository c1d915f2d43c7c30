// mental ray's pixel filters: `filter box|triangle|gauss|mitchell|lanczos [width [height]]`.
// A filter weighs a sample by its offset from the pixel centre, in pixels; it is zero
// outside width/2 x height/2 and separable. The renderer divides by the sum of weights.
#pragma once

#include <string>

namespace sandray::render {

enum class FilterKind { Box, Triangle, Gauss, Mitchell, Lanczos };

struct PixelFilter {
  FilterKind kind = FilterKind::Box;
  float width = 1;   // full support in pixels
  float height = 1;
  // The widest support the renderer takes (wider ones are clamped, with a warning): far
  // beyond any filter's use, and a wider one would only blur the whole image slowly.
  static constexpr float kMaxSize = 64;

  // mental ray's default widths: box 1, triangle 2, gauss 3, mitchell 4, lanczos 4.
  static PixelFilter named(const std::string& name, bool* known);
  float weight(float dx, float dy) const { return weight1d(dx, width) * weight1d(dy, height); }
  float weight1d(float d, float support) const;
  float radiusX() const { return 0.5f * width; }
  float radiusY() const { return 0.5f * height; }
};

}  // namespace sandray::render
