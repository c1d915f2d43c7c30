#include "render/camera_model.h"

#include <cmath>

namespace sandray::render {

bool invert(const Matrix4& m, Matrix4& out) {
  // Gauss-Jordan with partial pivoting, in double.
  double a[4][8];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 8; ++c) a[r][c] = c < 4 ? m[size_t(r * 4 + c)] : (c - 4 == r ? 1.0 : 0.0);
  for (int c = 0; c < 4; ++c) {
    int pivot = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[pivot][c])) pivot = r;
    if (std::fabs(a[pivot][c]) < 1e-30 || !std::isfinite(a[pivot][c])) return false;
    if (pivot != c)
      for (int k = 0; k < 8; ++k) std::swap(a[c][k], a[pivot][k]);
    double inv = 1.0 / a[c][c];
    for (int k = 0; k < 8; ++k) a[c][k] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      double f = a[r][c];
      if (f == 0) continue;
      for (int k = 0; k < 8; ++k) a[r][k] -= f * a[c][k];
    }
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[size_t(r * 4 + c)] = static_cast<float>(a[r][c + 4]);
  return true;
}

Vec3 transformPoint(const Matrix4& m, const Vec3& p) {
  float x = p.x * m[0] + p.y * m[4] + p.z * m[8] + m[12];
  float y = p.x * m[1] + p.y * m[5] + p.z * m[9] + m[13];
  float z = p.x * m[2] + p.y * m[6] + p.z * m[10] + m[14];
  float w = p.x * m[3] + p.y * m[7] + p.z * m[11] + m[15];
  if (w != 0 && w != 1) return Vec3{x / w, y / w, z / w};
  return Vec3{x, y, z};
}

Vec3 transformVector(const Matrix4& m, const Vec3& v) {
  return Vec3{v.x * m[0] + v.y * m[4] + v.z * m[8], v.x * m[1] + v.y * m[5] + v.z * m[9],
              v.x * m[2] + v.y * m[6] + v.z * m[10]};
}

namespace {
Vec3 normalized(Vec3 v) {
  float len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return len > 0 ? Vec3{v.x / len, v.y / len, v.z / len} : v;
}
}  // namespace

bool CameraModel::configure(const CameraSettings& settings, const char** problem) {
  s_ = settings;
  auto bad = [&](const char* why) {
    if (problem) *problem = why;
    return false;
  };
  if (s_.xResolution < 1 || s_.yResolution < 1) return bad("the resolution must be at least 1 x 1");
  if (s_.xResolution > kMaxResolution || s_.yResolution > kMaxResolution)
    return bad("the resolution may be at most 1048576 x 1048576");
  if (!(s_.aperture > 0)) return bad("the aperture must be positive");
  if (!(s_.aspect > 0)) return bad("the aspect ratio must be positive");
  if (!s_.orthographic && !(s_.focal > 0)) return bad("the focal length must be positive");
  if (!(s_.clipFar > s_.clipNear)) return bad("the far clipping distance must exceed the near one");
  if (!invert(s_.worldToCamera, cameraToWorld_)) return bad("the camera instance's transform is singular");
  eye_ = transformPoint(cameraToWorld_, Vec3{0, 0, 0});
  viewAxis_ = normalized(transformVector(cameraToWorld_, Vec3{0, 0, -1}));
  return true;
}

void CameraModel::primaryRay(float rasterX, float rasterY, Ray& r) const {
  // The film spans `aperture` across the image width and aperture / aspect across its height.
  float filmWidth = s_.aperture;
  float filmHeight = s_.aperture / s_.aspect;
  float fx = (rasterX - 0.5f * s_.xResolution - s_.xOffset) * filmWidth / s_.xResolution;
  float fy = (rasterY - 0.5f * s_.yResolution - s_.yOffset) * filmHeight / s_.yResolution;
  if (s_.orthographic) {
    r.origin = transformPoint(cameraToWorld_, Vec3{fx, fy, 0});
    r.direction = viewAxis_;
    r.tnear = s_.clipNear;
    r.tfar = s_.clipFar;
    return;
  }
  // Clip distances are along the view axis, and the unit direction's -z is focal / length, so
  // along the ray they are length / focal times longer. The camera-space direction is not
  // normalized on its own: the world-space one is.
  const float length = std::sqrt(fx * fx + fy * fy + s_.focal * s_.focal);
  const float scale = length / s_.focal;
  r.origin = eye_;
  r.direction = normalized(transformVector(cameraToWorld_, Vec3{fx, fy, -s_.focal}));
  r.tnear = s_.clipNear * scale;
  r.tfar = s_.clipFar * scale;
}

bool CameraModel::inWindow(int px, int py) const {
  return px >= s_.windowXl && px < s_.windowXh && py >= s_.windowYl && py < s_.windowYh;
}

}  // namespace sandray::render
