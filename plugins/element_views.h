// mental ray's C structs (miCamera, miOptions, miInstance, miLight) for database
// elements, built on first access and kept until the element changes. They are
// what state->camera and state->options point at, and what mi_db_access returns.
// Thread-safe; a thread that asks again for a view it had, of an unchanged element, takes no lock.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "db/database.h"

namespace sandray::plugins {

class ElementViews {
 public:
  explicit ElementViews(const db::Database& db);
  // The C view of `tag` (a string's characters for string tags), or nullptr when the
  // element has no C view in sandray yet. Valid until the element changes.
  void* access(db::Tag tag, int* sceneType);
  void* camera(db::Tag cameraInstanceOrCamera);  // miCamera*
  void* options(db::Tag optionsTag);             // miOptions*
  void* light(db::Tag lightInstanceOrLight);     // miLight*

 private:
  void* itemView(db::Tag tag, int type);
  struct View {
    uint64_t version;
    std::vector<uint64_t> bytes;
    int type;
  };
  const db::Database& db_;
  const uint64_t id_;          // unique among all ElementViews ever made: keys the threads' caches
  std::recursive_mutex lock_;  // shaders read views from render threads
  std::map<db::Tag, View> views_;
};

}  // namespace sandray::plugins
