#include "render/texture_cache.h"

#include "render/oiio_module.h"

#include <mutex>

namespace sandray::render {

// The texture system of the OpenImageIO module, made when a render with image textures begins
// (prepare) or on the first lookup: most renders have no image texture, and a process without
// one never loads OpenImageIO.
struct TextureCache::System {
  std::once_flag once;
  const OiioModule* oiio = nullptr;
  void* textures = nullptr;
  std::string problem;
  bool ready() {
    std::call_once(once, [this] {
      oiio = oiioModule(problem);
      if (oiio) textures = oiio->createTextures();
    });
    return textures != nullptr;
  }
  ~System() {
    if (textures) oiio->destroyTextures(textures);
  }
};

TextureCache::TextureCache() : system_(new System) {}

TextureCache::~TextureCache() = default;

bool TextureCache::lookup(const std::string& file, float s, float t, const Footprint* footprint, int channels, float* out,
                          std::string& error) {
  if (!system_->ready()) {
    error = system_->problem;
    return false;
  }
  return system_->oiio->lookup(system_->textures, &file, s, t, footprint, channels, out, &error);
}

void TextureCache::prepare() { system_->ready(); }

void TextureCache::reload(const std::string& file) {
  if (system_->ready()) system_->oiio->reload(system_->textures, &file);
}

}  // namespace sandray::render
