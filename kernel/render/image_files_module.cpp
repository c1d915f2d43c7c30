#include "render/image_files_module.h"

#include <dlfcn.h>

#include "render/loadable_module.h"

namespace sandray::render {
namespace {

const char* bindImageFiles(void* handle, ImageFilesModule& module) {
  module.writeExr = reinterpret_cast<decltype(module.writeExr)>(dlsym(handle, "sandray_write_exr"));
  module.writePng = reinterpret_cast<decltype(module.writePng)>(dlsym(handle, "sandray_write_png"));
  if (!module.writeExr) return "sandray_write_exr";
  return module.writePng ? nullptr : "sandray_write_png";
}

}  // namespace

const ImageFilesModule* imageFilesModule(std::string& error) {
  return loadModuleOnce<ImageFilesModule>(
      {"SANDRAY_IMAGE_FILES_MODULE", SANDRAY_IMAGE_FILES_MODULE_BUILD_PATH, SANDRAY_IMAGE_FILES_MODULE_INSTALLED_PATH},
      "image file", bindImageFiles, error);
}

}  // namespace sandray::render
