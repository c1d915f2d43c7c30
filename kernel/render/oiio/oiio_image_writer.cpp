// The image writer of the OpenImageIO module (oiio_module.h): mental ray's output data
// types and options applied, written to a temporary file beside the target, then renamed.
#include "render/image_writer.h"
#include "render/oiio_module.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/sample_pattern.h"

namespace sandray::render {
namespace {

struct DataType {
  const char* name;
  int channels;  // 1: the alpha of a colour image, or a depth buffer's value
  OIIO::TypeDesc::BASETYPE type;
};

const DataType kDataTypes[] = {
    {"rgb", 3, OIIO::TypeDesc::UINT8},    {"rgba", 4, OIIO::TypeDesc::UINT8},
    {"rgb_16", 3, OIIO::TypeDesc::UINT16}, {"rgba_16", 4, OIIO::TypeDesc::UINT16},
    {"rgb_h", 3, OIIO::TypeDesc::HALF},   {"rgba_h", 4, OIIO::TypeDesc::HALF},
    {"rgb_fp", 3, OIIO::TypeDesc::FLOAT}, {"rgba_fp", 4, OIIO::TypeDesc::FLOAT},
    {"a", 1, OIIO::TypeDesc::UINT8},      {"a_16", 1, OIIO::TypeDesc::UINT16},
    {"a_h", 1, OIIO::TypeDesc::HALF},     {"a_fp", 1, OIIO::TypeDesc::FLOAT},
    {"z", 1, OIIO::TypeDesc::FLOAT},
};
// mental ray's frame buffers that sandray does not render yet.
const char* const kUnbuiltDataTypes[] = {"rgbe", "s", "s_16", "s_fp", "n", "m", "tag", "bit", "coverage", "vta", "vts"};

std::string extensionOf(const std::string& path) {
  size_t dot = path.rfind('.');
  size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}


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
}  // namespace

namespace {
bool writeImageWithOiio(const ImageBuffer& image, const OutputSettings& settings, std::string& error) {
  const DataType* dt = nullptr;
  for (const DataType& d : kDataTypes)
    if (settings.dataType == d.name) dt = &d;
  const std::string known = "rgb, rgba, rgb_16, rgba_16, rgb_h, rgba_h, rgb_fp, rgba_fp, a, a_16, a_h, a_fp, z";
  if (!dt) {
    const bool unbuilt = std::find(std::begin(kUnbuiltDataTypes), std::end(kUnbuiltDataTypes), settings.dataType) !=
                         std::end(kUnbuiltDataTypes);
    error = unbuilt ? "output data type \"" + settings.dataType + "\" is not built yet (sandray writes " + known + ")"
                    : "unknown output data type \"" + settings.dataType + "\" (known: " + known + ")";
    return false;
  }
  const bool depth = settings.dataType == "z";
  if (depth != (image.channels == 1)) {
    error = depth ? "output data type z needs a depth buffer" : "output data type " + settings.dataType + " needs a colour image";
    return false;
  }
  std::string fileType = settings.fileType.empty() ? extensionOf(settings.path) : settings.fileType;
  std::string format = formatForFileType(fileType);
  if (format.empty()) {
    error = "unknown file type \"" + fileType + "\" for \"" + settings.path + "\"";
    return false;
  }
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != size_t(image.width) * image.height * image.channels) {
    error = "the image buffer does not match its size";
    return false;
  }

  // Convert: pick channels, un-premultiply if asked, clip, gamma and dither for integer types.
  const int w = image.width, h = image.height, outChannels = dt->channels;
  const bool integer = dt->type == OIIO::TypeDesc::UINT8 || dt->type == OIIO::TypeDesc::UINT16;
  std::vector<float> out(size_t(w) * h * outChannels);
  for (int y = 0; y < h; ++y) {
    const float* src = image.pixels.data() + size_t(y) * w * image.channels;
    float* dst = out.data() + size_t(h - 1 - y) * w * outChannels;  // raster row 0 is the bottom
    for (int x = 0; x < w; ++x, src += image.channels, dst += outChannels) {
      float c[4] = {src[0], image.channels > 1 ? src[1] : src[0], image.channels > 2 ? src[2] : src[0],
                    image.channels > 3 ? src[3] : 1.0f};
      if (depth) {
        dst[0] = src[0];
        continue;
      }
      if (outChannels == 1) {  // alpha
        dst[0] = integer ? std::min(1.0f, std::max(0.0f, c[3])) : c[3];
        continue;
      }
      if (!settings.premultiply && c[3] > 0)
        for (int k = 0; k < 3; ++k) c[k] /= c[3];
      if (integer) {
        // colorclip names what is kept when premultiplied color exceeds alpha: `rgb`
        // raises alpha to the color, `alpha` lowers the color to alpha, `raw` only clamps.
        using CC = OutputSettings::ColorClip;
        if (settings.desaturate) desaturate(c);
        for (float& v : c) v = std::min(1.0f, std::max(0.0f, v));
        if (settings.colorClip == CC::Rgb && settings.premultiply)
          for (int k = 0; k < 3; ++k) c[3] = std::max(c[3], c[k]);
        if (settings.colorClip == CC::Alpha && settings.premultiply)
          for (int k = 0; k < 3; ++k) c[k] = std::min(c[k], c[3]);
        if (settings.gamma > 0 && settings.gamma != 1)
          for (int k = 0; k < 3; ++k) c[k] = std::pow(c[k], 1.0f / settings.gamma);
        if (settings.dither && dt->type == OIIO::TypeDesc::UINT8)
          for (int k = 0; k < 3; ++k)
            c[k] = std::min(1.0f, std::max(0.0f, c[k] + (sampleRandom(x, y, 0, 7u + k) - 0.5f) / 255.0f));
      }
      for (int k = 0; k < outChannels; ++k) dst[k] = c[k];
    }
  }

  std::string folder = settings.path.substr(0, settings.path.rfind('/') == std::string::npos ? 0 : settings.path.rfind('/') + 1);
  std::string base = settings.path.substr(folder.size());
  std::string temporary = folder + "." + base + ".tmp" + std::to_string(::getpid()) + "." + fileType;
  auto output = OIIO::ImageOutput::create(format);
  if (!output) {
    error = "OpenImageIO cannot write " + format + ": " + OIIO::geterror();
    return false;
  }
  OIIO::ImageSpec spec(w, h, outChannels, dt->type);
  if (outChannels == 1) {
    spec.channelnames = {depth ? "Z" : "A"};
    if (!depth) spec.alpha_channel = 0;
  } else if (outChannels == 4) {
    spec.alpha_channel = 3;
  }
  if (!settings.premultiply) spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!output->open(temporary, spec)) {
    error = "cannot write \"" + settings.path + "\": " + output->geterror();
    std::remove(temporary.c_str());
    return false;
  }
  bool ok = output->write_image(OIIO::TypeDesc::FLOAT, out.data());
  std::string why = ok ? std::string() : output->geterror();
  ok = output->close() && ok;
  if (!ok || std::rename(temporary.c_str(), settings.path.c_str()) != 0) {
    error = "cannot write \"" + settings.path + "\": " + (why.empty() ? std::string("rename failed") : why);
    std::remove(temporary.c_str());
    return false;
  }
  return true;
}

}  // namespace
}  // namespace sandray::render

extern "C" SANDRAY_OIIO_EXPORT bool sandray_oiio_write_image(const sandray::render::ImageBuffer* image,
                                                            const sandray::render::OutputSettings* settings,
                                                            std::string* error) {
  return sandray::render::writeImageWithOiio(*image, *settings, *error);
}
