// OpenEXR, mental ray's format for float images and the one most renders write, has a
// module of its own (sandray_exr.so) beside OpenImageIO's: its libraries load in about
// 4 ms, where OpenImageIO's 261 take 0.3 s and 130 MB (docs/benchmarks.md). It is loaded the
// first time an OpenEXR image is written, so sandbox workers, which write no image, never
// load it.
#pragma once

#include <string>

#include "render/image_encoding.h"

#define SANDRAY_EXR_EXPORT __attribute__((visibility("default")))

namespace sandray::render {

// The module's entry points (kernel/render/exr/).
struct ExrModule {
  // Writes `image` as it is to `path`: scan lines, zip compression, half channels for the
  // half and integer sample types (OpenEXR has no 8- or 16-bit integers), float for float.
  bool (*writeImage)(const EncodedImage* image, const std::string* path, std::string* error);
};

// The module, loaded on first use from $SANDRAY_EXR_MODULE, this build or the installed
// folder; null with `error` set when it cannot be loaded. Thread-safe.
const ExrModule* exrModule(std::string& error);

}  // namespace sandray::render
