#include "render/loadable_module.h"

#include <dlfcn.h>

#include <cstdlib>

#include "base/files.h"

namespace sandray::render {

std::string modulePath(const ModuleLocation& location) {
  if (const char* env = std::getenv(location.environmentVariable); env && *env) return env;
  if (isRegularFile(location.buildPath)) return location.buildPath;
  return location.installedPath;
}

void* openModule(const std::string& path, const std::string& what, std::string& problem) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    problem = "cannot load the " + what + " module " + path + ": " + (why ? why : "unknown error");
  }
  return handle;
}

}  // namespace sandray::render
