#include "render/image_writer.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "render/image_encoding.h"
#include "render/image_files_module.h"
#include "render/oiio_module.h"

namespace sandray::render {
namespace {

std::string extensionOf(const std::string& path) {
  size_t dot = path.rfind('.');
  size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  return path.substr(dot + 1);
}

// A hidden file beside the target, so that the rename that publishes it stays on one file system.
std::string temporaryPathBeside(const std::string& path, const std::string& fileType) {
  const size_t slash = path.rfind('/');
  const std::string folder = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  return folder + "." + path.substr(folder.size()) + ".tmp" + std::to_string(::getpid()) + "." + fileType;
}

bool writeFile(const EncodedImage& encoded, const std::string& format, const std::string& path, std::string& why) {
  if (format == "openexr" || format == "png") {
    const ImageFilesModule* files = imageFilesModule(why);
    return files && (format == "png" ? files->writePng : files->writeExr)(&encoded, &path, &why);
  }
  const OiioModule* oiio = oiioModule(why);
  return oiio && oiio->writeImage(&encoded, &format, &path, &why);
}

}  // namespace

bool writeImage(const ImageBuffer& image, const OutputSettings& settings, std::string& error) {
  const std::string fileType = settings.fileType.empty() ? extensionOf(settings.path) : settings.fileType;
  const std::string format = formatForFileType(fileType);
  if (format.empty()) {
    error = "unknown file type \"" + fileType + "\" for \"" + settings.path + "\"";
    return false;
  }
  EncodedImage encoded;
  if (!encodeImage(image, settings, encoded, error)) return false;
  const std::string temporary = temporaryPathBeside(settings.path, fileType);
  std::string why;
  bool ok = writeFile(encoded, format, temporary, why);
  if (ok && std::rename(temporary.c_str(), settings.path.c_str()) != 0) {
    why = std::string("cannot rename the temporary file into place: ") + std::strerror(errno);
    ok = false;
  }
  if (!ok) {
    error = "cannot write \"" + settings.path + "\": " + why;
    std::remove(temporary.c_str());
  }
  return ok;
}

}  // namespace sandray::render
