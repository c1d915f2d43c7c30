#include "render/exr_module.h"

#include <dlfcn.h>

#include <mutex>

#include "render/loadable_module.h"

namespace sandray::render {

const ExrModule* exrModule(std::string& error) {
  static std::once_flag once;
  static ExrModule module;
  static std::string problem;
  std::call_once(once, [] {
    const std::string path =
        modulePath({"SANDRAY_EXR_MODULE", SANDRAY_EXR_MODULE_BUILD_PATH, SANDRAY_EXR_MODULE_INSTALLED_PATH});
    void* handle = openModule(path, "OpenEXR", problem);
    if (!handle) return;
    module.writeImage = reinterpret_cast<decltype(module.writeImage)>(dlsym(handle, "sandray_exr_write_image"));
    if (!module.writeImage) problem = "the OpenEXR module " + path + " lacks its entry point";
  });
  if (!module.writeImage) error = problem;
  return module.writeImage ? &module : nullptr;
}

}  // namespace sandray::render
