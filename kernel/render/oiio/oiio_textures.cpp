// The texture lookups of the OpenImageIO module (oiio_module.h).
#include "render/oiio_module.h"
#include "render/texture_cache.h"

#include <OpenImageIO/texture.h>

#include <mutex>

namespace sandray::render {
namespace {

// OpenImageIO's process-wide TextureSystem, made on the first lookup only (most renders
// use no image texture) and never destroyed by us: it belongs to OpenImageIO. (Destroying
// a private one trips a sized-delete mismatch inside OpenImageIO 2.4 under ASan.)
struct TextureSystem {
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

bool lookup(TextureSystem& system, const std::string& file, float s, float t, const TextureCache::Footprint* footprint,
            int channels, float* out, std::string& error) {
  OIIO::TextureSystem* ts = system.get();
  OIIO::TextureOpt options;
  options.swrap = options.twrap = OIIO::TextureOpt::WrapPeriodic;
  options.interpmode = OIIO::TextureOpt::InterpBilinear;
  options.mipmode = footprint ? OIIO::TextureOpt::MipModeAniso : OIIO::TextureOpt::MipModeNoMIP;
  options.fill = 0;
  // OpenImageIO's t runs down from the top row; mental ray's up from the bottom.
  TextureCache::Footprint f = footprint ? *footprint : TextureCache::Footprint{};
  bool ok = ts->texture(OIIO::ustring(file), options, s, 1.0f - t, f.dsdx, -f.dtdx, f.dsdy, -f.dtdy, channels, out);
  if (!ok) {
    // A file that breaks off inside its pixels leaves the reason in OpenImageIO's global
    // error, not the texture system's (which OpenImageIO would print at exit otherwise).
    // Either is empty on the threads that did not read the file: the renderer waits for one
    // that gives a reason (renderer_textures.cpp).
    error = ts->geterror();
    std::string global = OIIO::geterror();
    if (error.empty()) error = global;
  }
  return ok;
}

}  // namespace
}  // namespace sandray::render

using sandray::render::TextureSystem;

extern "C" SANDRAY_OIIO_EXPORT void* sandray_oiio_textures_create() { return new TextureSystem; }

extern "C" SANDRAY_OIIO_EXPORT void sandray_oiio_textures_destroy(void* system) { delete static_cast<TextureSystem*>(system); }

extern "C" SANDRAY_OIIO_EXPORT bool sandray_oiio_textures_lookup(void* system, const std::string* file, float s, float t,
                                                                const sandray::render::TextureCache::Footprint* footprint,
                                                                int channels, float* out, std::string* error) {
  return sandray::render::lookup(*static_cast<TextureSystem*>(system), *file, s, t, footprint, channels, out, *error);
}

extern "C" SANDRAY_OIIO_EXPORT void sandray_oiio_textures_reload(void* system, const std::string* file) {
  static_cast<TextureSystem*>(system)->get()->invalidate(OIIO::ustring(*file), /*force=*/true);
}
