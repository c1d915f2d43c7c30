#include "render/oiio_module.h"

#include <dlfcn.h>

#include <mutex>

#include "render/loadable_module.h"

namespace sandray::render {

std::string oiioModulePath() {
  return modulePath({"SANDRAY_OIIO_MODULE", SANDRAY_OIIO_MODULE_BUILD_PATH, SANDRAY_OIIO_MODULE_INSTALLED_PATH});
}

const OiioModule* oiioModule(std::string& error) {
  static std::once_flag once;
  static OiioModule module;
  static bool loaded = false;
  static std::string problem;
  std::call_once(once, [] {
    const std::string path = oiioModulePath();
    void* handle = openModule(path, "image", problem);
    if (!handle) return;
    auto get = [&](const char* name) { return dlsym(handle, name); };
    module.writeImage = reinterpret_cast<decltype(module.writeImage)>(get("sandray_oiio_write_encoded_image"));
    module.createTextures = reinterpret_cast<decltype(module.createTextures)>(get("sandray_oiio_textures_create"));
    module.destroyTextures = reinterpret_cast<decltype(module.destroyTextures)>(get("sandray_oiio_textures_destroy"));
    module.lookup = reinterpret_cast<decltype(module.lookup)>(get("sandray_oiio_textures_lookup"));
    module.reload = reinterpret_cast<decltype(module.reload)>(get("sandray_oiio_textures_reload"));
    loaded = module.writeImage && module.createTextures && module.destroyTextures && module.lookup && module.reload;
    if (!loaded) problem = "the image module " + path + " lacks its entry points";
  });
  if (!loaded) error = problem;
  return loaded ? &module : nullptr;
}

}  // namespace sandray::render
