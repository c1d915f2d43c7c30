// The translator API subset geometry shaders use (geoshader.h): objects of polygon groups,
// instances, instance groups, name lookups and mi_geoshader_add_result, forwarded to the
// GeometryEdit of the geometry shader running on this thread. Outside one each call fails
// and says so once. Name arguments are taken over (released with mi_mem_release), as the
// header's contract says.
#include <new>
#include <string>

#include "first_time.h"
#include "geoshader.h"
#include "plugins/geometry_edit.h"
#include "plugins/shader_host.h"

namespace {

using sandray::plugins::GeometryEdit;

GeometryEdit* edit(const char* function) {
  GeometryEdit* e = GeometryEdit::active();
  if (!e && sandray::api::firstTime(function))
    mi_warning("%s works only inside a geometry shader while the scene is prepared for a render; the call fails",
               function);
  return e && !e->ranOutOfMemory() ? e : nullptr;
}

// The name a call was given, released as the contract says.
std::string takeName(char* name) {
  std::string s = name ? name : "";
  if (name) mi_mem_release(name);
  return s;
}

const char* orNull(const std::string& s) { return s.empty() ? nullptr : s.c_str(); }

miBoolean ok(bool b) { return b ? miTRUE : miFALSE; }

// Runs an API call's body. Memory running out in it does not unwind into the shader's (C)
// code: the running edit drops what it made (GeometryEdit::outOfMemory), the later calls of
// the shader fail quietly, and this one returns `failed`.
template <class R, class Body>
R guarded(R failed, Body body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    if (GeometryEdit* e = GeometryEdit::active()) e->outOfMemory();
    return failed;
  }
}

}  // namespace

extern "C" {

miObject* mi_api_object_begin(char* name) {
  return guarded<miObject*>(nullptr, [&]() -> miObject* {
    std::string n = takeName(name);
    GeometryEdit* e = edit("mi_api_object_begin");
    return e ? e->objectBegin(orNull(n)) : nullptr;
  });
}

miTag mi_api_object_end(void) {
  return guarded<miTag>(miNULLTAG, [&]() -> miTag {
    GeometryEdit* e = edit("mi_api_object_end");
    return e ? e->objectEnd() : miNULLTAG;
  });
}

miBoolean mi_api_object_group_begin(double merge) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_object_group_begin");
    return ok(e && e->groupBegin(merge));
  });
}

miBoolean mi_api_object_group_end(void) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_object_group_end");
    return ok(e && e->groupEnd());
  });
}

// Polygon objects have no bases; free-form surfaces, which would, are not built.
miBoolean mi_api_basis_list_clear(void) { return ok(edit("mi_api_basis_list_clear") != nullptr); }

miBoolean mi_api_vector_xyz_add(miVector* v) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_vector_xyz_add");
    return ok(e && v && e->addVector(*v));
  });
}

miBoolean mi_api_vertex_add(int v) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_vertex_add");
    return ok(e && e->vertex(v));
  });
}

miBoolean mi_api_vertex_normal_add(int n) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_vertex_normal_add");
    return ok(e && e->vertexNormal(n));
  });
}

miBoolean mi_api_vertex_deriv_add(int du, int dv) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_vertex_deriv_add");
    return ok(e && e->vertexDerivs(du, dv));
  });
}

miBoolean mi_api_vertex_tex_add(int t, int bump_u, int bump_v) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_vertex_tex_add");
    return ok(e && e->vertexTexture(t, bump_u, bump_v));
  });
}

miBoolean mi_api_poly_begin(int convex, char* material) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    std::string m = takeName(material);
    GeometryEdit* e = edit("mi_api_poly_begin");
    return ok(e && e->polygonBegin(convex != 0, m));
  });
}

miBoolean mi_api_poly_begin_tag(int convex, miTag material) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_poly_begin_tag");
    if (!e) return miFALSE;
    std::string name;
    if (material) {
      const sandray::db::StoredElement* m = e->database().get(material);
      if (!m || m->element.kind != sandray::mi::ElementKind::Material) {
        e->fail("mi_api_poly_begin_tag: tag " + std::to_string(material) + " is not a material");
        return miFALSE;
      }
      name = m->element.name;
    }
    return ok(e->polygonBegin(convex != 0, name));
  });
}

miBoolean mi_api_poly_index_add(int vertex) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_poly_index_add");
    return ok(e && e->polygonIndex(vertex));
  });
}

miBoolean mi_api_poly_hole_add(void) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_poly_hole_add");
    return ok(e && e->polygonHole());
  });
}

miBoolean mi_api_poly_end(void) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_poly_end");
    return ok(e && e->polygonEnd());
  });
}

miInstance* mi_api_instance_begin(char* name) {
  return guarded<miInstance*>(nullptr, [&]() -> miInstance* {
    std::string n = takeName(name);
    GeometryEdit* e = edit("mi_api_instance_begin");
    return e ? e->instanceBegin(orNull(n)) : nullptr;
  });
}

miTag mi_api_instance_end(char* item, miTag item_tag, miTag) {
  return guarded<miTag>(miNULLTAG, [&]() -> miTag {
    std::string n = takeName(item);
    GeometryEdit* e = edit("mi_api_instance_end");
    return e ? e->instanceEnd(orNull(n), item_tag) : miNULLTAG;
  });
}

miGroup* mi_api_instgroup_begin(char* name) {
  return guarded<miGroup*>(nullptr, [&]() -> miGroup* {
    std::string n = takeName(name);
    GeometryEdit* e = edit("mi_api_instgroup_begin");
    return e ? e->instgroupBegin(orNull(n)) : nullptr;
  });
}

miBoolean mi_api_instgroup_additem(char* name) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    std::string n = takeName(name);
    GeometryEdit* e = edit("mi_api_instgroup_additem");
    return ok(e && e->instgroupAdd(n.c_str()));
  });
}

miBoolean mi_api_instgroup_clear(void) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_api_instgroup_clear");
    return ok(e && e->instgroupClear());
  });
}

miTag mi_api_instgroup_end(void) {
  return guarded<miTag>(miNULLTAG, [&]() -> miTag {
    GeometryEdit* e = edit("mi_api_instgroup_end");
    return e ? e->instgroupEnd() : miNULLTAG;
  });
}

miBoolean mi_geoshader_add_result(miTag* result, const miTag item) {
  return guarded<miBoolean>(miFALSE, [&]() -> miBoolean {
    GeometryEdit* e = edit("mi_geoshader_add_result");
    return ok(e && e->addResult(result, item));
  });
}

// The tag of an element by its name: the geometry shader's own names first, then the scene's.
miTag mi_api_name_lookup(char* name) {
  return guarded<miTag>(miNULLTAG, [&]() -> miTag {
    std::string n = takeName(name);
    sandray::plugins::ShaderHost* host = sandray::plugins::ShaderHost::active();
    if (!host || n.empty()) return miNULLTAG;
    if (GeometryEdit* e = GeometryEdit::active())
      if (const sandray::db::StoredElement* own = e->database().find(e->scoped(n))) return own->tag;
    const sandray::db::StoredElement* found = host->database().find(n);
    return found ? found->tag : miNULLTAG;
  });
}

// The element's name; the string stays the renderer's.
char* mi_api_tag_lookup(miTag tag) {
  sandray::plugins::ShaderHost* host = sandray::plugins::ShaderHost::active();
  const sandray::db::StoredElement* e = host ? host->database().get(tag) : nullptr;
  return e ? const_cast<char*>(e->element.name.c_str()) : nullptr;
}

// Materials (and other elements) are shared, not copied, between the instances a geometry
// shader makes: the clone is the element itself.
miTag mi_phen_clone(miState*, miTag tag) { return tag; }

}  // extern "C"
