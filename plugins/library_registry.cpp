#include "library_registry.h"

#include "base/files.h"
#include "crash_breadcrumb.h"
#include "elf_exports.h"

#include <dlfcn.h>

#include <cstdlib>

namespace sandray::plugins {

bool TrustPolicy::sandboxes(const std::string& canonical) const {
  if (mode == SandboxMode::Off) return false;
  if (mode == SandboxMode::All) return true;
  for (const std::string& directory : trustedDirectories) {
    std::string folder = canonicalPath(directory);
    if (!folder.empty() && canonical.size() > folder.size() && canonical.compare(0, folder.size(), folder) == 0 &&
        canonical[folder.size()] == '/')
      return false;
  }
  for (const std::string& trusted : trustedFiles)
    if (canonicalPath(trusted) == canonical) return false;
  return true;
}

LibraryRegistry::LibraryRegistry(Messages& messages, LibrarySearchPaths paths)
    : messages_(messages), paths_(std::move(paths)) {}

LibraryRegistry::~LibraryRegistry() {
  for (auto it = libraries_.rbegin(); it != libraries_.rend(); ++it)
    if (it->handle) dlclose(it->handle);
}

std::vector<std::string> LibraryRegistry::foldersFor(const SourceLocation& at) const {
  std::vector<std::string> folders = paths_.libraryPaths;
  if (const char* env = std::getenv("SANDRAY_LIBRARY_PATH"))
    for (std::string& dir : splitFolderList(env)) folders.push_back(std::move(dir));
  if (at.known()) {
    folders.push_back(folderOf(FileNames::name(at.file)));
  }
  if (!paths_.installedDirectory.empty()) folders.push_back(paths_.installedDirectory);
  return folders;
}

bool LibraryRegistry::link(const std::string& name, const SourceLocation& at) {
  std::string path;
  std::vector<std::string> tried;
  if (!name.empty() && name[0] == '/') {
    tried.push_back(name);
    if (isRegularFile(name)) path = name;
  } else {
    for (const std::string& dir : foldersFor(at)) {
      std::string candidate = dir + "/" + name;
      tried.push_back(candidate);
      if (isRegularFile(candidate)) {
        path = candidate;
        break;
      }
    }
  }
  if (path.empty()) {
    std::string list;
    for (const std::string& t : tried) list += (list.empty() ? "" : ", ") + t;
    messages_.error(Module::Plugins, at, "link \"" + name + "\": library not found (tried " + list + ")");
    return false;
  }
  std::string real = canonicalPath(path);
  for (const LinkedLibraryFile& l : libraries_)
    if (l.canonical == real) return true;
  LinkedLibraryFile library;
  library.path = path;
  library.canonical = real;
  library.linkedAt = at;
  library.sandboxed = !paths_.loadEverything && paths_.trust.sandboxes(real);
  if (library.sandboxed) {
    std::string problem;
    if (!readElfExports(path, library.exports, problem)) {
      messages_.error(Module::Plugins, at, "link \"" + name + "\": " + path + " is not a usable shader library: " + problem);
      return false;
    }
    messages_.info(Module::Plugins, at, "linked " + path + " (sandboxed: its shaders run in sandbox workers)");
    libraries_.push_back(std::move(library));
    return true;
  }
  dlerror();
  {
    // A library's constructors are its code too: a crash or hang in them names the library.
    const size_t slash = path.rfind('/');
    const std::string& loading =
        loadingNames_.emplace_back("the constructors of " + path.substr(slash == std::string::npos ? 0 : slash + 1));
    const std::string& file = loadingNames_.emplace_back(path);
    CrashBreadcrumb::announce(loading.c_str(), "", file.c_str());
    CrashBreadcrumb constructors(loading.c_str(), file.c_str());
    library.handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  }
  if (!library.handle) {
    const char* why = dlerror();
    messages_.error(Module::Plugins, at, "link \"" + name + "\": cannot load " + path + ": " + (why ? why : "unknown error"));
    return false;
  }
  libraries_.push_back(std::move(library));
  messages_.info(Module::Plugins, at, "linked " + path);
  return true;
}

SymbolLocation LibraryRegistry::locate(const std::string& symbol) const {
  for (const LinkedLibraryFile& l : libraries_) {
    ++lookups_;
    if (l.sandboxed) {
      if (l.exports.count(symbol)) return SymbolLocation{nullptr, &l};
    } else if (void* p = dlsym(l.handle, symbol.c_str())) {
      return SymbolLocation{p, &l};
    }
  }
  return SymbolLocation{};
}

bool LibraryRegistry::anySandboxed() const {
  for (const LinkedLibraryFile& l : libraries_)
    if (l.sandboxed) return true;
  return false;
}

void* LibraryRegistry::find(const std::string& symbol, std::string* library) const {
  SymbolLocation where = locate(symbol);
  if (library && where.library) *library = where.library->path;
  return where.address;
}

}  // namespace sandray::plugins
