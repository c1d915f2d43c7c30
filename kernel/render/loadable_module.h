// The renderer's own modules (the image file module for OpenEXR and PNG, the OpenImageIO
// module), which are loaded on first use so that a process pays for their libraries only when
// it needs them. $SANDRAY_IMAGE_FILES_MODULE and $SANDRAY_OIIO_MODULE name others to load.
#pragma once

#include <mutex>
#include <string>

namespace sandray::render {

struct ModuleLocation {
  const char* environmentVariable;  // a path here wins when set and not empty
  const char* buildPath;            // used when that file exists: this build's module
  const char* installedPath;        // otherwise
};

// Where the module is looked for, in the order of ModuleLocation's fields.
std::string modulePath(const ModuleLocation& location);

// dlopen's handle for the module at `path`, with every symbol bound now; null with
// `problem` set ("cannot load the <what> module <path>: <why>").
void* openModule(const std::string& path, const std::string& what, std::string& problem);

// The module's entry points, loaded on the first call (thread-safe; one load per `Entries`
// type). `bind` fills them from dlopen's handle and returns null, or what the module lacks
// ("sandray_write_png"). Null with `error` set when the module cannot be loaded or lacks some.
template <class Entries>
const Entries* loadModuleOnce(const ModuleLocation& location, const char* what,
                              const char* (*bind)(void* handle, Entries& entries), std::string& error) {
  static std::once_flag once;
  static Entries entries;
  static bool loaded = false;
  static std::string problem;
  std::call_once(once, [&] {
    const std::string path = modulePath(location);
    void* handle = openModule(path, what, problem);
    if (!handle) return;
    if (const char* missing = bind(handle, entries)) {
      problem = std::string("the ") + what + " module " + path + " lacks " + missing;
      return;
    }
    loaded = true;
  });
  if (!loaded) error = problem;
  return loaded ? &entries : nullptr;
}

}  // namespace sandray::render
