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

// Writes every channel of `image` as floats (the format from the file name's extension); false,
// with `error` set, when it cannot.
bool writeImage(const Image& image, const std::string& path, std::string* error = nullptr);

// Every channel averaged over blocks of `factor` x `factor` pixels: a render at `factor` times
// the resolution through a one-pixel box filter becomes the box-filtered render with factor^2
// times the samples. The width and height must be multiples of `factor`.
Image averageBlocks(const Image& image, int factor);

struct Difference {
  double rmse = 0;      // root mean square over every pixel's r, g and b
  double maxError = 0;  // the largest difference of one channel of one pixel
  bool comparable = false;  // both read, at the same size, with r, g and b
};
// r, g and b of `a` against `reference` (OIIO's ImageBufAlgo::compare).
Difference difference(const std::string& a, const std::string& reference);

// Pixel by pixel, the squared difference of r, g and b summed; empty when the sizes differ.
std::vector<double> squaredErrors(const Image& image, const Image& reference);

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

// Pixels with a NaN or infinite channel.
size_t nonFinitePixels(const Image& image);
// The largest r, g or b of any pixel.
float largestColour(const Image& image);
// Of the covered pixels (alpha above 0.5), the share whose red is below 1e-3: acne on a scene
// that nothing can shadow (generated_scenes.h's acneScene); 1 when nothing is covered.
double acneShare(const Image& image);
// Of the pixels where `reference`'s red exceeds 0.02, the share where `image`'s exceeds 0.01:
// how much of a thin feature a render shows at all.
double shareFound(const Image& image, const Image& reference);

}  // namespace sandray::accuracy
