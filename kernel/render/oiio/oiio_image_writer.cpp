// The image writer of the OpenImageIO module (oiio_module.h): an encoded image stored as it
// is, in any format OpenImageIO writes.
#include "render/oiio_module.h"

#include <OpenImageIO/imageio.h>

namespace sandray::render {
namespace {

OIIO::TypeDesc::BASETYPE baseType(SampleType type) {
  switch (type) {
    case SampleType::UInt8: return OIIO::TypeDesc::UINT8;
    case SampleType::UInt16: return OIIO::TypeDesc::UINT16;
    case SampleType::Half: return OIIO::TypeDesc::HALF;
    case SampleType::Float: break;
  }
  return OIIO::TypeDesc::FLOAT;
}

bool writeImageWithOiio(const EncodedImage& image, const std::string& format, const std::string& path,
                        std::string& error) {
  auto output = OIIO::ImageOutput::create(format);
  if (!output) {
    error = "OpenImageIO cannot write " + format + ": " + OIIO::geterror();
    return false;
  }
  OIIO::ImageSpec spec(image.width, image.height, image.channels, baseType(image.type));
  spec.channelnames = image.channelNames;
  spec.alpha_channel = image.alphaChannel;
  if (!image.associatedAlpha) spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!output->open(path, spec)) {
    error = output->geterror();
    return false;
  }
  bool ok = output->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
  std::string why = ok ? std::string() : output->geterror();
  if (!output->close() && ok) {
    why = output->geterror();
    ok = false;
  }
  if (!ok) error = why.empty() ? "OpenImageIO failed" : why;
  return ok;
}

}  // namespace
}  // namespace sandray::render

extern "C" SANDRAY_OIIO_EXPORT bool sandray_oiio_write_encoded_image(const sandray::render::EncodedImage* image,
                                                                    const std::string* format,
                                                                    const std::string* path, std::string* error) {
  return sandray::render::writeImageWithOiio(*image, *format, *path, *error);
}
