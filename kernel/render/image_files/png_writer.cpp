// The PNG writer of the image file module (image_files_module.h), through libpng.
#include "render/image_files_module.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <vector>

namespace sandray::render {
namespace {

// The image as PNG stores it: unpremultiplied, clipped, rounded, 16-bit samples big-endian.
std::vector<uint8_t> pngSamples(const EncodedImage& image, int bytesPerSample) {
  const float top = bytesPerSample == 2 ? 65535.0f : 255.0f;
  const bool unpremultiply = image.associatedAlpha && image.alphaChannel >= 0 && image.channels > 1;
  const size_t pixels = size_t(image.width) * image.height;
  std::vector<uint8_t> bytes(pixels * image.channels * bytesPerSample);
  uint8_t* out = bytes.data();
  for (size_t p = 0; p < pixels; ++p) {
    const float* in = image.pixels.data() + p * image.channels;
    const float alpha = unpremultiply ? in[image.alphaChannel] : 1.0f;
    for (int c = 0; c < image.channels; ++c) {
      float v = in[c];
      if (unpremultiply && c != image.alphaChannel && alpha > 0) v /= alpha;
      const auto q = uint32_t(std::lround(std::min(1.0f, std::max(0.0f, v)) * top));  // NaN clips to 0
      if (bytesPerSample == 2) *out++ = uint8_t(q >> 8);
      *out++ = uint8_t(q);
    }
  }
  return bytes;
}

// What libpng said: it warns of the cause (a size over its limits, say) before it fails with
// a general error, and a failed write leaves its reason in errno.
struct PngMessages {
  std::string warning;
  std::string error;
};

void onPngError(png_structp png, png_const_charp message) {
  auto* said = static_cast<PngMessages*>(png_get_error_ptr(png));
  const int writeErrno = errno;
  said->error = message ? message : "libpng failed";
  if (said->error == "Write Error" && writeErrno != 0) said->error += std::string(": ") + std::strerror(writeErrno);
  if (!said->warning.empty()) said->error += " (" + said->warning + ")";
  png_longjmp(png, 1);
}

void onPngWarning(png_structp png, png_const_charp message) {
  static_cast<PngMessages*>(png_get_error_ptr(png))->warning = message ? message : "";
}

// libpng reports errors by longjmp back here; nothing between the setjmp and the calls that
// may jump owns a resource or changes a local of this function (what libpng says goes to the
// caller's `said`).
bool encodePng(std::FILE* file, const EncodedImage& image, int bitDepth, std::vector<png_bytep>& rows,
               PngMessages& said) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &said, onPngError, onPngWarning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  const int colourType = image.channels == 4   ? PNG_COLOR_TYPE_RGB_ALPHA
                         : image.channels == 3 ? PNG_COLOR_TYPE_RGB
                                               : PNG_COLOR_TYPE_GRAY;
  png_init_io(png, file);
  // libpng's own default limit is a million pixels a side; PNG's is 2^31 - 1.
  png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
  errno = 0;
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), bitDepth, colourType,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool writePng(const EncodedImage& image, const std::string& path, std::string& error) {
  if (image.pixels.size() != size_t(image.width) * image.height * image.channels ||
      (image.channels != 1 && image.channels != 3 && image.channels != 4)) {
    error = "the encoded image does not match its size";
    return false;
  }
  const int bytesPerSample = image.type == SampleType::UInt16 ? 2 : 1;
  std::vector<uint8_t> samples = pngSamples(image, bytesPerSample);
  std::vector<png_bytep> rows(size_t(image.height));
  const size_t rowBytes = size_t(image.width) * image.channels * bytesPerSample;
  for (int y = 0; y < image.height; ++y) rows[size_t(y)] = samples.data() + size_t(y) * rowBytes;

  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) {
    error = std::strerror(errno);
    return false;
  }
  PngMessages said;
  bool ok = encodePng(file, image, 8 * bytesPerSample, rows, said);
  if (!ok) error = said.error.empty() ? "libpng cannot start" : said.error;
  if (std::fclose(file) != 0 && ok) {
    error = std::strerror(errno);
    ok = false;
  }
  return ok;
}

}  // namespace
}  // namespace sandray::render

extern "C" SANDRAY_IMAGE_FILES_EXPORT bool sandray_write_png(const sandray::render::EncodedImage* image,
                                                             const std::string* path, std::string* error) {
  try {
    return sandray::render::writePng(*image, *path, *error);
  } catch (const std::bad_alloc&) {
    *error = "not enough memory for the image's PNG rows";
    return false;
  }
}
