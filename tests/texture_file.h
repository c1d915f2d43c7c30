// A small image written for a texture test: 2 x 2 float RGBA texels, row 0 at the bottom,
// in an EXR under /tmp that the test removes.
#pragma once

#include <unistd.h>

#include <string>
#include <vector>

#include "render/image_writer.h"

namespace sandray::test {

inline std::string writeTexture(const std::string& name, const std::vector<float>& texels, std::string& error) {
  render::ImageBuffer image;
  image.width = image.height = 2;
  image.pixels.assign(texels.begin(), texels.end());
  render::OutputSettings out;
  out.dataType = "rgba_fp";
  out.path = "/tmp/sandray_" + name + "_" + std::to_string(::getpid()) + ".exr";
  return render::writeImage(image, out, error) ? out.path : std::string();
}

}  // namespace sandray::test
