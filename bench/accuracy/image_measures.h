// Measures on rendered images, read through OpenImageIO: the error against a reference, a
// straight edge's blur and ringing, and counts of pixels that pass a test.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sandray::accuracy {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // row-major, `channels` floats per pixel
  bool empty() const { return pixels.empty(); }
  const float* at(int x, int y) const { return pixels.data() + (size_t(y) * width + x) * channels; }
};

// The image as floats; empty (with `error` set) when it cannot be read.
Image readImage(const std::string& path, std::string* error = nullptr);

struct Difference {
  double rmse = 0;      // root mean square over every pixel's r, g and b
  double maxError = 0;  // the largest difference of one channel of one pixel
  bool comparable = false;
};
// r, g and b of `a` against `reference` (OIIO's ImageBufAlgo::compare).
Difference difference(const std::string& a, const std::string& reference);

// The step from dark to light along the rows of an image of one near-vertical edge (dark
// left, light right; channel r): the median over the rows of the 10%-90% rise in pixels, and
// the largest overshoot above 1 and undershoot below 0 of any row, from column `fromColumn`.
struct EdgeMeasure {
  double widthPixels = 0;
  double overshoot = 0, undershoot = 0;
  int rows = 0;  // rows that crossed 10% and 90%
};
EdgeMeasure measureEdge(const Image& image, int fromColumn = 0);

// Pixels for which `test(rgba)` holds.
size_t countPixels(const Image& image, const std::function<bool(const float*)>& test);

}  // namespace sandray::accuracy
