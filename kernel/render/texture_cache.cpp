#include "render/texture_cache.h"

#include <OpenImageIO/texture.h>

#include <mutex>

namespace sandray::render {

// OpenImageIO's process-wide TextureSystem, made on the first lookup only (most renders
// use no image texture) and never destroyed by us: it belongs to OpenImageIO. (Destroying
// a private one trips a sized-delete mismatch inside OpenImageIO 2.4 under ASan.)
struct TextureCache::System {
  std::once_flag once;
  OIIO::TextureSystem* ts = nullptr;
  OIIO::TextureSystem* get() {
    std::call_once(once, [this] {
      ts = OIIO::TextureSystem::create(/*shared=*/true);
      ts->attribute("automip", 1);  // files without MIP levels get them on demand
    });
    return ts;
  }
};

TextureCache::TextureCache() : system_(new System) {}

TextureCache::~TextureCache() = default;

bool TextureCache::lookup(const std::string& file, float s, float t, const Footprint* footprint, int channels, float* out,
                          std::string& error) {
  OIIO::TextureSystem* ts = system_->get();
  OIIO::TextureOpt options;
  options.swrap = options.twrap = OIIO::TextureOpt::WrapPeriodic;
  options.interpmode = OIIO::TextureOpt::InterpBilinear;
  options.mipmode = footprint ? OIIO::TextureOpt::MipModeAniso : OIIO::TextureOpt::MipModeNoMIP;
  options.fill = 0;
  // OpenImageIO's t runs down from the top row; mental ray's up from the bottom.
  Footprint f = footprint ? *footprint : Footprint{};
  bool ok = ts->texture(OIIO::ustring(file), options, s, 1.0f - t, f.dsdx, -f.dtdx, f.dsdy, -f.dtdy, channels, out);
  if (!ok) error = ts->geterror();
  return ok;
}

void TextureCache::reload(const std::string& file) { system_->get()->invalidate(OIIO::ustring(file), /*force=*/true); }

}  // namespace sandray::render
