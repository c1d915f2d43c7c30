// The mental ray camera: camera space has the eye at the origin looking down -Z
// with +Y up; `focal` and `aperture` (the film width) set the field of view,
// `aspect` the image's width/height; `focal infinity` is orthographic. Raster
// coordinates run from (0, 0) at the lower left to (xres, yres), as in mental ray.
// The camera instance's transform is world-to-camera.
#pragma once

#include <array>
#include <cstdint>

namespace sandray::render {

using Matrix4 = std::array<float, 16>;  // row-major, row vectors, translation in 12..14 (mental ray's order)

struct Vec3 {
  float x = 0, y = 0, z = 0;
};

struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit length
  float tnear = 0;
  float tfar = 0;
};

// The largest image side sandray renders: the sampler indexes up to 16 lattice points per
// pixel side with an int, and a larger image than this could not be held anyway.
constexpr int kMaxResolution = 1 << 20;

struct CameraSettings {
  bool orthographic = false;
  float focal = 1;
  float aperture = 1;
  float aspect = 1;
  int xResolution = 768;
  int yResolution = 576;
  float xOffset = 0, yOffset = 0;   // image offset in pixels
  int windowXl = 0, windowYl = 0, windowXh = 768, windowYh = 576;
  float clipNear = 0.001f, clipFar = 1e6f;
  Matrix4 worldToCamera{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

class CameraModel {
 public:
  // Returns false (and leaves the model unusable) when the matrix is singular or a
  // setting is out of range; `problem` says which.
  bool configure(const CameraSettings& settings, const char** problem);

  // The eye ray through raster position (x, y), in world space.
  Ray primaryRay(float rasterX, float rasterY) const {
    Ray r;
    primaryRay(rasterX, rasterY, r);
    return r;
  }
  // The same ray, written into every field of `out` (for batches: faster than a copy of the
  // returned one, docs/benchmarks.md).
  void primaryRay(float rasterX, float rasterY, Ray& out) const;
  // The direction the camera looks in (camera space -Z), in world space, unit length.
  Vec3 viewAxis() const { return viewAxis_; }
  // Whether pixel (px, py) lies inside the camera's window.
  bool inWindow(int px, int py) const;
  const CameraSettings& settings() const { return s_; }

 private:
  CameraSettings s_;
  Matrix4 cameraToWorld_{};
  Vec3 eye_;       // the camera's origin in world space
  Vec3 viewAxis_;  // camera space -Z in world space, unit length
};

// Inverts a 4x4 matrix (row vectors); false if it is singular.
bool invert(const Matrix4& m, Matrix4& out);
Vec3 transformPoint(const Matrix4& m, const Vec3& p);
Vec3 transformVector(const Matrix4& m, const Vec3& v);

}  // namespace sandray::render
