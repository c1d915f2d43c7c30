#include "render/oiio_module.h"

#include <dlfcn.h>

#include "render/loadable_module.h"

namespace sandray::render {
namespace {

const ModuleLocation kOiioModule{"SANDRAY_OIIO_MODULE", SANDRAY_OIIO_MODULE_BUILD_PATH, SANDRAY_OIIO_MODULE_INSTALLED_PATH};

const char* bindOiio(void* handle, OiioModule& module) {
  auto get = [&](const char* name) { return dlsym(handle, name); };
  module.writeImage = reinterpret_cast<decltype(module.writeImage)>(get("sandray_oiio_write_encoded_image"));
  module.createTextures = reinterpret_cast<decltype(module.createTextures)>(get("sandray_oiio_textures_create"));
  module.destroyTextures = reinterpret_cast<decltype(module.destroyTextures)>(get("sandray_oiio_textures_destroy"));
  module.lookup = reinterpret_cast<decltype(module.lookup)>(get("sandray_oiio_textures_lookup"));
  module.reload = reinterpret_cast<decltype(module.reload)>(get("sandray_oiio_textures_reload"));
  const bool complete =
      module.writeImage && module.createTextures && module.destroyTextures && module.lookup && module.reload;
  return complete ? nullptr : "its entry points";
}

}  // namespace

std::string oiioModulePath() { return modulePath(kOiioModule); }

const OiioModule* oiioModule(std::string& error) {
  return loadModuleOnce<OiioModule>(kOiioModule, "image", bindOiio, error);
}

}  // namespace sandray::render
