// OpenEXR and PNG, the file types most renders write, have a module of their own
// (sandray_image_files.so) beside OpenImageIO's, which links only OpenEXR's library and
// libpng: those load in about 4 ms, where OpenImageIO's 261 libraries take 0.3 s and 130 MB
// (docs/benchmarks.md). It is loaded the first time such an image is written, so sandbox
// workers, which write no image, never load it.
#pragma once

#include <string>

#include "render/image_encoding.h"

#define SANDRAY_IMAGE_FILES_EXPORT __attribute__((visibility("default")))

namespace sandray::render {

// The module's entry points (kernel/render/image_files/). Each writes `image` as it is to
// `path`, or returns false with the reason in `error`.
struct ImageFilesModule {
  // Scan lines, zip compression; half channels for the half and integer sample types
  // (OpenEXR has no 8- or 16-bit integers), float for float.
  bool (*writeExr)(const EncodedImage* image, const std::string* path, std::string* error);
  // 16 bits a channel for UInt16, 8 for every other sample type, values clipped to 0..1 and
  // rounded. PNG stores colour unpremultiplied, so premultiplied colour is divided by its
  // alpha (where alpha is not 0) before it is rounded.
  bool (*writePng)(const EncodedImage* image, const std::string* path, std::string* error);
};

// The module, loaded on first use from $SANDRAY_IMAGE_FILES_MODULE, this build or the
// installed folder; null with `error` set when it cannot be loaded. Thread-safe.
const ImageFilesModule* imageFilesModule(std::string& error);

}  // namespace sandray::render
