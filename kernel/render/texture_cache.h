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
  // Loads the OpenImageIO module and makes the texture system now, on the calling thread,
  // instead of at the first lookup. A render whose scene has image textures calls it before
  // its render phase (as a sandbox worker does before its first band): loading takes 0.3 s,
  // during which the render threads would wait on the first lookup, and the libraries'
  // per-thread start-up then belongs to the main thread rather than to a render thread that
  // may end first. A failure is reported by the lookups.
  void prepare();

 private:
  struct System;
  std::unique_ptr<System> system_;
};

}  // namespace sandray::render
