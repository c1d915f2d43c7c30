// Shader graphs and the scene as shaders see it: mi_phen_eval, mi_call_shader,
// mi_query, mi_db_access.
#include <cstdarg>
#include <cstring>
#include <exception>

#include "cmd/version.h"
#include "placement.h"
#include "plugins/shader_host.h"
#include "shader.h"

using sandray::plugins::ShaderHost;
using sandray::plugins::ShaderInstance;

namespace {

// No C++ exception may unwind through shader code: entry points report and fail instead.
template <typename F, typename R>
R guarded(const char* function, R failure, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    mi_error("%s failed: %s", function, e.what());
  } catch (...) {
    mi_error("%s failed", function);
  }
  return failure;
}

}  // namespace

extern "C" {

void* mi_phen_eval(miState* state, void* param) {
  return guarded("mi_eval", param, [&]() -> void* {
    ShaderHost* host = ShaderHost::active();
    return host ? host->evaluate(state, param) : param;
  });
}

// mental ray's mi_call re-evaluates even when cached; sandray evaluates once per point.
void* mi_phen_call(miState* state, void* param) { return mi_phen_eval(state, param); }

miBoolean mi_call_shader_x(miColor* result, miShader_type type, miState* state, miTag shader, void* arg) {
  (void)type;
  return guarded("mi_call_shader", miBoolean(miFALSE), [&]() -> miBoolean {
    ShaderHost* host = ShaderHost::active();
    if (!host) return miFALSE;
    const sandray::db::StoredElement* e = host->database().get(shader);
    if (!e || e->element.kind != sandray::mi::ElementKind::Shader) {
      mi_error("mi_call_shader: tag %u is not a named shader", shader);
      return miFALSE;
    }
    ShaderInstance* inst = host->bindNamedShader(e->element.name);
    if (!inst) return miFALSE;
    return host->call(*inst, result, state, arg) ? miTRUE : miFALSE;
  });
}

miBoolean mi_call_shader(miColor* result, miShader_type type, miState* state, miTag shader) {
  return mi_call_shader_x(result, type, state, shader, nullptr);
}

void* mi_db_access_type(int* type, miTag tag) {
  return guarded("mi_db_access", static_cast<void*>(nullptr), [&]() -> void* {
    ShaderHost* host = ShaderHost::active();
    if (!host || tag == miNULLTAG) return nullptr;
    return host->views().access(tag, type);
  });
}

void* mi_db_access(miTag tag) { return mi_db_access_type(nullptr, tag); }
void mi_db_unpin(miTag) {}  // views live as long as their element; nothing is paged out

int mi_db_type(miTag tag) {
  int type = miSCENE_NONE;
  mi_db_access_type(&type, tag);
  return type;
}

miUint mi_db_size(miTag tag) {
  ShaderHost* host = ShaderHost::active();
  if (!host) return 0;
  if (const std::string* s = host->database().stringOf(tag)) return static_cast<miUint>(s->size() + 1);
  int type = miSCENE_NONE;
  if (!mi_db_access_type(&type, tag)) return 0;
  switch (type) {
    case miSCENE_CAMERA: return sizeof(miCamera);
    case miSCENE_OPTIONS: return sizeof(miOptions);
    case miSCENE_INSTANCE: return sizeof(miInstance);
    default: return 0;
  }
}

miBoolean mi_db_isjob(miTag) { return miFALSE; }

int mi_par_aborted(void) { return 0; }
void mi_abort(void) { mi_warning("mi_abort: the render cannot be aborted from a shader yet; ignored"); }

miBoolean mi_query(miQ_type q, miState* state, miUint tag, void* result, ...) {
  ShaderHost* host = ShaderHost::active();
  ShaderInstance* current = ShaderHost::current();
  if (!result) return miFALSE;
  switch (q) {
    case miQ_VERSION: {
      static const std::string version = std::string("sandray ") + sandray::kSandrayVersion + " (mental ray " +
                                         sandray::kMentalRayVersion + " scene language)";
      *static_cast<const char**>(result) = version.c_str();
      return miTRUE;
    }
    case miQ_DATE:
      *static_cast<const char**>(result) = __DATE__;
      return miTRUE;
    case miQ_FUNC_USERPTR:
      if (!current) return miFALSE;
      *static_cast<void***>(result) = &current->userPointer;
      return miTRUE;
    case miQ_FUNC_PARAM_SIZE:
      if (!current) return miFALSE;
      *static_cast<int*>(result) = static_cast<int>(current->block.size);
      return miTRUE;
    case miQ_FUNC_RESULT_SIZE:
      if (!current) return miFALSE;
      *static_cast<int*>(result) = static_cast<int>(current->function->result.size);
      return miTRUE;
    case miQ_DECL_VERSION:
      if (!current) return miFALSE;
      *static_cast<int*>(result) = current->function->declaration->version();
      return miTRUE;
    case miQ_DECL_NAME:
      if (!current) return miFALSE;
      *static_cast<const char**>(result) = current->function->name.c_str();
      return miTRUE;
    case miQ_FUNC_TAG: {
      if (!current || !host) return miFALSE;
      const sandray::db::StoredElement* named = host->database().find(current->label);
      *static_cast<miTag*>(result) = named && named->element.kind == sandray::mi::ElementKind::Shader ? named->tag : miNULLTAG;
      return miTRUE;
    }
    case miQ_NUM_TEXTURES:
    case miQ_NUM_BUMPS: {
      // The hit's texture spaces (and bump bases); unknown outside a render or without a hit.
      sandray::plugins::RenderServices* services = host ? host->renderServices() : nullptr;
      int spaces = 0, bumps = 0;
      if (!services || !services->textureSpaces(state, &spaces, &bumps)) return miFALSE;
      *static_cast<int*>(result) = q == miQ_NUM_TEXTURES ? spaces : bumps;
      return miTRUE;
    }
    case miQ_NUM_GLOBAL_LIGHTS:
      *static_cast<int*>(result) = mi_global_lights_info(nullptr);  // 0 outside a render
      return miTRUE;
    case miQ_GLOBAL_LIGHTS:
      mi_global_lights_info(static_cast<miTag**>(result));
      return miTRUE;
    case miQ_LIGHT_TYPE:
    case miQ_LIGHT_AREA:
    case miQ_LIGHT_EXPONENT:
    case miQ_LIGHT_ENERGY:
    case miQ_LIGHT_ORIGIN:
    case miQ_LIGHT_DIRECTION:
    case miQ_LIGHT_SPREAD:
    case miQ_LIGHT_USE_SHADOWMAP: {
      // `tag` is the light element (a light instance is accepted too); light space.
      const auto* l = host ? static_cast<const miLight*>(host->views().light(tag)) : nullptr;
      if (!l) return miFALSE;
      switch (q) {
        case miQ_LIGHT_TYPE: *static_cast<int*>(result) = l->type; break;
        case miQ_LIGHT_AREA: *static_cast<int*>(result) = l->area; break;
        case miQ_LIGHT_EXPONENT: *static_cast<miScalar*>(result) = l->exponent; break;
        case miQ_LIGHT_ENERGY: *static_cast<miColor*>(result) = l->energy; break;
        case miQ_LIGHT_ORIGIN: *static_cast<miVector*>(result) = l->origin; break;
        case miQ_LIGHT_DIRECTION: *static_cast<miVector*>(result) = l->direction; break;
        case miQ_LIGHT_SPREAD: *static_cast<miScalar*>(result) = l->spread; break;
        default: *static_cast<miBoolean*>(result) = l->use_shadow_maps; break;
      }
      return miTRUE;
    }
    case miQ_TRANS_INTERNAL_TO_WORLD:
    case miQ_TRANS_WORLD_TO_INTERNAL:
      *static_cast<const miScalar**>(result) = sandray::api::identityMatrix();
      return miTRUE;
    case miQ_TRANS_INTERNAL_TO_CAMERA:
    case miQ_TRANS_WORLD_TO_CAMERA:
    case miQ_TRANS_CAMERA_TO_INTERNAL:
    case miQ_TRANS_CAMERA_TO_WORLD:
    case miQ_TRANS_INTERNAL_TO_OBJECT:
    case miQ_TRANS_WORLD_TO_OBJECT:
    case miQ_TRANS_OBJECT_TO_INTERNAL:
    case miQ_TRANS_OBJECT_TO_WORLD: {
      bool camera = q == miQ_TRANS_INTERNAL_TO_CAMERA || q == miQ_TRANS_WORLD_TO_CAMERA ||
                    q == miQ_TRANS_CAMERA_TO_INTERNAL || q == miQ_TRANS_CAMERA_TO_WORLD;
      bool toLocal = q == miQ_TRANS_INTERNAL_TO_CAMERA || q == miQ_TRANS_WORLD_TO_CAMERA ||
                     q == miQ_TRANS_INTERNAL_TO_OBJECT || q == miQ_TRANS_WORLD_TO_OBJECT;
      const miTransform* tf =
          sandray::api::placement(state, camera ? sandray::api::Space::Camera : sandray::api::Space::Object);
      // Without an instance the space is world space: the identity.
      *static_cast<const miScalar**>(result) =
          !tf ? sandray::api::identityMatrix() : toLocal ? tf->global_to_local : tf->local_to_global;
      return miTRUE;
    }
    case miQ_INST_GLOBAL_TO_LOCAL:
    case miQ_INST_LOCAL_TO_GLOBAL:
    case miQ_INST_ITEM: {
      int type = 0;
      auto* inst = static_cast<miInstance*>(mi_db_access_type(&type, tag));
      if (!inst || type != miSCENE_INSTANCE) return miFALSE;
      if (q == miQ_INST_ITEM)
        *static_cast<miTag*>(result) = inst->item;
      else
        *static_cast<miScalar**>(result) = q == miQ_INST_GLOBAL_TO_LOCAL ? inst->tf.global_to_local : inst->tf.local_to_global;
      return miTRUE;
    }
    default:
      return miFALSE;
  }
}

}  // extern "C"
