// Writes rendered images: mental ray's output data types (rgb, rgba, rgb_16, rgba_16, rgb_h,
// rgba_h, rgb_fp, rgba_fp, a..a_fp, z) and file types, the options premultiply, gamma,
// colorclip, desaturate and dither (image_encoding.h). OpenEXR and PNG files go through their
// own libraries, every other type through OpenImageIO, each in a module loaded on first use
// (image_files_module.h, oiio_module.h). An image goes to a temporary file beside the target and is
// renamed into place, so a reader never sees half a file.
#pragma once

#include <string>
#include <vector>

#include "base/huge_page_allocator.h"

namespace sandray::render {

// Float pixels, in huge pages: a frame's buffer is filled at once, and 4 KB pages would cost
// it a page fault each (11,000 for a 1920 x 1440 RGBA image, about 0.1 s on the machine measured).
using PixelVector = std::vector<float, HugePageAllocator<float>>;

// Pixels as the renderer keeps them: float, premultiplied RGBA (or one channel for
// z), row 0 at the bottom of the image as in mental ray's raster space.
struct ImageBuffer {
  int width = 0;
  int height = 0;
  int channels = 4;
  PixelVector pixels;  // width * height * channels
};

struct OutputSettings {
  std::string dataType = "rgba";  // mental ray data type
  std::string fileType;           // "exr", "png", "tif", ...; empty: from the file name
  std::string path;
  bool premultiply = true;        // options `premultiply`
  float gamma = 1;                // options `gamma`: applied to integer formats
  enum class ColorClip { Rgb, Alpha, Raw } colorClip = ColorClip::Rgb;
  bool dither = false;            // options `dither`: for 8-bit formats
  bool desaturate = false;        // options `desaturate`: over-bright colours go towards white, not clipped per channel
};

// A data type as written in an output or framebuffer statement, without its interpolation
// prefix ("+rgba" and "-rgba" are "rgba").
inline std::string withoutInterpolation(std::string type) {
  if (!type.empty() && (type[0] == '+' || type[0] == '-')) type.erase(0, 1);
  return type;
}

// Returns false with `error` set; nothing is left at `path` on failure.
bool writeImage(const ImageBuffer& image, const OutputSettings& settings, std::string& error);

// The OpenImageIO format name for a mental ray file type ("tif" -> "tiff"), or "" if unknown.
std::string formatForFileType(const std::string& fileType);

}  // namespace sandray::render
