#include "render/image_encoding.h"

#include <algorithm>
#include <cmath>

#include "render/sample_pattern.h"

namespace sandray::render {
namespace {

struct DataType {
  const char* name;
  int channels;  // 1: the alpha of a colour image, or a depth buffer's value
  SampleType type;
};

const DataType kDataTypes[] = {
    {"rgb", 3, SampleType::UInt8},     {"rgba", 4, SampleType::UInt8},   {"rgb_16", 3, SampleType::UInt16},
    {"rgba_16", 4, SampleType::UInt16}, {"rgb_h", 3, SampleType::Half},   {"rgba_h", 4, SampleType::Half},
    {"rgb_fp", 3, SampleType::Float},  {"rgba_fp", 4, SampleType::Float}, {"a", 1, SampleType::UInt8},
    {"a_16", 1, SampleType::UInt16},   {"a_h", 1, SampleType::Half},     {"a_fp", 1, SampleType::Float},
    {"z", 1, SampleType::Float},
};
// mental ray's frame buffers that sandray does not render yet.
const char* const kUnbuiltDataTypes[] = {"rgbe", "s", "s_16", "s_fp", "n", "m", "tag", "bit", "coverage", "vta", "vts"};

// Moves a colour whose channels exceed 1 towards its own luminance until the brightest
// channel is 1: the hue is kept and the colour whitens, where per-channel clipping would
// shift the hue. A luminance of 1 or more is white.
void desaturate(float c[4]) {
  float top = std::max({c[0], c[1], c[2]});
  if (top <= 1) return;
  float luminance = 0.299f * c[0] + 0.587f * c[1] + 0.114f * c[2];
  if (luminance >= 1) {
    c[0] = c[1] = c[2] = 1;
    return;
  }
  float t = (1 - luminance) / (top - luminance);
  for (int k = 0; k < 3; ++k) c[k] = luminance + t * (c[k] - luminance);
}

const DataType* findDataType(const std::string& name, std::string& error) {
  for (const DataType& d : kDataTypes)
    if (name == d.name) return &d;
  const std::string known = "rgb, rgba, rgb_16, rgba_16, rgb_h, rgba_h, rgb_fp, rgba_fp, a, a_16, a_h, a_fp, z";
  const bool unbuilt =
      std::find(std::begin(kUnbuiltDataTypes), std::end(kUnbuiltDataTypes), name) != std::end(kUnbuiltDataTypes);
  error = unbuilt ? "output data type \"" + name + "\" is not built yet (sandray writes " + known + ")"
                  : "unknown output data type \"" + name + "\" (known: " + known + ")";
  return nullptr;
}

// One colour pixel as an integer type stores it: un-premultiplied if asked, clipped as
// colorclip says, gamma-corrected and dithered.
void encodeIntegerColour(float c[4], const OutputSettings& settings, bool eightBit, int x, int y) {
  using CC = OutputSettings::ColorClip;
  if (settings.desaturate) desaturate(c);
  for (int k = 0; k < 4; ++k) c[k] = std::min(1.0f, std::max(0.0f, c[k]));
  // colorclip names what is kept when premultiplied colour exceeds alpha: `rgb` raises
  // alpha to the colour, `alpha` lowers the colour to alpha, `raw` only clamps.
  if (settings.colorClip == CC::Rgb && settings.premultiply)
    for (int k = 0; k < 3; ++k) c[3] = std::max(c[3], c[k]);
  if (settings.colorClip == CC::Alpha && settings.premultiply)
    for (int k = 0; k < 3; ++k) c[k] = std::min(c[k], c[3]);
  if (settings.gamma > 0 && settings.gamma != 1)
    for (int k = 0; k < 3; ++k) c[k] = std::pow(c[k], 1.0f / settings.gamma);
  if (settings.dither && eightBit)
    for (int k = 0; k < 3; ++k)
      c[k] = std::min(1.0f, std::max(0.0f, c[k] + (sampleRandom(x, y, 0, 7u + k) - 0.5f) / 255.0f));
}

}  // namespace

bool encodeImage(const ImageBuffer& image, const OutputSettings& settings, EncodedImage& encoded, std::string& error) {
  const DataType* dt = findDataType(settings.dataType, error);
  if (!dt) return false;
  const bool depth = settings.dataType == "z";
  if (depth != (image.channels == 1)) {
    error = depth ? "output data type z needs a depth buffer" : "output data type " + settings.dataType + " needs a colour image";
    return false;
  }
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != size_t(image.width) * image.height * image.channels) {
    error = "the image buffer does not match its size";
    return false;
  }

  const int w = image.width, h = image.height, outChannels = dt->channels;
  const bool integer = dt->type == SampleType::UInt8 || dt->type == SampleType::UInt16;
  encoded.width = w;
  encoded.height = h;
  encoded.channels = outChannels;
  encoded.type = dt->type;
  encoded.associatedAlpha = settings.premultiply;
  if (outChannels == 1) {
    encoded.channelNames = {depth ? "Z" : "A"};
    encoded.alphaChannel = depth ? -1 : 0;
  } else {
    encoded.channelNames = {"R", "G", "B"};
    if (outChannels == 4) encoded.channelNames.push_back("A");
    encoded.alphaChannel = outChannels == 4 ? 3 : -1;
  }
  encoded.pixels.assign(size_t(w) * h * outChannels, 0.0f);
  for (int y = 0; y < h; ++y) {
    const float* src = image.pixels.data() + size_t(y) * w * image.channels;
    float* dst = encoded.pixels.data() + size_t(h - 1 - y) * w * outChannels;  // raster row 0 is the bottom
    for (int x = 0; x < w; ++x, src += image.channels, dst += outChannels) {
      if (depth) {
        dst[0] = src[0];
        continue;
      }
      float c[4] = {src[0], image.channels > 1 ? src[1] : src[0], image.channels > 2 ? src[2] : src[0],
                    image.channels > 3 ? src[3] : 1.0f};
      if (outChannels == 1) {  // alpha
        dst[0] = integer ? std::min(1.0f, std::max(0.0f, c[3])) : c[3];
        continue;
      }
      if (!settings.premultiply && c[3] > 0)
        for (int k = 0; k < 3; ++k) c[k] /= c[3];
      if (integer) encodeIntegerColour(c, settings, dt->type == SampleType::UInt8, x, y);
      for (int k = 0; k < outChannels; ++k) dst[k] = c[k];
    }
  }
  return true;
}

}  // namespace sandray::render
