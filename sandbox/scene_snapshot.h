// The scene database as a sandbox worker receives it: canonical .mi text (mi/echo_writer.h)
// of the libraries, declarations and elements, which the worker reads into a database of
// its own. Elements keep their tags (the render scene in the arena refers to them by tag):
// they are written in tag order, and a deleted tag is re-created and deleted again. Object
// geometry is left out; the worker reads it from the arena. Image textures name the files
// the host resolved them to, so that relative names mean the same in the worker.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "db/database.h"
#include "plugins/library_registry.h"

namespace sandray::sandbox {

// Where the snapshot's elements came from: a worker's message about line L of the snapshot
// is about the element whose text holds L, defined at that element's own location.
class SnapshotLines {
 public:
  // The text from `firstLine` (1-based) on, up to the next mark, was defined at `at`.
  void mark(uint32_t firstLine, const SourceLocation& at) { spans_.emplace_back(firstLine, at); }
  // The location of the element that holds `line`; unknown before the first element.
  SourceLocation at(uint32_t line) const;
  // A worker's "<sandbox snapshot>:L:C" as the element's own "file:line:column"; anything
  // else, or a line with no element, as it is.
  std::string translate(const std::string& location) const;

 private:
  std::vector<std::pair<uint32_t, SourceLocation>> spans_;  // in line order
};

// The snapshot's name for its own text, in the worker's locations.
extern const char* const kSnapshotName;

// Libraries are written by canonical path, so that the worker loads the very files the host
// resolved, sandboxed or not. `lines`, when given, gets each element's place.
std::string writeSceneSnapshot(const db::Database& db, const plugins::LibraryRegistry& libraries,
                               const std::map<db::Tag, std::string>& textureFiles, SnapshotLines* lines = nullptr);

// The number of the line that text appended to `text` would begin (1-based).
uint32_t nextLineOf(const std::string& text);

}  // namespace sandray::sandbox
