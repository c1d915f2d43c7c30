#include "cmd/scene_builder.h"

#include "mi/echo_writer.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <new>
#include <stdexcept>

#include "cmd/geometry_shaders.h"
#include "cmd/version.h"
#include "db/references.h"
#include "shader.h"

extern char** environ;

namespace sandray {

SceneBuilder::SceneBuilder(db::Database& db, Messages& messages, const mi::Environment& environment,
                           SessionSettings settings, plugins::LibraryRegistry& libraries, plugins::ShaderHost& shaders,
                           std::FILE* out, std::FILE* err)
    : db_(db),
      messages_(messages),
      environment_(environment),
      settings_(settings),
      out_(out),
      err_(err),
      libraries_(libraries),
      shaders_(shaders) {}

void SceneBuilder::link(const std::string& library, const SourceLocation& at) {
  db_.addLink(db::LinkedLibrary{library, at});
  if (settings_.loadLibraries)
    libraries_.link(library, at);
  else
    messages_.info(Module::Plugins, at, "link \"" + library + "\" recorded; loading libraries is off in this session");
}

const plugins::BlockLayout* SceneBuilder::layoutFor(const mi::Declaration& d) {
  auto it = layouts_.find(&d);
  if (it != layouts_.end()) return &it->second;
  try {
    return &layouts_.emplace(&d, plugins::layoutParameters(d.params)).first->second;
  } catch (const std::invalid_argument& e) {
    messages_.error(Module::Plugins, d.location, "shader \"" + d.name + "\": " + e.what());
    return &layouts_.emplace(&d, plugins::BlockLayout{}).first->second;
  }
}

void SceneBuilder::checkCalls(const mi::ShaderList& list) {
  for (const mi::ShaderCall& c : list) {
    if (c.kind == mi::ShaderCall::Kind::Reference) continue;
    const mi::Declaration* d = db_.declaration(c.declaration);
    if (!d) continue;  // reported when the shader is used; the declaration may follow
    plugins::ParameterBlockBuilder check(db_, messages_, false);
    plugins::ParameterBlock ignored;
    check.build(c.declaration, *layoutFor(*d), c.params, ignored);
  }
}

void SceneBuilder::setVariable(const std::string& name, const std::string* value, const SourceLocation& at) {
  messages_.report(Severity::Debug, Module::Command, at,
                   value ? "set \"" + name + "\" = \"" + *value + "\"" : "unset \"" + name + "\"");
}

void SceneBuilder::registry(mi::Registry& r) {
  messages_.report(Severity::Debug, Module::Command, r.location, "registry \"" + r.name + "\" defined");
}

void SceneBuilder::declaration(mi::Declaration& d) {
  ++jobs_.declarations;
  // A phenomenon's body shaders are local to it: checked here, never entered in the database.
  for (const mi::Element& e : d.body) {
    checkCalls(e.shaders);
    for (const mi::Statement& s : e.statements) checkCalls(s.shaders);
  }
  for (const mi::Statement& s : d.phenomenonItems) checkCalls(s.shaders);
  db_.declare(std::move(d), messages_);
}

void SceneBuilder::gui(mi::GuiBlock& g) { db_.addGui(std::move(g)); }

void SceneBuilder::defineInlineShaders(mi::ShaderList& list) {
  for (mi::ShaderCall& c : list) {
    if (c.kind != mi::ShaderCall::Kind::Inline) continue;
    mi::Element named;
    named.kind = mi::ElementKind::Shader;
    named.name = c.name;
    named.location = c.location;
    mi::ShaderCall body = c;
    body.kind = mi::ShaderCall::Kind::Anonymous;
    body.name.clear();
    named.shaders.push_back(std::move(body));
    db_.define(std::move(named), c.incremental, messages_);
  }
}

void SceneBuilder::element(mi::Element& e, bool incremental) {
  ++jobs_.elements;
  checkCalls(e.shaders);
  for (const mi::Statement& s : e.statements) checkCalls(s.shaders);
  defineInlineShaders(e.shaders);
  for (mi::Statement& s : e.statements) defineInlineShaders(s.shaders);
  db_.define(std::move(e), incremental, messages_);
}

void SceneBuilder::deleteElement(const std::string& name, const SourceLocation& at) {
  ++jobs_.deletes;
  db_.remove(name, at, messages_);
}

void SceneBuilder::touch(const std::string& name, const SourceLocation& at) {
  ++jobs_.touches;
  db_.touch(name, at, messages_);
}

void SceneBuilder::call(mi::ShaderList& shaders, const std::string* cameraInstance, const std::string* options,
                        const SourceLocation& at) {
  ++jobs_.calls;
  // The Commands page: a state filled with nulls, with the camera and options set up when named.
  miState state;
  std::memset(&state, 0, sizeof state);
  state.version = MI_STATE_VERSION;
  if (cameraInstance) {
    const db::StoredElement* c = db_.find(*cameraInstance);
    if (!c || c->element.kind != mi::ElementKind::Instance || !shaders_.views().camera(c->tag)) {
      messages_.error(Module::Command, at, "call: no camera instance named \"" + *cameraInstance + "\"");
      return;
    }
    state.camera_inst = c->tag;
    state.camera = static_cast<miCamera*>(shaders_.views().camera(c->tag));
    const db::StoredElement* o = db_.find(*options);
    if (!o || o->element.kind != mi::ElementKind::Options) {
      messages_.error(Module::Command, at, "call: no options named \"" + *options + "\"");
      return;
    }
    state.options = static_cast<miOptions*>(shaders_.views().options(o->tag));
  }
  plugins::BoundList bound;
  if (!shaders_.bind(shaders, bound)) return;
  if (shaders_.reachesSandboxed(bound)) {
    // Its code is not in this process: the call runs in a sandbox worker, on the scene as it is now.
    if (!sandboxedCalls_) {
      messages_.error(Module::Command, at, "call: the shaders are in a sandboxed library, and this session has no sandbox");
      return;
    }
    std::string statement;
    mi::MiFormatter format(statement);
    statement += "call ";
    format.shaders(shaders);
    if (cameraInstance) {
      statement += ", ";
      format.string(*cameraInstance);
      statement += ' ';
      format.string(*options);
    }
    statement += '\n';
    sandboxedCalls_->runCall(db_, statement, at, messages_);
    return;
  }
  // The return value is ignored, as the Commands page says; init and exit are not called.
  size_t resultBytes = sizeof(miColor);
  for (const plugins::ShaderInstance* inst : bound) resultBytes = std::max(resultBytes, inst->function->result.size);
  std::vector<uint64_t> result((resultBytes + 7) / 8 + 1, 0);
  shaders_.runForCall(bound, result.data(), &state);
}

bool SceneBuilder::checkRenderArguments(const std::string& root, const std::string& cam, const std::string& opt,
                                        const SourceLocation& at, const db::StoredElement*& r,
                                        const db::StoredElement*& c, const db::StoredElement*& o) {
  bool ok = true;
  auto need = [&](const std::string& name, mi::ElementKind kind, const char* what) -> const db::StoredElement* {
    const db::StoredElement* e = db_.find(name);
    if (!e) {
      const SourceLocation* d = db_.deletedAt(name);
      messages_.error(Module::Command, at,
                      std::string("render: no ") + what + " named \"" + name + "\"" + (d ? " (deleted at " + d->str() + ")" : ""));
      ok = false;
      return nullptr;
    }
    if (e->element.kind != kind) {
      messages_.error(Module::Command, at,
                      std::string("render: \"") + name + "\" is a " + mi::elementKindName(e->element.kind) + ", not an " + what);
      ok = false;
      return nullptr;
    }
    return e;
  };
  r = need(root, mi::ElementKind::Instgroup, "instance group");
  c = need(cam, mi::ElementKind::Instance, "instance");
  o = need(opt, mi::ElementKind::Options, "options element");
  if (c) {
    const db::StoredElement* item = db_.find(c->element.item);
    if (!item || item->element.kind != mi::ElementKind::Camera) {
      messages_.error(Module::Command, at, "render: instance \"" + cam + "\" does not instance a camera");
      ok = false;
    }
  }
  if (r && c) {
    bool inRoot = false;
    for (const std::string& m : r->element.members) inRoot = inRoot || m == cam;
    if (!inRoot) {
      messages_.error(Module::Command, at, "render: camera instance \"" + cam + "\" is not a member of the root group \"" + root + "\"");
      ok = false;
    }
    int uses = 0;
    db_.forEach([&](const db::StoredElement& se) {
      if (se.element.kind != mi::ElementKind::Instgroup) return;
      for (const std::string& m : se.element.members)
        if (m == cam) ++uses;
    });
    if (uses > 1) {
      messages_.error(Module::Command, at,
                      "render: camera instance \"" + cam + "\" is in " + std::to_string(uses) + " instance groups; it must be instanced once");
      ok = false;
    }
  }
  if (r) {
    for (const db::DanglingReference& d : db::findDangling(db_, r)) {
      messages_.error(Module::Command, d.to.location, "render: " + db::describe(d));
      ok = false;
    }
  }
  return ok;
}

void SceneBuilder::render(const std::string& root, const std::string& cameraInstance, const std::string& options,
                          const SourceLocation& at) {
  ++jobs_.renders;
  const db::StoredElement *r = nullptr, *c = nullptr, *o = nullptr;
  if (!checkRenderArguments(root, cameraInstance, options, at, r, c, o)) return;
  if (renderer_) {
    // What geometry shaders make is defined here, outside the renderer's own out-of-memory
    // handling: running out while defining it fails this render, not the session.
    try {
      auto* opt = static_cast<miOptions*>(shaders_.views().options(o->tag));
      if (!(opt && opt->no_geometry) &&
          !runGeometryShaders(db_, shaders_, *r, static_cast<miCamera*>(shaders_.views().camera(c->tag)), opt,
                              sandboxedCalls_, messages_))
        return;
    } catch (const std::bad_alloc&) {
      messages_.error(Module::Render, at, "render: out of memory running the geometry shaders; nothing is rendered");
      return;
    }
    renderer_->render(db_, *r, *c, *o, at, messages_);
    return;
  }
  db::ElementStatistics s = db_.statistics();
  using K = mi::ElementKind;
  auto n = [&](K k) { return std::to_string(s.count[static_cast<int>(k)]); };
  std::fprintf(out_,
               "render \"%s\" \"%s\" \"%s\": %zu elements (%s instances, %s objects with %zu triangles, %s lights, "
               "%s materials, %s cameras), %zu declarations, %zu linked libraries\n",
               root.c_str(), cameraInstance.c_str(), options.c_str(), db_.size(), n(K::Instance).c_str(),
               n(K::Object).c_str(), s.triangles, n(K::Light).c_str(), n(K::Material).c_str(), n(K::Camera).c_str(),
               db_.declarations().size(), db_.links().size());
  std::fflush(out_);
  messages_.error(Module::Render, at, "render: the scene is valid, but no renderer is attached to this session; no image was written");
}

void SceneBuilder::verbose(int level, const SourceLocation&) { messages_.setSceneLevel(level); }

void SceneBuilder::echo(const std::string& message, const SourceLocation&) {
  // The Commands page: echo prints to stdout at verbosity 4 or higher.
  if (messages_.level() < 4) return;
  std::fprintf(out_, "%s\n", message.c_str());
  std::fflush(out_);
}

void SceneBuilder::system(const std::string& command, const SourceLocation& at) {
  ++jobs_.systems;
  if (!settings_.allowSystem) {
    messages_.error(Module::Command, at, "system \"" + command + "\" refused: shell commands run only with -allow_system");
    return;
  }
  std::fflush(out_);
  std::fflush(err_);
  pid_t pid;
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  int rc = posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ);
  if (rc != 0) {
    messages_.error(Module::Command, at, std::string("system: cannot start /bin/sh: ") + std::strerror(rc));
    return;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    messages_.info(Module::Command, at, "system \"" + command + "\" exited with status 0");
  } else if (WIFEXITED(status)) {
    messages_.warning(Module::Command, at,
                      "system \"" + command + "\" exited with status " + std::to_string(WEXITSTATUS(status)));
  } else if (WIFSIGNALED(status)) {
    messages_.warning(Module::Command, at,
                      "system \"" + command + "\" was killed by signal " + std::to_string(WTERMSIG(status)));
  }
}

void SceneBuilder::versionCheck(mi::VersionCheck kind, const std::string& version, const SourceLocation& at) {
  std::vector<long> wanted, ours;
  parseDottedVersion(kMentalRayVersion, ours);
  if (!parseDottedVersion(version, wanted)) {
    // A malformed version string is a mistake in the file, not a failed requirement: go on.
    messages_.error(Module::Command, at, "expected a version of dot-separated numbers such as \"3.14\", found \"" + version + "\"");
    return;
  }
  int c = compareVersions(wanted, ours);
  bool ok = kind == mi::VersionCheck::AtLeast ? c <= 0 : kind == mi::VersionCheck::AtMost ? c >= 0 : c == 0;
  if (ok) return;
  const char* rule = kind == mi::VersionCheck::AtLeast ? "at least" : kind == mi::VersionCheck::AtMost ? "at most" : "exactly";
  messages_.error(Module::Command, at,
                  "this file requires mental ray " + std::string(rule) + " " + version + "; sandray reads the scene language of mental ray " +
                      kMentalRayVersion + "; reading stops here");
  aborted_ = true;
}

void SceneBuilder::memory(int64_t megabytes, const SourceLocation& at) {
  memoryLimitMb_ = megabytes;
  messages_.info(Module::Command, at, "memory limit of " + std::to_string(megabytes) + " MB noted (sandray does not page the database out)");
}

void SceneBuilder::code(const std::string& source, const SourceLocation& at) {
  (void)source;
  messages_.error(Module::Command, at, "code: compiling C source at parse time is not supported; build a shader library and `link` it");
}

}  // namespace sandray
