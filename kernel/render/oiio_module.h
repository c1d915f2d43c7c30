// OpenImageIO lives in a module of its own (sandray_oiio.so), loaded the first time an
// image other than OpenEXR or PNG is written or a texture is read: linking it costs every
// process 0.33 s and 130 MB at start (../shared/DEPS.md §9), which a sandbox worker of a
// scene without textures, a render to OpenEXR or PNG, or a run that only parses, need not pay.
#pragma once

#include <string>

#include "render/image_encoding.h"
#include "render/texture_cache.h"

#define SANDRAY_OIIO_EXPORT __attribute__((visibility("default")))

namespace sandray::render {

// The module's entry points (kernel/render/oiio/).
struct OiioModule {
  // Writes `image` as it is to `path` in OpenImageIO's `format` ("tiff", "targa", ...).
  bool (*writeImage)(const EncodedImage* image, const std::string* format, const std::string* path,
                     std::string* error);
  void* (*createTextures)();
  void (*destroyTextures)(void*);
  bool (*lookup)(void* textures, const std::string* file, float s, float t, const TextureCache::Footprint* footprint,
                 int channels, float* out, std::string* error);
  void (*reload)(void* textures, const std::string* file);
};

// The module, loaded on first use from $SANDRAY_OIIO_MODULE, this build or the installed
// shader folder; null with `error` set when it cannot be loaded. Thread-safe.
const OiioModule* oiioModule(std::string& error);
// Where it is looked for, in order (for the sandbox, which must let a worker read it).
std::string oiioModulePath();

}  // namespace sandray::render
