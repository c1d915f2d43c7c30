// Image textures through OpenImageIO's TextureSystem: files are opened on their
// first lookup and cached (tiles, MIP levels). Thread-safe.
#pragma once

#include <memory>
#include <string>

namespace sandray::render {

class TextureCache {
 public:
  TextureCache();
  ~TextureCache();
  // `channels` values at (s, t) with t = 0 at the image's bottom, repeated outside [0, 1);
  // `filtered` uses the MIP levels (the texture element's `filter`), else bilinear on the
  // full image. False with `error` set when the file cannot be read.
  bool lookup(const std::string& file, float s, float t, bool filtered, int channels, float* out, std::string& error);
  // Forgets what was read from `file`: the next lookup reads it again (a touched texture).
  void reload(const std::string& file);

 private:
  struct System;
  std::unique_ptr<System> system_;
};

}  // namespace sandray::render
