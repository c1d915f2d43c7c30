// The scene construction a geometry shader does through geoshader.h's mi_api_* calls: objects
// of polygon groups, instances and instance groups, defined in the database as if they had
// been read from a .mi file, under a namespace of the instance whose shader made them, and the
// results the shader hands back (mi_geoshader_add_result).
//
// One edit is active on a thread while one geometry shader runs (GeometryEdit::Scope); the
// mi_api_* functions act on it and fail, saying why, outside one or out of bracket order.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/messages.h"
#include "db/database.h"
#include "geoshader.h"

namespace sandray::plugins {

class GeometryEdit {
 public:
  // `scope` prefixes every name the shader defines ("inst::geometry::"); `at` is where the
  // instance whose shader runs was defined, for messages.
  GeometryEdit(db::Database& db, Messages& messages, std::string scope, SourceLocation at);
  ~GeometryEdit();

  // Makes `edit` the thread's active edit for its lifetime.
  class Scope {
   public:
    explicit Scope(GeometryEdit& edit);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    GeometryEdit* previous_;
  };
  static GeometryEdit* active();

  // mi_api_object_begin .. mi_api_object_end. Names may be null (a generated one).
  miObject* objectBegin(const char* name);
  bool groupBegin(double merge);
  bool addVector(const miVector& v);
  bool vertex(int position);
  bool vertexNormal(int vector);
  bool vertexDerivs(int du, int dv);
  bool vertexTexture(int space, int bumpU, int bumpV);
  bool polygonBegin(bool convex, const std::string& material);
  bool polygonIndex(int vertex);
  bool polygonHole();
  bool polygonEnd();
  bool groupEnd();
  db::Tag objectEnd();

  // mi_api_instance_begin .. mi_api_instance_end: the fields of the miInstance handed out
  // (tf.global_to_local, material, off) become the instance's statements.
  miInstance* instanceBegin(const char* name);
  db::Tag instanceEnd(const char* item, db::Tag itemTag);

  // mi_api_instgroup_begin, _additem, _clear, _end.
  miGroup* instgroupBegin(const char* name);
  bool instgroupAdd(const char* member);
  bool instgroupClear();
  db::Tag instgroupEnd();

  // mi_geoshader_add_result: `item` (an object, instance or instance group) joins the results.
  bool addResult(miTag* result, db::Tag item);

  // After the shader: its results as one instance group (objects wrapped in instances of
  // their own), null when it made none; every name it defined.
  db::Tag finish(const std::string& groupName);
  const std::vector<std::string>& definedNames() const { return defined_; }

  db::Database& database() { return db_; }
  // `name` in this edit's namespace.
  std::string scoped(const std::string& name) const { return scope_ + name; }
  // Reports a misuse of the API by the running shader.
  void fail(const std::string& what);
  // Memory ran out in an API call: the element being built is freed, the shader's results are
  // dropped, and it is reported once; the shader's later calls should fail (ranOutOfMemory).
  void outOfMemory();
  bool ranOutOfMemory() const { return outOfMemory_; }

 private:
  enum class Kind { Object, Instance, Instgroup };
  struct Building;  // the element under construction
  std::string nameFor(const char* name, const char* kind);
  db::Tag define(mi::Element&& e);
  // Begins an element of this kind for `call`; false after reporting one already open.
  bool start(Kind what, mi::ElementKind kind, const char* call);
  // Whether the element open is of this kind; false after reporting `failure`.
  bool building(Kind what, const char* failure);
  bool inGroup(const char* call);
  bool vertexVector(const char* call, int index);
  void closeVertex();

  db::Database& db_;
  Messages& messages_;
  std::string scope_;
  SourceLocation at_;
  std::unique_ptr<Building> building_;
  std::vector<db::Tag> results_;
  std::vector<std::string> defined_;
  int anonymous_ = 0;
  bool outOfMemory_ = false;
};

}  // namespace sandray::plugins
