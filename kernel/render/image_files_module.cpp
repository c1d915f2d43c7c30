#include "render/image_files_module.h"

#include <dlfcn.h>

#include <mutex>

#include "render/loadable_module.h"

namespace sandray::render {

const ImageFilesModule* imageFilesModule(std::string& error) {
  static std::once_flag once;
  static ImageFilesModule module;
  static bool loaded = false;
  static std::string problem;
  std::call_once(once, [] {
    const std::string path = modulePath(
        {"SANDRAY_IMAGE_FILES_MODULE", SANDRAY_IMAGE_FILES_MODULE_BUILD_PATH, SANDRAY_IMAGE_FILES_MODULE_INSTALLED_PATH});
    void* handle = openModule(path, "image file", problem);
    if (!handle) return;
    module.writeExr = reinterpret_cast<decltype(module.writeExr)>(dlsym(handle, "sandray_write_exr"));
    module.writePng = reinterpret_cast<decltype(module.writePng)>(dlsym(handle, "sandray_write_png"));
    loaded = module.writeExr && module.writePng;
    if (!loaded)
      problem = "the image file module " + path + " lacks " + (module.writeExr ? "sandray_write_png" : "sandray_write_exr");
  });
  if (!loaded) error = problem;
  return loaded ? &module : nullptr;
}

}  // namespace sandray::render
