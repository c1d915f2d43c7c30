// What a render's scene asks for that sandray does not render yet (docs/status.md, "not
// yet"): final gathering, global illumination, caustics, motion blur, displacement,
// contours, light maps, shadow maps, user area lights, visible area lights, free-form and subdivision
// surfaces, hair, objects read from files, user frame buffers, render passes
// and field rendering. The render goes on without them; each is named in a warning, so that
// an image that lacks it does not come as a surprise.
#pragma once

#include <vector>

#include "base/messages.h"
#include "db/database.h"
#include "render/render_scene.h"
#include "shader.h"

namespace sandray::render {

// What the render statement reaches: its options and camera, and the instances, objects,
// lights and materials `scene` was compiled from. Only what is reached counts: a declared
// but unused light with a shadow map costs no warning.
struct RenderedScene {
  const mi::Element* options = nullptr;
  const miOptions* settings = nullptr;  // what the options say, as shaders see them (shutter, switches)
  const mi::Element* camera = nullptr;
  const RenderScene* scene = nullptr;
  std::vector<db::Tag> materials;
};

// One warning per feature at the first element that asks for it, with how many others do.
void reportUnbuiltFeatures(const db::Database& db, const RenderedScene& rendered, Messages& messages);

}  // namespace sandray::render
