#include "cmd/geometry_shaders.h"

#include <cstring>
#include <set>

#include "cmd/scene_builder.h"
#include "mi/parser.h"
#include "plugins/geometry_edit.h"

namespace sandray {
namespace {

// Collects the elements of .mi text a sandbox worker sent back; anything else it holds is
// counted as out of place (the text is untrusted).
class ReturnedElements final : public mi::Target {
 public:
  std::vector<mi::Element> elements;
  int outOfPlace = 0;

  void element(mi::Element& e, bool incremental) override {
    if (incremental) ++outOfPlace;
    elements.push_back(std::move(e));
  }
  void link(const std::string&, const SourceLocation&) override { ++outOfPlace; }
  void setVariable(const std::string&, const std::string*, const SourceLocation&) override { ++outOfPlace; }
  void registry(mi::Registry&) override { ++outOfPlace; }
  void declaration(mi::Declaration&) override { ++outOfPlace; }
  void gui(mi::GuiBlock&) override { ++outOfPlace; }
  void deleteElement(const std::string&, const SourceLocation&) override { ++outOfPlace; }
  void touch(const std::string&, const SourceLocation&) override { ++outOfPlace; }
  void call(mi::ShaderList&, const std::string*, const std::string*, const SourceLocation&) override { ++outOfPlace; }
  void render(const std::string&, const std::string&, const std::string&, const SourceLocation&) override { ++outOfPlace; }
  void verbose(int, const SourceLocation&) override { ++outOfPlace; }
  void echo(const std::string&, const SourceLocation&) override { ++outOfPlace; }
  void system(const std::string&, const SourceLocation&) override { ++outOfPlace; }
  void debug(const std::string&, const std::string*, const SourceLocation&) override { ++outOfPlace; }
  void versionCheck(mi::VersionCheck, const std::string&, const SourceLocation&) override { ++outOfPlace; }
  void memory(int64_t, const SourceLocation&) override { ++outOfPlace; }
  void code(const std::string&, const SourceLocation&) override { ++outOfPlace; }
};

// Runs the instance's bound geometry shader here; `made` gets what it defined.
void runBound(db::Database& db, plugins::ShaderHost& shaders, const plugins::BoundList& bound, db::Tag instance,
              miCamera* camera, miOptions* options, Messages& messages, db::GeometryResult& made) {
  const db::StoredElement* inst = db.get(instance);
  const std::string scope = geometryScope(inst->element.name);
  miState state;
  std::memset(&state, 0, sizeof state);
  state.version = MI_STATE_VERSION;
  state.type = miRAY_NONE;
  state.camera = camera;
  state.options = options;
  state.instance = instance;
  miTag result = miNULLTAG;
  plugins::GeometryEdit edit(db, messages, scope, inst->element.location);
  {
    plugins::GeometryEdit::Scope active(edit);
    shaders.run(bound, &result, &state);
  }
  made.group = edit.finish(scope + "result");
  made.names = edit.definedNames();
}

class GeometryPass {
 public:
  GeometryPass(db::Database& db, plugins::ShaderHost& shaders, miCamera* camera, miOptions* options,
               SandboxedCallHandler* sandboxed, Messages& messages)
      : db_(db), shaders_(shaders), camera_(camera), options_(options), sandboxed_(sandboxed), messages_(messages) {}

  // The instances below `group`, and below what their shaders made, each once.
  bool walk(db::Tag group, int depth) {
    const db::StoredElement* g = db_.get(group);
    if (!g || depth > 64 || !visited_.insert(group).second) return true;
    // Shaders add elements and delete their own old ones, never this group's: its members stay.
    bool ok = true;
    for (const std::string& member : g->element.members) {
      const db::StoredElement* inst = db_.find(member);
      if (!inst || inst->element.kind != mi::ElementKind::Instance) continue;
      const db::Tag tag = inst->tag;
      if (inst->element.item.empty() && !inst->element.shaders.empty()) {
        ok = run(tag) && ok;
        if (const db::GeometryResult* made = db_.geometryResult(tag)) ok = walk(made->group, depth + 1) && ok;
        continue;
      }
      const db::StoredElement* item = db_.find(inst->element.item);
      if (item && item->element.kind == mi::ElementKind::Instgroup) ok = walk(item->tag, depth + 1) && ok;
    }
    return ok;
  }

 private:
  bool run(db::Tag instanceTag) {
    const db::StoredElement* inst = db_.get(instanceTag);
    const db::GeometryResult* old = db_.geometryResult(instanceTag);
    if (old && old->instanceVersion == inst->version && db_.get(old->group)) return true;
    if (old)
      for (const std::string& name : old->names)
        if (db_.find(name)) db_.remove(name, inst->element.location, messages_);
    db_.setGeometryResult(instanceTag, db::GeometryResult{});
    const std::string name = inst->element.name;
    const SourceLocation at = inst->element.location;
    const uint64_t version = inst->version;
    plugins::BoundList bound;
    if (!shaders_.bind(inst->element.shaders, bound)) return false;
    db::GeometryResult made;
    if (shaders_.reachesSandboxed(bound)) {
      if (!sandboxed_) {
        messages_.error(Module::Render, at,
                        "instance \"" + name + "\": its geometry shader is in a sandboxed library and no sandbox is "
                        "attached; trust the library (-trust) to run it in the renderer");
        return false;
      }
      std::string text;
      if (!sandboxed_->runGeometry(db_, name, at, messages_, text) || !defineReturned(text, name, at, made)) return false;
    } else {
      runBound(db_, shaders_, bound, instanceTag, camera_, options_, messages_, made);
    }
    made.instanceVersion = version;
    if (!made.group)
      messages_.warning(Module::Render, at, "instance \"" + name + "\": its geometry shader made nothing");
    db_.setGeometryResult(instanceTag, std::move(made));
    return true;
  }

  // Defines what a sandbox worker made for `instance`: objects, instances and instance groups,
  // every one named inside the instance's scope; all of them or, after reporting, none.
  bool defineReturned(const std::string& text, const std::string& instance, const SourceLocation& at,
                      db::GeometryResult& made) {
    const std::string scope = geometryScope(instance);
    ReturnedElements returned;
    const size_t errorsBefore = messages_.errorCount();
    {
      mi::Environment environment;
      mi::Preprocessor input(messages_, environment, mi::IncludeSettings{{}, 0});
      input.openText(text, "<geometry of " + instance + " from the sandbox worker>");
      mi::Parser parser(input, returned, messages_, environment);
      parser.parse();
    }
    std::string problem;
    if (messages_.errorCount() != errorsBefore) problem = "text that does not parse";
    if (returned.outOfPlace) problem = "statements other than elements";
    for (const mi::Element& e : returned.elements) {
      const bool ours = e.name.compare(0, scope.size(), scope) == 0;
      const bool kind = e.kind == mi::ElementKind::Object || e.kind == mi::ElementKind::Instance ||
                        e.kind == mi::ElementKind::Instgroup;
      if (!ours || !kind) problem = "\"" + e.name + "\", which is not an object, instance or group of its own";
      else if (db_.find(e.name)) problem = "\"" + e.name + "\", which exists already";
    }
    if (!problem.empty()) {
      messages_.error(Module::Sandbox, at,
                      "instance \"" + instance + "\": the sandbox worker that ran its geometry shader sent back " +
                          problem + "; nothing it made is used");
      return false;
    }
    for (mi::Element& e : returned.elements) {
      e.location = at;
      made.names.push_back(e.name);
      db_.define(std::move(e), false, messages_);
    }
    if (const db::StoredElement* group = db_.find(scope + "result"); group && group->element.kind == mi::ElementKind::Instgroup)
      made.group = group->tag;
    return true;
  }

  db::Database& db_;
  plugins::ShaderHost& shaders_;
  miCamera* camera_;
  miOptions* options_;
  SandboxedCallHandler* sandboxed_;
  Messages& messages_;
  std::set<db::Tag> visited_;
};

}  // namespace

bool runGeometryShaderHere(db::Database& db, plugins::ShaderHost& shaders, db::Tag instance, miCamera* camera,
                           miOptions* options, Messages& messages, db::GeometryResult& made) {
  const db::StoredElement* inst = db.get(instance);
  plugins::BoundList bound;
  if (!inst || !shaders.bind(inst->element.shaders, bound)) return false;
  runBound(db, shaders, bound, instance, camera, options, messages, made);
  return true;
}

bool runGeometryShaders(db::Database& db, plugins::ShaderHost& shaders, const db::StoredElement& root,
                        miCamera* camera, miOptions* options, SandboxedCallHandler* sandboxed, Messages& messages) {
  GeometryPass pass(db, shaders, camera, options, sandboxed, messages);
  return pass.walk(root.tag, 0);
}

}  // namespace sandray
