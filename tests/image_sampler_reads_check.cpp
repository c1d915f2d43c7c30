// Run under valgrind by ctest (tests/CMakeLists.txt): the image sampler leaves its lattice's
// colours unzeroed as it grows (image_sampler.cpp), which is right only if every point is
// traced or interpolated before anything reads it. This renders the whole window and bands of
// it for every kind of setting, and branches on every value, so that memcheck reports a read
// of a value never written. Built from the sampler's own sources: the renderer's libraries
// bring OpenImageIO, whose dependencies use instructions valgrind 3.19 cannot run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "render/image_sampler.h"

namespace {

using namespace sandray::render;

// Stripes, a hole where nothing is hit, and thin bright lines: edges for every level to refine.
class StripedSource final : public SampleSource {
 public:
  bool sample(float x, float y, float values[]) override {
    if (x > 20 && x < 25 && y > 3) return false;
    const float stripe = std::fmod(std::floor(x * 0.37f) + std::floor(y * 1.7f + x * 0.2f), 2.0f);
    values[0] = stripe;
    values[1] = 1 - stripe;
    values[2] = std::sin(x * y) > 0.9f ? 1.0f : 0.0f;
    values[3] = 1;
    values[4] = 1 + x;
    return true;
  }
};

// The number of values above one half: a branch on each.
size_t brightValues(const std::vector<float>& values) {
  return size_t(std::count_if(values.begin(), values.end(), [](float v) { return v > 0.5f; }));
}

}  // namespace

int main() {
  StripedSource source;
  size_t bright = 0;
  const int levels[][2] = {{-2, 0}, {0, 2}, {1, 3}, {-1, 1}, {2, 2}, {-3, 2}, {0, 0}};
  for (const auto& level : levels)
    for (const char* filter : {"box", "triangle", "gauss", "mitchell", "lanczos"})
      for (float jitter : {0.0f, 1.0f}) {
        SamplingSettings s;
        s.minLevel = level[0];
        s.maxLevel = level[1];
        s.jitter = jitter;
        s.filter = PixelFilter::named(filter, nullptr);
        s.x0 = 3, s.y0 = 2, s.x1 = 40, s.y1 = 29;  // a window inside a larger image
        const int imageWidth = 45, imageHeight = 31;
        // Without a depth image, narrow filters read the corners of unsplit cells and leave them unfilled.
        for (bool withDepth : {true, false}) {
          std::vector<float> pixels(size_t(imageWidth) * imageHeight * 4), depth(size_t(imageWidth) * imageHeight);
          sampleImage(s, source, pixels.data(), withDepth ? depth.data() : nullptr, imageWidth, nullptr);
          bright += brightValues(pixels) + (withDepth ? brightValues(depth) : 0);
          const int rows = s.y1 - s.y0, width = s.x1 - s.x0;
          for (int band : {1, 4, 7})
            for (int first = 0; first < rows; first += band) {
              const int last = std::min(rows, first + band);
              std::vector<float> rgba(size_t(4) * width * (last - first)), depths(size_t(width) * (last - first));
              sampleWindowRows(s, source, first, last, rgba.data(), withDepth ? depths.data() : nullptr);
              bright += brightValues(rgba) + (withDepth ? brightValues(depths) : 0);
            }
        }
      }
  std::printf("%zu values above one half\n", bright);
  return bright > 0 ? 0 : 1;
}
