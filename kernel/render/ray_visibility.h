// Which rays see an instance, and which rays from it see others: mental ray's object and
// instance flags `visible`, `shadow`, `trace`, `reflection`, `refraction` and
// `transparency`. A mode is two bits: 1 "cast" (the object is seen by that kind of ray: it
// casts shadows, appears in reflections, through refractions and transparency) and 2
// "receive" (that kind of ray from the object sees the casters: it is shadowed, reflects,
// refracts and looks through to them); `on` is 3, `off` 0, and everything is on by default.
// `visible` is whether eye rays see it; `trace off` hides it from the three kinds of secondary
// rays (mode 2 each: its own rays still see the others), and a mode of its own in the same
// element wins over it.
//
// Renderers apply the cast bits as Embree geometry masks on the instances and the receive
// bits as the masks of the rays an instance's shading sends (a ray with mask 0 sees nothing:
// a reflection that does not receive shows only the environment, a light sample that does
// not receive shadows is unshadowed).
#pragma once

#include <cstdint>

#include "mi/scene_ast.h"

namespace sandray::render {

// Ray kinds, as Embree ray and geometry mask bits.
constexpr uint32_t kEyeRays = 1, kShadowRays = 2, kReflectionRays = 4, kRefractionRays = 8, kTransparencyRays = 16;
constexpr uint32_t kAllRays = 0xffffffffu;  // probes: whatever is there

struct RayVisibility {
  uint8_t seenBy = kEyeRays | kShadowRays | kReflectionRays | kRefractionRays | kTransparencyRays;
  uint8_t sees = kShadowRays | kReflectionRays | kRefractionRays | kTransparencyRays;  // receives
  // The mask of a ray of kind `kind` (one of the secondary or shadow bits) this instance sends.
  uint32_t maskFor(uint32_t kind) const { return (sees & kind) ? kind : 0; }
};

// The flags one object or instance element sets, each -1 when it says nothing.
struct VisibilityFlags {
  int8_t visible = -1;
  int8_t shadow = -1, reflection = -1, refraction = -1, transparency = -1;  // modes 0 .. 3

  static VisibilityFlags of(const mi::Element& element);
  // These flags where they are set, `below` where they are not.
  VisibilityFlags over(const VisibilityFlags& below) const;
  // Unset flags are on.
  RayVisibility resolve() const;
};

}  // namespace sandray::render
