// What an output statement asks of a rendered image, applied before any file is written:
// mental ray's data type picks the channels and the sample type, and the options
// premultiply, gamma, colorclip, desaturate and dither change the values. The result is
// what every file writer (OpenEXR, PNG, OpenImageIO) stores as it is.
#pragma once

#include <string>
#include <vector>

#include "render/image_writer.h"

namespace sandray::render {

enum class SampleType { UInt8, UInt16, Half, Float };

struct EncodedImage {
  int width = 0;
  int height = 0;
  int channels = 4;                       // 4 (RGBA), 3 (RGB) or 1 (A or Z)
  SampleType type = SampleType::UInt8;    // what the file should hold; the values stay float here
  std::vector<std::string> channelNames;  // "R" "G" "B" ["A"], or "A", or "Z"
  int alphaChannel = -1;                  // index into channelNames, -1 when there is none
  bool associatedAlpha = true;            // colour premultiplied by alpha (options `premultiply`)
  PixelVector pixels;                     // width * height * channels, the file's top row first
};

// Converts `image` as `settings` ask. Integer types come out clipped to 0..1 (with gamma
// and dither applied); float types keep their values. False with `error` set for an unknown
// or unbuilt data type and for a buffer that does not fit it.
bool encodeImage(const ImageBuffer& image, const OutputSettings& settings, EncodedImage& encoded, std::string& error);

}  // namespace sandray::render
