#include "render/ray_visibility.h"

#include <algorithm>

namespace sandray::render {
namespace {

// `on` 3, `off` 0, a number as the mode it gives (bits outside cast and receive ignored).
int8_t modeOf(const mi::Statement& s) {
  if (s.args.empty()) return 3;
  const mi::Value& v = s.args[0];
  if (v.kind == mi::Value::Kind::Boolean) return v.boolean ? 3 : 0;
  if (v.isNumber()) return int8_t(std::clamp<int64_t>(int64_t(v.number), 0, 255) & 3);
  return -1;
}

int8_t first(int8_t mine, int8_t below) { return mine >= 0 ? mine : below; }

}  // namespace

VisibilityFlags VisibilityFlags::of(const mi::Element& element) {
  VisibilityFlags f;
  int8_t trace = -1;
  for (const mi::Statement& s : element.statements) {
    if (s.keyword == "visible")
      f.visible = modeOf(s) < 0 ? -1 : int8_t(modeOf(s) != 0);
    else if (s.keyword == "shadow")
      f.shadow = modeOf(s);
    else if (s.keyword == "trace")
      trace = modeOf(s);
    else if (s.keyword == "reflection")
      f.reflection = modeOf(s);
    else if (s.keyword == "refraction")
      f.refraction = modeOf(s);
    else if (s.keyword == "transparency")
      f.transparency = modeOf(s);
  }
  // `trace off` hides the object from secondary rays; its own still see the others.
  const int8_t traced = trace < 0 ? -1 : trace ? 3 : 2;
  f.reflection = first(f.reflection, traced);
  f.refraction = first(f.refraction, traced);
  f.transparency = first(f.transparency, traced);
  return f;
}

VisibilityFlags VisibilityFlags::over(const VisibilityFlags& below) const {
  VisibilityFlags f;
  f.visible = first(visible, below.visible);
  f.shadow = first(shadow, below.shadow);
  f.reflection = first(reflection, below.reflection);
  f.refraction = first(refraction, below.refraction);
  f.transparency = first(transparency, below.transparency);
  return f;
}

RayVisibility VisibilityFlags::resolve() const {
  RayVisibility v;
  v.seenBy = v.sees = 0;
  const struct {
    int8_t mode;
    uint32_t ray;
  } modes[] = {{shadow, kShadowRays}, {reflection, kReflectionRays}, {refraction, kRefractionRays},
               {transparency, kTransparencyRays}};
  for (const auto& [mode, ray] : modes) {
    const int8_t m = mode < 0 ? 3 : mode;
    if (m & 1) v.seenBy |= uint8_t(ray);
    if (m & 2) v.sees |= uint8_t(ray);
  }
  if (visible != 0) v.seenBy |= uint8_t(kEyeRays);
  return v;
}

}  // namespace sandray::render
