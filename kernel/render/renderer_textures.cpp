// Renderer, textures: image files through the texture cache (read again when touched),
// shader textures.
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/files.h"
#include "render/ray_math.h"
#include "shader.h"

namespace sandray::render {

void Renderer::resolveTextureFiles(const db::Database& db) {
  textureFiles_.clear();
  db.forEach([&](const db::StoredElement& e) {
    if (e.element.kind != mi::ElementKind::Texture || !e.element.shaders.empty()) return;
    TextureFile t;
    t.path = e.element.item;
    if (!t.path.empty() && t.path[0] != '/') {
      // Relative names: the texture path's folders, the working folder, then the folder of the
      // file that named it (where a file that is nowhere is then reported missing).
      auto onPath = std::find_if(texturePaths_.begin(), texturePaths_.end(),
                                 [&](const std::string& folder) { return isRegularFile(folder + "/" + t.path); });
      if (onPath != texturePaths_.end()) {
        t.path = *onPath + "/" + t.path;
      } else if (!isRegularFile(t.path) && e.element.location.known()) {
        const std::string& scene = FileNames::name(e.element.location.file);
        size_t slash = scene.rfind('/');
        if (slash != std::string::npos) t.path = scene.substr(0, slash + 1) + t.path;
      }
    }
    for (const mi::Statement& s : e.element.statements)
      if (s.keyword == "filter") t.filterScale = s.args.empty() ? 1.0f : std::max(0.0f, float(s.args[0].number));
    // A texture changed or touched since the last render is read from its file again.
    auto seen = textureVersions_.find(e.tag);
    if (seen != textureVersions_.end() && seen->second != e.version) textures_.reload(t.path);
    textureVersions_[e.tag] = e.version;
    textureFiles_.emplace(e.tag, std::move(t));
  });
}

bool Renderer::lookupTexture(unsigned tag, void* stateIn, const float* coord, int channels, float* out) {
  auto* state = static_cast<miState*>(stateIn);
  const db::StoredElement* e = db_ ? db_->get(tag) : nullptr;
  if (!e || e->element.kind != mi::ElementKind::Texture) return false;
  if (!e->element.shaders.empty()) {
    // A shader texture: its shader list, with state->tex at the lookup coordinate.
    const plugins::BoundList* list;
    {
      std::lock_guard<std::mutex> guard(textureLock_);
      auto it = textureShaders_.find(tag);
      if (it == textureShaders_.end()) {
        plugins::BoundList bound;
        if (!shaders_.bindShared(e->element.shaders, bound)) bound.clear();
        it = textureShaders_.emplace(tag, std::move(bound)).first;
      }
      list = &it->second;
    }
    if (list->empty() || !state) return false;
    miState ts = *state;
    ts.tex = miVector{coord[0], coord[1], coord[2]};
    uint64_t result[8] = {};
    bool ok = shaders_.run(*list, result, &ts);
    const float* f = reinterpret_cast<const float*>(result);
    for (int k = 0; k < channels; ++k) out[k] = f[k];
    return ok;
  }
  auto known = textureFiles_.find(tag);
  if (known == textureFiles_.end()) return false;
  const std::string& file = known->second.path;
  // Filtered: what the pixel's cone covers at the hit, in texture space 0 (so a shader that
  // scales the coordinates filters with the unscaled footprint, as in mental ray), times the
  // element's `filter` scale.
  const ShadingFootprint* hit = currentFootprint();
  TextureCache::Footprint scaled;
  const TextureCache::Footprint* footprint = nullptr;
  if (float k = known->second.filterScale; k > 0 && hit) {
    scaled = TextureCache::Footprint{hit->texture.dsdx * k, hit->texture.dtdx * k, hit->texture.dsdy * k, hit->texture.dtdy * k};
    footprint = &scaled;
  }
  std::string error;
  if (textures_.lookup(file, coord[0], coord[1], footprint, channels, out, error)) return true;
  {
    std::lock_guard<std::mutex> guard(textureLock_);
    auto failed = textureFailed_.emplace(tag, TextureFailure::Unreported).first;
    if (!error.empty() && failed->second == TextureFailure::Unreported) {
      failed->second = TextureFailure::Reported;
      reportUnreadableTexture(*e, file, error);
    }
  }
  const float magenta[4] = {1, 0, 1, 1};  // visible, so that a missing texture is noticed
  for (int k = 0; k < channels; ++k) out[k] = magenta[k < 4 ? k : 3];
  return false;
}

void Renderer::reportUnreadableTexture(const db::StoredElement& texture, const std::string& file, const std::string& why) {
  if (messages_)
    messages_->error(Module::Image, texture.element.location,
                     "texture \"" + texture.element.name + "\": cannot read \"" + file + "\": " + why);
}

void Renderer::reportTexturesFailedWithoutAReason() {
  std::lock_guard<std::mutex> guard(textureLock_);
  for (auto& [tag, failure] : textureFailed_) {
    const db::StoredElement* e = db_ ? db_->get(tag) : nullptr;
    auto file = textureFiles_.find(tag);
    if (failure == TextureFailure::Reported || !e || file == textureFiles_.end()) continue;
    failure = TextureFailure::Reported;
    reportUnreadableTexture(*e, file->second.path, "OpenImageIO gives no reason (a damaged or truncated file?)");
  }
}

}  // namespace sandray::render
