#include "shader_host.h"

#include <cmath>
#include <set>

#include <ffi.h>

#include <algorithm>
#include <unordered_map>
#include <cstring>
#include <stdexcept>

#include "base/cache_line_allocator.h"
#include "crash_breadcrumb.h"
#include "shader.h"

namespace sandray::plugins {
namespace {

constexpr int kMaxGraphDepth = 64;

// Written at every shader call: on cache lines of their own (cache_line_allocator.h).
thread_local PerThreadVector<ShaderInstance*> tCallStack;
thread_local uint64_t tEpoch = 1;      // the shading point whose results are cached
thread_local uint64_t tNextEpoch = 1;

// Results of connected shaders at the current shading point, per thread.
struct CachedResult {
  uint64_t epoch = 0;
  PerThreadVector<uint64_t> words;
};
thread_local std::unordered_map<const ShaderInstance*, CachedResult, std::hash<const ShaderInstance*>,
                                std::equal_to<const ShaderInstance*>,
                                CacheLineAllocator<std::pair<const ShaderInstance* const, CachedResult>>>
    tResults;
ShaderHost* gActive = nullptr;

// Prepared libffi call interfaces for the entry points whose signature varies.
struct CallInterfaces {
  ffi_cif version;  // int NAME_version(void)
  ffi_cif init;     // void NAME_init(miState*, params*, miBoolean*)
  ffi_cif exit;     // void NAME_exit(miState*, params*)
  ffi_cif shader;   // miBoolean NAME(result*, miState*, params*)
  ffi_type* three[3] = {&ffi_type_pointer, &ffi_type_pointer, &ffi_type_pointer};
  ffi_type* two[2] = {&ffi_type_pointer, &ffi_type_pointer};
  CallInterfaces() {
    ffi_prep_cif(&version, FFI_DEFAULT_ABI, 0, &ffi_type_sint, nullptr);
    ffi_prep_cif(&init, FFI_DEFAULT_ABI, 3, &ffi_type_void, three);
    ffi_prep_cif(&exit, FFI_DEFAULT_ABI, 2, &ffi_type_void, two);
    ffi_prep_cif(&shader, FFI_DEFAULT_ABI, 3, &ffi_type_sint, three);
  }
};
CallInterfaces& cifs() {
  static CallInterfaces c;
  return c;
}

using ShaderEntry = int (*)(void* result, void* state, void* params);

struct StackFrame {
  explicit StackFrame(ShaderInstance* i) { tCallStack.push_back(i); }
  ~StackFrame() { tCallStack.pop_back(); }
};

// Points state->shader at a shader's frame for the duration of a call, also on unwinding.
struct CurrentShader {
  CurrentShader(void* state, const ShaderInstance& inst) : state_(static_cast<miState*>(state)) {
    if (state_) {
      previous_ = state_->shader;
      if (inst.header) state_->shader = static_cast<const miFunction*>(inst.header);
    }
  }
  ~CurrentShader() {
    if (state_) state_->shader = previous_;
  }
  miState* state_;
  const miFunction* previous_ = nullptr;
};

// Every run of a shader list is a new shading point for the shaders it reaches;
// the point before it is restored afterwards (nested runs, e.g. from secondary rays).
struct ShadingPoint {
  ShadingPoint() : previous_(tEpoch) { tEpoch = ++tNextEpoch; }
  ~ShadingPoint() { tEpoch = previous_; }
  uint64_t previous_;
};

// Two struct layouts hold the same members at the same places.
bool sameMembers(const std::vector<FieldLayout>& a, const std::vector<FieldLayout>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const FieldLayout &x = a[i], &y = b[i];
    if (x.type != y.type || x.array != y.array || x.offset != y.offset || x.size != y.size) return false;
    if (x.type == mi::ParamType::Struct && !sameMembers(x.members, y.members)) return false;
  }
  return true;
}

}  // namespace

ShaderHost::ShaderHost(db::Database& db, Messages& messages, LibraryRegistry& libraries)
    : db_(db), messages_(messages), libraries_(libraries), views_(db) {}

ShaderHost::~ShaderHost() {
  if (gActive == this) gActive = nullptr;
}

ShaderHost* ShaderHost::active() { return gActive; }
void ShaderHost::setActive(ShaderHost* host) { gActive = host; }
ShaderInstance* ShaderHost::current() { return tCallStack.empty() ? nullptr : tCallStack.back(); }

ShaderFunction* ShaderHost::function(const std::string& name, const SourceLocation& at) {
  const mi::Declaration* decl = db_.declaration(name);
  auto it = functions_.find(name);
  if (it != functions_.end() && it->second->declaration == decl) return it->second.get();
  if (!decl) {
    messages_.error(Module::Plugins, at, "shader \"" + name + "\" is not declared");
    return nullptr;
  }
  auto f = std::make_unique<ShaderFunction>();
  f->name = name;
  f->declaration = decl;
  f->initName = name + "_init";
  f->exitName = name + "_exit";
  f->versionName = name + "_version";
  try {
    f->params = layoutParameters(decl->params);
    f->result = layoutResult(decl->result);
    f->colorResult = !decl->result.isStruct && decl->result.type == mi::ParamType::Color;
  } catch (const std::invalid_argument& e) {
    messages_.error(Module::Plugins, decl->location, "shader \"" + name + "\": " + e.what());
    return nullptr;
  }
  if (decl->kind == mi::Declaration::Kind::Phenomenon) {
    f->usable = true;
  } else if (!resolveEntryPoints(*f, at)) {
    f->usable = false;
  }
  if (!f->usable) return nullptr;  // not cached: a later `link` may provide it
  ShaderFunction* raw = f.get();
  if (it != functions_.end()) retired_.push_back(std::move(it->second));  // bound instances still use it
  functions_[name] = std::move(f);
  return raw;
}

bool ShaderHost::resolveEntryPoints(ShaderFunction& f, const SourceLocation& at) {
  SymbolLocation where = libraries_.locate(f.name);
  if (where.library) f.library = where.library->path;
  if (where.library && where.library->sandboxed) {
    // Its code stays out of this process; the worker that loads it does the version handshake.
    f.sandboxed = true;
    f.quarantined = quarantined_.count(f.name) > 0;
    f.usable = true;
    return true;
  }
  f.main = where.address;
  if (!f.main) {
    messages_.error(Module::Plugins, at,
                    "shader \"" + f.name + "\" is declared, but none of the " + std::to_string(libraries_.size()) +
                        " linked libraries exports a function of that name");
    return false;
  }
  for (const std::string* entry : {&f.name, &f.initName, &f.exitName, &f.versionName})
    CrashBreadcrumb::announce(entry->c_str(), f.name.c_str(), f.library.c_str());
  // The version handshake comes before anything else runs.
  void* version = libraries_.find(f.versionName);
  int declared = f.declaration->version();
  if (!version) {
    messages_.warning(Module::Plugins, at,
                      "shader \"" + f.name + "\" in " + f.library + " has no " + f.versionName +
                          " function; assuming it matches declaration version " + std::to_string(declared));
  } else {
    ffi_arg rc = 0;
    {
      CrashBreadcrumb crumb(f.versionName.c_str(), f.library.c_str());
      ffi_call(&cifs().version, FFI_FN(version), &rc, nullptr);
    }
    int actual = static_cast<int>(static_cast<int32_t>(rc));
    if (actual != declared) {
      messages_.error(Module::Plugins, at,
                      "shader \"" + f.name + "\": " + f.library + " reports version " + std::to_string(actual) +
                          ", but the declaration says version " + std::to_string(declared) + "; the shader is not used");
      return false;
    }
  }
  f.init = libraries_.find(f.initName);
  f.exit = libraries_.find(f.exitName);
  f.quarantined = quarantined_.count(f.name) > 0;
  f.usable = true;
  return true;
}

bool ShaderHost::reachesSandboxed(const BoundList& list) const {
  std::vector<const ShaderInstance*> todo(list.begin(), list.end());
  std::set<const ShaderInstance*> seen;
  while (!todo.empty()) {
    const ShaderInstance* inst = todo.back();
    todo.pop_back();
    if (!inst || !seen.insert(inst).second) continue;
    if (inst->function && inst->function->sandboxed) return true;
    todo.insert(todo.end(), inst->root.begin(), inst->root.end());
    for (const BoundConnection& c : inst->connections) todo.push_back(c.source);
  }
  return false;
}

void ShaderHost::quarantine(const std::string& name) {
  std::lock_guard<std::recursive_mutex> guard(lock_);
  quarantined_.insert(name);
  if (auto it = functions_.find(name); it != functions_.end()) it->second->quarantined = true;
}

ShaderInstance* ShaderHost::bindNamed(const std::string& name, const SourceLocation& at, ShaderInstance* phenomenon,
                                      const std::map<std::string, const mi::Element*>* local, int depth) {
  const mi::Element* element = nullptr;
  bool isLocal = false;
  if (local) {
    auto it = local->find(name);
    if (it != local->end()) {
      element = it->second;
      isLocal = true;
    }
  }
  const db::StoredElement* stored = nullptr;
  if (!isLocal) {
    stored = db_.find(name);
    auto cached = named_.find(name);
    // A named shader changed since it was bound (incremental, touch) is bound anew.
    if (cached != named_.end() && stored && cached->second.version == stored->version &&
        current(*cached->second.instance, 0))
      return cached->second.instance;
    if (!stored) {
      const SourceLocation* d = db_.deletedAt(name);
      messages_.error(Module::Plugins, at,
                      "no named shader \"" + name + "\"" + (d ? " (it was deleted at " + d->str() + ")" : std::string()));
      return nullptr;
    }
    if (stored->element.kind != mi::ElementKind::Shader) {
      messages_.error(Module::Plugins, at,
                      "\"" + name + "\" is a " + mi::elementKindName(stored->element.kind) + ", not a named shader");
      return nullptr;
    }
    element = &stored->element;
  }
  if (std::find(binding_.begin(), binding_.end(), name) != binding_.end()) {
    std::string cycle;
    bool in = false;
    for (const std::string& b : binding_) {
      if (b == name) in = true;
      if (in) cycle += "\"" + b + "\" -> ";
    }
    messages_.error(Module::Plugins, at, "shader graph cycle: " + cycle + "\"" + name + "\"");
    return nullptr;
  }
  if (element->shaders.empty()) {
    messages_.error(Module::Plugins, at, "named shader \"" + name + "\" has no shader");
    return nullptr;
  }
  if (isLocal) {
    auto memo = localNamed_.find({phenomenon, name});
    if (memo != localNamed_.end()) return memo->second;
  }
  binding_.push_back(name);
  // A global named shader is the same for every phenomenon: it sees no interface.
  ShaderInstance* inst = bindCall(element->shaders.front(), isLocal ? phenomenon : nullptr, isLocal ? local : nullptr,
                                  depth + 1);
  binding_.pop_back();
  if (!inst) return nullptr;
  inst->label = name;
  if (isLocal) {
    localNamed_[{phenomenon, name}] = inst;
  } else {
    inst->namedElement = name;
    inst->boundVersion = stored->version;
    named_[name] = NamedBinding{inst, stored->version};
  }
  return inst;
}

ShaderInstance* ShaderHost::bindCall(const mi::ShaderCall& call, ShaderInstance* phenomenon,
                                     const std::map<std::string, const mi::Element*>* local, int depth) {
  if (depth > kMaxGraphDepth) {
    messages_.error(Module::Plugins, call.location, "shader graph deeper than " + std::to_string(kMaxGraphDepth) + " levels");
    return nullptr;
  }
  if (call.kind != mi::ShaderCall::Kind::Anonymous) return bindNamed(call.name, call.location, phenomenon, local, depth);
  ShaderFunction* f = function(call.declaration, call.location);
  if (!f || !f->usable) return nullptr;
  auto inst = std::make_unique<ShaderInstance>();
  inst->label = call.declaration;
  inst->function = f;
  inst->enclosingPhenomenon = phenomenon;
  ParameterBlockBuilder builder(db_, messages_, true);
  if (!builder.build(call.declaration, f->params, call.params, inst->block)) return nullptr;
  inst->resultWords = (f->result.size + 7) / 8 + 1;
  ShaderInstance* raw = inst.get();
  instances_.push_back(std::move(inst));
  if (!bindConnections(*raw, phenomenon, local, depth)) return nullptr;
  buildFrame(*raw);
  if (f->declaration->kind == mi::Declaration::Kind::Phenomenon && !bindPhenomenon(*raw, depth)) return nullptr;
  return raw;
}

bool ShaderHost::bindConnections(ShaderInstance& inst, ShaderInstance* phenomenon,
                                 const std::map<std::string, const mi::Element*>* local, int depth) {
  bool ok = true;
  for (const BlockConnection& c : inst.block.connections) {
    BoundConnection b;
    b.offset = c.offset;
    b.size = c.field->array ? c.field->elementSize : c.field->size;
    if (c.interface) {
      if (!phenomenon) {
        messages_.error(Module::Plugins, c.location, "'= interface \"" + c.source + "\"' is allowed only inside a phenomenon");
        ok = false;
        continue;
      }
      // "s.m" binds to member m of the struct interface parameter s.
      std::string name = c.source, member;
      size_t dot = name.find('.');
      if (dot != std::string::npos) {
        member = name.substr(dot + 1);
        name = name.substr(0, dot);
      }
      const FieldLayout* f = phenomenon->function->params.find(name);
      if (!f) {
        std::vector<std::string> names;
        for (const FieldLayout& x : phenomenon->function->params.fields) names.push_back(x.name);
        messages_.error(Module::Plugins, c.location,
                        "phenomenon \"" + phenomenon->function->name + "\" has no interface parameter '" + name + "'" +
                            didYouMean(name, names));
        ok = false;
        continue;
      }
      size_t offset = f->offset;
      if (!member.empty()) {
        const FieldLayout* m = nullptr;
        if (f->type == mi::ParamType::Struct && !f->array)
          for (const FieldLayout& x : f->members)
            if (x.name == member) m = &x;
        if (!m) {
          messages_.error(Module::Plugins, c.location,
                          "interface parameter '" + name + "' has no struct member '" + member + "'");
          ok = false;
          continue;
        }
        offset += m->offset;
        f = m;
      }
      // A binding sits on a value (possibly one element of an array parameter); the interface
      // parameter it reads must be a single value of the same type and shape.
      if (f->type != c.field->type || f->array ||
          (f->type == mi::ParamType::Struct && !sameMembers(f->members, c.field->members))) {
        messages_.error(Module::Plugins, c.location,
                        std::string("interface parameter '") + c.source + "' is a " + mi::paramTypeName(f->type) +
                            ", but it is bound to a " + mi::paramTypeName(c.field->type) + " parameter");
        ok = false;
        continue;
      }
      b.interfaceOffset = offset;
      b.phenomenon = phenomenon;
      inst.connections.push_back(b);
      continue;
    }
    ShaderInstance* source = bindNamed(c.source, c.location, phenomenon, local, depth);
    if (!source) {
      ok = false;
      continue;
    }
    const BlockLayout& result = source->function->result;
    mi::ParamType resultType;
    const std::vector<FieldLayout>* resultMembers = &result.fields;
    if (!c.member.empty()) {
      const FieldLayout* m = source->function->declaration->result.isStruct ? result.find(c.member) : nullptr;
      if (!m) {
        messages_.error(Module::Plugins, c.location,
                        "shader \"" + c.source + "\" has no result member '" + c.member + "'");
        ok = false;
        continue;
      }
      b.sourceOffset = m->offset;
      resultType = m->type;
      resultMembers = &m->members;
    } else {
      resultType = result.fields.size() == 1 && !source->function->declaration->result.isStruct ? result.fields[0].type
                                                                                                 : mi::ParamType::Struct;
    }
    bool shapeDiffers = resultType == mi::ParamType::Struct && !sameMembers(*resultMembers, c.field->members);
    if (resultType != c.field->type || shapeDiffers) {
      messages_.error(Module::Plugins, c.location,
                      std::string("parameter of type ") + mi::paramTypeName(c.field->type) + " is connected to \"" +
                          c.source + (c.member.empty() ? "" : "." + c.member) + "\", which returns a " +
                          (shapeDiffers ? std::string("struct of other members") : std::string(mi::paramTypeName(resultType))));
      ok = false;
      continue;
    }
    b.source = source;
    inst.connections.push_back(b);
  }
  std::sort(inst.connections.begin(), inst.connections.end(),
            [](const BoundConnection& a, const BoundConnection& b) { return a.offset < b.offset; });
  return ok;
}

void ShaderHost::buildFrame(ShaderInstance& inst) {
  const size_t header = offsetof(miFunction, parameters);
  const size_t size = (inst.block.size + 7) & ~size_t(7);
  const size_t total = header + size + size + sizeof(miTag);
  inst.frame.assign((total + 7) / 8, 0);
  auto* fn = reinterpret_cast<miFunction*>(inst.frame.data());
  fn->type = inst.function->declaration->kind == mi::Declaration::Kind::Phenomenon ? miFUNCTION_PHEN : miFUNCTION_C;
  fn->parameter_size = static_cast<int>(inst.block.size);
  fn->result_size = static_cast<int>(inst.function->result.size);
  fn->ghost_offs = static_cast<int>(size);
  fn->has_connections = inst.connections.empty() ? miFALSE : miTRUE;
  inst.header = fn;
  inst.params = reinterpret_cast<uint8_t*>(fn->parameters);
  std::memcpy(inst.params, inst.block.data(), inst.block.size);
  // Ghosts: miNULLTAG for defaults, miPARAMTAG for values written in the scene, and a
  // non-null mark for connected parameters so that mi_eval calls mi_phen_eval for them.
  auto* ghosts = reinterpret_cast<miTag*>(inst.params + size);
  for (const auto& [offset, bytes] : inst.block.given)
    for (size_t w = offset / 4; w < (offset + bytes + 3) / 4 && w < size / 4; ++w) ghosts[w] = miPARAMTAG;
  for (const BoundConnection& c : inst.connections) {
    const db::StoredElement* named = c.source ? db_.find(c.source->label) : nullptr;
    ghosts[c.offset / 4] = named ? named->tag : miTag(0xfffffff0u);
  }
}

bool ShaderHost::current(const ShaderInstance& inst, int depth) const {
  if (depth > 64) return true;  // bounded like binding; deeper graphs were rejected then
  if (!inst.namedElement.empty()) {
    const db::StoredElement* e = db_.find(inst.namedElement);
    if (!e || e->version != inst.boundVersion) return false;
  }
  for (const BoundConnection& c : inst.connections)
    if (c.source && !current(*c.source, depth + 1)) return false;
  for (const ShaderInstance* r : inst.root)
    if (!current(*r, depth + 1)) return false;
  return true;
}

ShaderInstance* ShaderHost::bindNamedShader(const std::string& name) {
  std::lock_guard<std::recursive_mutex> guard(lock_);
  return bindNamed(name, SourceLocation{}, nullptr, nullptr, 0);
}

bool ShaderHost::bindPhenomenon(ShaderInstance& inst, int depth) {
  const mi::Declaration& d = *inst.function->declaration;
  inst.isPhenomenon = true;
  auto local = std::make_unique<std::map<std::string, const mi::Element*>>();
  for (const mi::Element& e : d.body) (*local)[e.name] = &e;
  const mi::ShaderList* root = nullptr;
  for (const mi::Statement& s : d.phenomenonItems) {
    if (s.keyword == "root") root = &s.shaders;
    if (s.keyword == "root material" && !s.args.empty()) {
      auto it = local->find(s.args[0].text);
      if (it == local->end() || it->second->kind != mi::ElementKind::Material) {
        messages_.error(Module::Plugins, s.location, "phenomenon \"" + d.name + "\": root material \"" + s.args[0].text + "\" is not defined in its body");
        return false;
      }
      root = &it->second->shaders;
    }
  }
  if (!root) {
    messages_.error(Module::Plugins, d.location, "phenomenon \"" + d.name + "\" has no root");
    return false;
  }
  bool ok = true;
  for (const mi::ShaderCall& c : *root) {
    ShaderInstance* r = bindCall(c, &inst, local.get(), depth + 1);
    if (!r) ok = false;
    else inst.root.push_back(r);
  }
  localScopes_.push_back(std::move(local));
  // The root writes the phenomenon's result: the cache must hold what the root writes.
  size_t need = inst.function->result.size;
  for (const ShaderInstance* r : inst.root) need = std::max(need, r->function->result.size);
  inst.resultWords = (need + 7) / 8 + 1;
  return ok;
}

bool ShaderHost::bind(const mi::ShaderList& list, BoundList& out) {
  bool ok = true;
  for (const mi::ShaderCall& c : list) {
    ShaderInstance* inst = bindCall(c, nullptr, nullptr, 0);
    if (inst)
      out.push_back(inst);
    else
      ok = false;
  }
  return ok;
}

bool ShaderHost::bindShared(const mi::ShaderList& list, BoundList& out) {
  std::lock_guard<std::recursive_mutex> guard(lock_);
  return bind(list, out);
}

void ShaderHost::ensureInit(ShaderInstance& inst, void* state) {
  ShaderFunction& f = *inst.function;
  // The common case, without the lock: both flags are set only after their init returned.
  if (f.initRan.load(std::memory_order_acquire) &&
      (!f.wantsInstanceInit || inst.instanceInitRan.load(std::memory_order_acquire)))
    return;
  std::lock_guard<std::recursive_mutex> guard(lock_);
  // Inits run as the shader itself: its frame in state->shader, its instance current
  // (for mi_eval and miQ_FUNC_USERPTR). `initStarted` stops an init that reaches its own
  // shader again (through mi_eval) from running twice on this thread.
  if (!f.initRan && !f.initStarted) {
    f.initStarted = true;
    int wants = 0;
    if (f.init) {
      StackFrame frame(&inst);
      CurrentShader shader(state, inst);
      CrashBreadcrumb crumb(f.initName.c_str(), f.library.c_str());
      void* nullParams = nullptr;
      int* wantsPtr = &wants;
      void* args[3] = {&state, &nullParams, &wantsPtr};
      ffi_call(&cifs().init, FFI_FN(f.init), nullptr, args);
    }
    f.wantsInstanceInit = wants != 0;
    inits_.push_back(InitRecord{&f, nullptr});
    f.initRan.store(true, std::memory_order_release);
  }
  if (f.wantsInstanceInit && !inst.instanceInitRan && !inst.instanceInitStarted) {
    inst.instanceInitStarted = true;
    int ignored = 0;
    void* params = inst.params;
    int* ignoredPtr = &ignored;
    void* args[3] = {&state, &params, &ignoredPtr};
    StackFrame frame(&inst);
    CurrentShader shader(state, inst);
    CrashBreadcrumb crumb(f.initName.c_str(), f.library.c_str());
    ffi_call(&cifs().init, FFI_FN(f.init), nullptr, args);
    inits_.push_back(InitRecord{&f, &inst});
    inst.instanceInitRan.store(true, std::memory_order_release);
  }
}

int ShaderHost::invoke(ShaderInstance& inst, void* result, void* state, bool viaFfi) {
  if (!inst.isPhenomenon && (inst.function->quarantined.load(std::memory_order_relaxed) || !inst.function->main))
    return runInstead(inst, result);
  // `call` statements do not run init (the Commands page says so); everything else does.
  if (!viaFfi && !inst.isPhenomenon) ensureInit(inst, state);
  StackFrame frame(&inst);
  CurrentShader shader(state, inst);
  if (inst.isPhenomenon) {
    int rc = 0;
    for (ShaderInstance* r : inst.root) rc = invoke(*r, result, state, viaFfi);
    return rc;
  }
  ShaderFunction& f = *inst.function;
  CrashBreadcrumb crumb(f.name.c_str(), f.library.c_str());
  if (viaFfi) {
    void* params = inst.params;
    void* args[3] = {&result, &state, &params};
    ffi_arg value = 0;
    ffi_call(&cifs().shader, FFI_FN(f.main), &value, args);
    return static_cast<int32_t>(value);
  }
  int rc = reinterpret_cast<ShaderEntry>(f.main)(result, state, inst.params);
  if (f.colorResult && result) {
    // Noted here, where the shader is known; the renderer replaces such samples.
    const float* c = static_cast<const float*>(result);
    if (!(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]) && std::isfinite(c[3])))
      f.nonFiniteResults.fetch_add(1, std::memory_order_relaxed);
  }
  return rc;
}

std::vector<ShaderHost::NonFinite> ShaderHost::takeNonFiniteResults() {
  std::lock_guard<std::recursive_mutex> guard(lock_);
  std::vector<NonFinite> found;
  auto take = [&](ShaderFunction& f) {
    if (uint64_t n = f.nonFiniteResults.exchange(0)) found.push_back(NonFinite{f.name, f.library, n});
  };
  for (auto& [name, f] : functions_) take(*f);
  for (auto& f : retired_) take(*f);
  return found;
}

int ShaderHost::runInstead(ShaderInstance& inst, void* result) {
  const ShaderFunction& f = *inst.function;
  if (f.quarantined.load(std::memory_order_relaxed)) {
    errorShaderRuns_.fetch_add(1, std::memory_order_relaxed);
    if (result && f.colorResult) std::memcpy(result, kQuarantineColor, sizeof kQuarantineColor);
    else if (result) std::memset(result, 0, f.result.size);  // a struct or scalar result: nothing
    return 1;
  }
  // A shader of a sandboxed library reached in this process: the renderer runs such scenes in
  // workers, so only a shader called by name from trusted code at run time gets here.
  std::lock_guard<std::recursive_mutex> guard(lock_);
  if (refusedSandboxed_.insert(f.name).second)
    messages_.error(Module::Plugins, SourceLocation{},
                    "shader \"" + f.name + "\" is in the sandboxed library " + f.library +
                        " and cannot run in the renderer process; it gives no result here");
  return 0;
}

bool ShaderHost::call(ShaderInstance& inst, void* result, void* state, void* arg) {
  if (!arg || inst.isPhenomenon || inst.function->quarantined || !inst.function->main)
    return invoke(inst, result, state, false) != 0;
  ensureInit(inst, state);
  StackFrame frame(&inst);
  CurrentShader shader(state, inst);
  CrashBreadcrumb crumb(inst.function->name.c_str(), inst.function->library.c_str());
  using ShaderEntryX = int (*)(void*, void*, void*, void*);
  return reinterpret_cast<ShaderEntryX>(inst.function->main)(result, state, inst.params, arg) != 0;
}

bool ShaderHost::run(const BoundList& list, void* result, void* state) { return runValue(list, result, state) != 0; }

int ShaderHost::runValue(const BoundList& list, void* result, void* state) {
  ShadingPoint point;
  int rc = 0;
  for (ShaderInstance* inst : list) rc = invoke(*inst, result, state, false);
  return rc;
}

bool ShaderHost::runForCall(const BoundList& list, void* result, void* state) {
  ShadingPoint point;
  int rc = 0;
  for (ShaderInstance* inst : list) rc = invoke(*inst, result, state, true);
  return rc != 0;
}

const uint8_t* ShaderHost::evaluateConnection(const BoundConnection& c, void* state) {
  if (c.phenomenon) {
    // The interface parameter may itself be connected, in the phenomenon's own context.
    ShaderInstance& p = *c.phenomenon;
    const uint8_t* at = p.params + c.interfaceOffset;
    for (const BoundConnection& pc : p.connections)
      if (pc.offset == c.interfaceOffset) {
        StackFrame frame(&p);
        return evaluateConnection(pc, state);
      }
    return at;
  }
  ShaderInstance& s = *c.source;
  CachedResult& cached = tResults[&s];
  if (cached.epoch != tEpoch || cached.words.size() < s.resultWords) {
    cached.words.assign(s.resultWords, 0);
    invoke(s, cached.words.data(), state, false);
    cached.epoch = tEpoch;
  }
  return reinterpret_cast<const uint8_t*>(cached.words.data()) + c.sourceOffset;
}

void* ShaderHost::evaluate(void* state, void* param) {
  ShaderInstance* inst = current();
  if (!inst || inst->connections.empty()) return param;
  uint8_t* base = inst->params;
  uint8_t* p = static_cast<uint8_t*>(param);
  if (p < base || p >= base + inst->block.size) return param;
  size_t offset = static_cast<size_t>(p - base);
  auto it = std::lower_bound(inst->connections.begin(), inst->connections.end(), offset,
                             [](const BoundConnection& c, size_t o) { return c.offset < o; });
  if (it == inst->connections.end() || it->offset != offset) return param;
  return const_cast<uint8_t*>(evaluateConnection(*it, state));
}

void ShaderHost::exitAll(void* state) {
  // An exit may use shaders whose init has not run yet; those inits are exited too.
  while (!inits_.empty()) {
    std::vector<InitRecord> due;
    due.swap(inits_);
    for (auto it = due.rbegin(); it != due.rend(); ++it) {
      ShaderFunction& f = *it->function;
      if (!f.exit) continue;
      void* params = it->instance ? it->instance->params : nullptr;
      void* args[2] = {&state, &params};
      StackFrame frame(it->instance);
      auto* s = static_cast<miState*>(state);
      const miFunction* previous = s ? s->shader : nullptr;
      if (s && it->instance) s->shader = static_cast<const miFunction*>(it->instance->header);
      CrashBreadcrumb crumb(f.exitName.c_str(), f.library.c_str());
      ffi_call(&cifs().exit, FFI_FN(f.exit), nullptr, args);
      if (s) s->shader = previous;
    }
  }
}

}  // namespace sandray::plugins
