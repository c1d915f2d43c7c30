#include "image_measures.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sandray::accuracy {

Image readImage(const std::string& path, std::string* error) {
  OIIO::ImageBuf buf(path);
  Image image;
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    if (error) *error = buf.geterror();
    return image;
  }
  const OIIO::ImageSpec& spec = buf.spec();
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(size_t(spec.width) * spec.height * spec.nchannels);
  buf.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, image.pixels.data());
  return image;
}

bool writeImage(const Image& image, const std::string& path, std::string* error) {
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
  if (image.channels == 4) spec.alpha_channel = 3;
  OIIO::ImageBuf buf(spec, const_cast<float*>(image.pixels.data()));
  if (buf.write(path, OIIO::TypeDesc::FLOAT)) return true;
  if (error) *error = buf.geterror();
  return false;
}

Image averageBlocks(const Image& image, int factor) {
  if (factor < 1 || image.width % factor || image.height % factor)
    throw std::invalid_argument("averageBlocks: the image's size is not a multiple of the factor");
  Image out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.channels = image.channels;
  out.pixels.assign(size_t(out.width) * out.height * out.channels, 0.0f);
  const double weight = 1.0 / (double(factor) * factor);
  std::vector<double> sum(size_t(out.channels));
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      std::fill(sum.begin(), sum.end(), 0.0);
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const float* p = image.at(x * factor + dx, y * factor + dy);
          for (int c = 0; c < out.channels; ++c) sum[size_t(c)] += p[c];
        }
      float* q = out.pixels.data() + (size_t(y) * out.width + x) * out.channels;
      for (int c = 0; c < out.channels; ++c) q[c] = float(sum[size_t(c)] * weight);
    }
  return out;
}

Difference difference(const std::string& a, const std::string& reference) {
  OIIO::ImageBuf A(a), B(reference);
  Difference d;
  if (!A.read(0, 0, true, OIIO::TypeDesc::FLOAT) || !B.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return d;
  if (A.spec().width != B.spec().width || A.spec().height != B.spec().height || A.nchannels() < 3 || B.nchannels() < 3)
    return d;
  OIIO::ROI rgb = A.roi();
  rgb.chbegin = 0;
  rgb.chend = 3;
  OIIO::ImageBufAlgo::CompareResults r = OIIO::ImageBufAlgo::compare(A, B, 0.0f, 0.0f, rgb);
  d.rmse = r.rms_error;
  d.maxError = r.maxerror;
  d.comparable = true;  // r.error means only that some pixel differs by more than the threshold
  return d;
}

std::vector<double> squaredErrors(const Image& image, const Image& reference) {
  std::vector<double> errors;
  if (image.width != reference.width || image.height != reference.height || image.channels < 3 || reference.channels < 3)
    return errors;
  errors.resize(size_t(image.width) * image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float *a = image.at(x, y), *b = reference.at(x, y);
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
      errors[size_t(y) * image.width + x] = sum;
    }
  return errors;
}

EdgeMeasure measureEdge(const Image& image, int fromColumn) {
  EdgeMeasure m;
  std::vector<double> widths;
  for (int y = 0; y < image.height; ++y) {
    // Where the row first rises through `level`, between columns, linearly.
    auto crossing = [&](double level) {
      for (int x = std::max(1, fromColumn); x < image.width; ++x) {
        double a = image.at(x - 1, y)[0], b = image.at(x, y)[0];
        if (a < level && b >= level) return x - 1 + (level - a) / (b - a);
      }
      return -1.0;
    };
    double low = crossing(0.1), high = crossing(0.9);
    for (int x = std::max(0, fromColumn); x < image.width; ++x) {
      m.overshoot = std::max(m.overshoot, double(image.at(x, y)[0]) - 1);
      m.undershoot = std::max(m.undershoot, -double(image.at(x, y)[0]));
    }
    if (low >= 0 && high >= low) widths.push_back(high - low);
  }
  m.rows = static_cast<int>(widths.size());
  if (!widths.empty()) {
    std::sort(widths.begin(), widths.end());
    m.widthPixels = widths[widths.size() / 2];
  }
  return m;
}

size_t countPixels(const Image& image, const std::function<bool(const float*)>& test) {
  size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += test(image.at(x, y)) ? 1 : 0;
  return n;
}

size_t nonFinitePixels(const Image& image) {
  return countPixels(image, [](const float* p) { return !std::isfinite(p[0] + p[1] + p[2] + p[3]); });
}

float largestColour(const Image& image) {
  float largest = 0;
  for (size_t i = 0; i + 2 < image.pixels.size(); i += size_t(image.channels))
    largest = std::max({largest, image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]});
  return largest;
}

double acneShare(const Image& image) {
  size_t covered = countPixels(image, [](const float* p) { return p[3] > 0.5f; });
  size_t acne = countPixels(image, [](const float* p) { return p[3] > 0.5f && p[0] < 1e-3f; });
  return covered ? double(acne) / double(covered) : 1;
}

double shareFound(const Image& image, const Image& reference) {
  if (image.pixels.size() != reference.pixels.size() || image.channels != reference.channels) return 0;
  size_t feature = 0, found = 0;
  for (size_t i = 0; i < reference.pixels.size(); i += size_t(reference.channels))
    if (reference.pixels[i] > 0.02f) ++feature, found += image.pixels[i] > 0.01f ? 1 : 0;
  return feature ? double(found) / double(feature) : 0;
}

}  // namespace sandray::accuracy
