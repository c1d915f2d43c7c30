#include "scene_snapshot.h"

#include <algorithm>
#include <cstdlib>

#include "mi/echo_writer.h"

namespace sandray::sandbox {

const char* const kSnapshotName = "<sandbox snapshot>";

SourceLocation SnapshotLines::at(uint32_t line) const {
  auto after = std::upper_bound(spans_.begin(), spans_.end(), line,
                                [](uint32_t l, const std::pair<uint32_t, SourceLocation>& s) { return l < s.first; });
  return after == spans_.begin() ? SourceLocation{} : std::prev(after)->second;
}

std::string SnapshotLines::translate(const std::string& location) const {
  const std::string prefix = std::string(kSnapshotName) + ":";
  if (location.compare(0, prefix.size(), prefix) != 0) return location;
  const SourceLocation real = at(uint32_t(std::strtoul(location.c_str() + prefix.size(), nullptr, 10)));
  return real.known() ? real.str() : location;
}

uint32_t nextLineOf(const std::string& text) { return 1 + uint32_t(std::count(text.begin(), text.end(), '\n')); }

std::string writeSceneSnapshot(const db::Database& db, const plugins::LibraryRegistry& libraries,
                               const std::map<db::Tag, std::string>& textureFiles, SnapshotLines* lines) {
  std::string out = "# sandray: the scene for a sandbox worker\n";
  mi::MiFormatter format(out);
  // Lines are counted as the text grows, not again from its start for every element.
  size_t counted = 0;
  uint32_t line = 1;
  auto markElement = [&](const SourceLocation& at) {
    line += uint32_t(std::count(out.begin() + ptrdiff_t(counted), out.end(), '\n'));
    counted = out.size();
    if (lines) lines->mark(line, at);
  };
  for (const plugins::LinkedLibraryFile& library : libraries.libraries()) {
    markElement(library.linkedAt);
    out += "link ";
    format.string(library.canonical);
    out += '\n';
  }
  for (const auto& [name, declaration] : db.declarations()) {
    markElement(declaration->location);
    format.declaration(*declaration);
    out += '\n';
  }
  db::Tag next = 1;
  auto fillGapsUpTo = [&](db::Tag tag) {
    if (next < tag) markElement(SourceLocation{});  // the re-created deleted tags come from nowhere
    for (; next < tag; ++next) {
      const std::string gap = "__sandray_deleted_" + std::to_string(next);
      out += "options ";
      format.string(gap);
      out += "\nend options\ndelete ";
      format.string(gap);
      out += '\n';
    }
  };
  db.forEach([&](const db::StoredElement& stored) {
    fillGapsUpTo(stored.tag);
    markElement(stored.element.location);
    if (stored.element.kind == mi::ElementKind::Object && stored.element.geometry) {
      const mi::Element& e = stored.element;
      mi::Element header{e.kind, e.name, e.location, e.statements, e.shaders, e.item, e.members, e.params, e.hasParams, nullptr};
      format.element(header, false);
    } else if (auto file = textureFiles.find(stored.tag); file != textureFiles.end() && !file->second.empty()) {
      mi::Element texture = mi::cloneElement(stored.element);
      texture.item = file->second;
      format.element(texture, false);
    } else {
      format.element(stored.element, false);
    }
    next = stored.tag + 1;
  });
  return out;
}

}  // namespace sandray::sandbox
