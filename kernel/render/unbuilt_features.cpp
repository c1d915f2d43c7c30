#include "render/unbuilt_features.h"

#include <array>
#include <set>
#include <string>

#include "render/frame_buffers.h"

namespace sandray::render {
namespace {

enum class Feature {
  FinalGather, GlobalIllumination, Caustics, IrradianceParticles, MotionBlur, Displacement, Contours, LightMaps, ShadowMaps,
  UserLights, VisibleLights, FreeForm, Subdivision, Hair, ObjectFiles, FrameBuffers, Passes, Fields, Diagnostics, StateShaders, Inheritance, AutoVolume, LookAt, Count
};

struct FeatureText {
  const char* what;
  const char* instead;
};
constexpr std::array<FeatureText, size_t(Feature::Count)> kTexts = {{
    {"final gathering", "the image has no indirect light from it"},
    {"global illumination (photon maps)", "the image has no indirect light from photons"},
    {"caustics", "the image has no caustic light"},
    {"irradiance particles", "the image has no indirect light from them"},
    {"motion blur", "everything is rendered where its transform and vertices place it, unblurred"},
    {"displacement", "displaced surfaces are rendered undisplaced"},
    {"contour rendering", "no contours are drawn"},
    {"light maps", "the light-map shaders do not run"},
    {"shadow maps", "these lights cast ray-traced shadows instead"},
    {"user area lights", "these lights shine from their origin, as point lights"},
    {"visible area lights", "their shapes are not seen by eye rays"},
    {"free-form surfaces", "they are not rendered"},
    {"subdivision surfaces", "they are not rendered"},
    {"hair", "it is not rendered"},
    {"objects read from files on demand", "they are not rendered"},
    {"user frame buffers and frame buffers other than the primary one and depth", "they are neither rendered nor written"},
    {"render passes", "the camera renders the scene once, without them"},
    {"field rendering", "whole frames are rendered"},
    {"diagnostic modes", "the image is rendered as usual"},
    {"state shaders", "they do not run"},
    {"inheritance shaders", "flags and materials are inherited the standard way"},
    {"automatic volumes (autovolume)", "rays are in the volumes the materials' volume lists give"},
    {"the camera's lookat", "the camera instance's transform alone places the camera"},
}};

const mi::Statement* find(const mi::Element& e, const char* keyword) { return mi::lastStatement(e, keyword); }

// A statement that switches something on: no argument, `on`, a mode other than `off`, or a
// number other than 0.
bool switchedOn(const mi::Statement* s) { return s && (s->args.empty() || mi::switchesOn(s->args[0])); }
bool switchedOff(const mi::Statement* s) { return s && !switchedOn(s); }
// The classic statement or the string option of the same name, whichever is last.
const mi::Statement* option(const mi::Element& options, const std::string& name) {
  const mi::Statement* found = nullptr;
  for (const mi::Statement& s : options.statements)
    if (s.keyword == name || s.keyword == "\"" + name + "\"") found = &s;
  return found;
}

class Findings {
 public:
  void add(Feature f, const mi::Element& by, const SourceLocation& at) {
    Seen& seen = seen_[size_t(f)];
    if (seen.count++ == 0) {
      seen.by = std::string(mi::elementKindName(by.kind)) + " \"" + by.name + "\"";
      seen.at = at.known() ? at : by.location;
    }
  }
  void drop(Feature f) { seen_[size_t(f)] = Seen{}; }

  void report(Messages& messages) const {
    for (size_t f = 0; f < seen_.size(); ++f) {
      const Seen& seen = seen_[f];
      if (!seen.count) continue;
      std::string text = std::string("render: ") + kTexts[f].what + ": not built yet, " + kTexts[f].instead + " (" + seen.by;
      if (seen.count > 1) text += " and " + std::to_string(seen.count - 1) + " more";
      messages.warning(Module::Render, seen.at, text + ")");
    }
  }

 private:
  struct Seen {
    std::string by;  // `kind "name"` of the first element that asks for the feature
    SourceLocation at;
    size_t count = 0;
  };
  std::array<Seen, size_t(Feature::Count)> seen_{};
};

void checkOptions(const mi::Element& options, Findings& found) {
  const std::pair<const char*, Feature> switches[] = {
      {"finalgather", Feature::FinalGather}, {"globillum", Feature::GlobalIllumination}, {"caustic", Feature::Caustics},
      {"irradiance particles", Feature::IrradianceParticles}, {"autovolume", Feature::AutoVolume}};
  for (const auto& [name, feature] : switches)
    if (const mi::Statement* s = option(options, name); switchedOn(s)) found.add(feature, options, s->location);
  for (const char* contour : {"contour store", "contour contrast"})
    if (const mi::Statement* s = find(options, contour)) found.add(Feature::Contours, options, s->location);
  if (const mi::Statement* field = find(options, "field"); switchedOn(field))
    found.add(Feature::Fields, options, field->location);
  for (const mi::Statement& s : options.statements) {
    if (s.keyword.rfind("diagnostic ", 0) == 0 && switchedOn(&s)) found.add(Feature::Diagnostics, options, s.location);
    if (s.keyword == "state" && !s.shaders.empty()) found.add(Feature::StateShaders, options, s.location);
    if (s.keyword == "inheritance") found.add(Feature::Inheritance, options, s.location);
    if (s.keyword == "frame buffer") found.add(Feature::FrameBuffers, options, s.location);
  }
}

void checkCamera(const mi::Element& camera, Findings& found) {
  for (const FrameBuffer& fb : frameBuffersOf(camera))
    if (!fb.rendered() && !fb.fileName.empty()) found.add(Feature::FrameBuffers, camera, fb.at);  // a file expected
  for (const mi::Statement& s : camera.statements) {
    if (s.keyword == "pass") found.add(Feature::Passes, camera, s.location);
    if (s.keyword == "lookat") found.add(Feature::LookAt, camera, s.location);
  }
}

// Motion data goes to `moving`: it asks for motion blur only when the shutter is open.
void checkObject(const mi::Element& object, Findings& found, Findings& moving) {
  if (const mi::Statement* file = find(object, "file")) found.add(Feature::ObjectFiles, object, file->location);
  if (!object.geometry) return;
  for (const mi::Statement& s : object.geometry->other) {
    if (s.keyword == "hair") found.add(Feature::Hair, object, s.location);
    if (s.keyword == "subdivision surface" || s.keyword == "ccmesh") found.add(Feature::Subdivision, object, s.location);
  }
  for (const mi::ObjectGroup& g : object.geometry->groups) {
    for (const mi::Statement& s : g.other) {
      if (s.keyword == "surface") found.add(Feature::FreeForm, object, s.location);
      if (s.keyword == "subdivision surface") found.add(Feature::Subdivision, object, s.location);
    }
    for (const mi::VertexRun& run : g.vertexRuns)
      if (run.layout.motion) {
        moving.add(Feature::MotionBlur, object, object.location);
        break;
      }
  }
}

void checkLight(const mi::Element& light, bool shadowMaps, Findings& found) {
  if (const mi::Statement* map = find(light, "shadowmap"); shadowMaps && switchedOn(map))
    found.add(Feature::ShadowMaps, light, map->location);
  if (const mi::Statement* s = find(light, "user")) found.add(Feature::UserLights, light, s->location);
  const mi::Statement* visible = find(light, "visible");
  if (switchedOn(visible))
    for (const char* shape : {"rectangle", "disc", "sphere", "cylinder", "object", "user"})
      if (find(light, shape)) {
        found.add(Feature::VisibleLights, light, visible->location);
        break;
      }
}

void checkMaterial(const mi::Element& material, Findings& found) {
  const std::pair<const char*, Feature> slots[] = {
      {"displace", Feature::Displacement}, {"contour", Feature::Contours}, {"lightmap", Feature::LightMaps}};
  for (const auto& [slot, feature] : slots)
    if (const mi::Statement* s = find(material, slot); s && !s->shaders.empty()) found.add(feature, material, s->location);
}

}  // namespace

void reportUnbuiltFeatures(const db::Database& db, const RenderedScene& rendered, Messages& messages) {
  Findings found, moving;
  const mi::Element* options = rendered.options;
  if (options) checkOptions(*options, found);
  if (rendered.camera) checkCamera(*rendered.camera, found);
  if (rendered.scene) {
    std::set<db::Tag> objects;
    for (const SceneInstance& si : rendered.scene->instances()) {
      if (const db::StoredElement* inst = db.get(si.instance)) {
        const mi::Statement* motion = find(inst->element, "motion transform");
        if (motion && !find(inst->element, "motion off")) moving.add(Feature::MotionBlur, inst->element, motion->location);
      }
      if (!objects.insert(si.object).second) continue;
      if (const db::StoredElement* object = db.get(si.object)) checkObject(object->element, found, moving);
    }
    const bool shadowMaps = !(options && switchedOff(find(*options, "shadowmap"))) &&
                            !(rendered.settings && rendered.settings->shadow == 0);
    std::set<db::Tag> lights;
    for (const SceneLight& l : rendered.scene->lights())
      if (const db::StoredElement* light = db.get(l.light); light && lights.insert(l.light).second)
        checkLight(light->element, shadowMaps, found);
  }
  for (db::Tag tag : rendered.materials)
    if (const db::StoredElement* material = db.get(tag)) checkMaterial(material->element, found);
  // What the options switch off is not asked for, whatever the materials say.
  if (rendered.settings && rendered.settings->no_displace) found.drop(Feature::Displacement);
  if (options && switchedOff(find(*options, "lightmap"))) found.drop(Feature::LightMaps);
  found.report(messages);
  // The shutter opens (closes later than it opens) and `motion` is not off.
  const miOptions* settings = rendered.settings;
  if (settings && settings->shutter > settings->shutter_delay && !(options && switchedOff(option(*options, "motion"))))
    moving.report(messages);
}

}  // namespace sandray::render
