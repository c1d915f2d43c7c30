// The renderer's own modules (the image file module for OpenEXR and PNG, the OpenImageIO
// module), which are loaded on first use so that a process pays for their libraries only when
// it needs them. $SANDRAY_IMAGE_FILES_MODULE and $SANDRAY_OIIO_MODULE name others to load.
#pragma once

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

}  // namespace sandray::render
