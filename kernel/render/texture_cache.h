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
  // `channels` values at (s, t) with t = 0 at the image's bottom, repeated outside [0, 1).
  // With a footprint (the texture element's `filter`), the MIP levels average the
  // parallelogram a pixel covers, spanned by (dsdx, dtdx) and (dsdy, dtdy) in units of the
  // whole texture; without one the full image is read bilinearly. False with `error` set
  // when the file cannot be read.
  struct Footprint {
    float dsdx = 0, dtdx = 0, dsdy = 0, dtdy = 0;
  };
  bool lookup(const std::string& file, float s, float t, const Footprint* footprint, int channels, float* out,
              std::string& error);
  // Forgets what was read from `file`: the next lookup reads it again (a touched texture).
  void reload(const std::string& file);

 private:
  struct System;
  std::unique_ptr<System> system_;
};

}  // namespace sandray::render
