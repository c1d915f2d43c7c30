// Shader libraries named by `link`: where they are looked for, how far each is trusted,
// loading the trusted ones with dlopen, and finding shader symbols in them.
//
// A sandboxed library is never loaded into this process: its exported names are read from
// its ELF symbol table, so that the host knows which shaders live in it, and its code runs
// only in sandbox workers (sandbox/README.md). The .mi file cannot change a library's trust.
#pragma once

#include <deque>
#include <string>
#include <unordered_set>
#include <vector>

#include "base/messages.h"

namespace sandray::plugins {

// -sandbox off|untrusted|all.
enum class SandboxMode {
  Off,        // every library runs in the renderer process
  Untrusted,  // libraries outside the trusted set run in workers (the default)
  All,        // every library runs in workers, trusted or not (tests, and the wary)
};

struct TrustPolicy {
  SandboxMode mode = SandboxMode::Untrusted;
  std::vector<std::string> trustedFiles;        // -trust PATH, as given
  std::vector<std::string> trustedDirectories;  // the installed shader folder, and this build's base library folder
  // Whether the library at `canonical` (a canonical path) runs in workers.
  bool sandboxes(const std::string& canonical) const;
};

struct LibrarySearchPaths {
  std::vector<std::string> libraryPaths;  // -L / -library_path, in order
  std::string installedDirectory;         // the installed shader library folder
  TrustPolicy trust;
  // A sandbox worker loads every library, sandboxed or not: it is the sandbox.
  bool loadEverything = false;
};

// A linked library as the host knows it.
struct LinkedLibraryFile {
  std::string path;       // as found
  std::string canonical;  // symlinks resolved: what trust and identity are decided on
  bool sandboxed = false;
  SourceLocation linkedAt;                  // the `link` statement that loaded it first
  void* handle = nullptr;                   // dlopen handle; null when sandboxed
  std::unordered_set<std::string> exports;  // sandboxed: the names its symbol table defines
};

// Where a symbol was found.
struct SymbolLocation {
  void* address = nullptr;  // null for a symbol of a sandboxed library
  const LinkedLibraryFile* library = nullptr;  // null when no library has it
};

class LibraryRegistry {
 public:
  LibraryRegistry(Messages& messages, LibrarySearchPaths paths);
  ~LibraryRegistry();  // dlcloses in reverse order
  LibraryRegistry(const LibraryRegistry&) = delete;
  LibraryRegistry& operator=(const LibraryRegistry&) = delete;

  // Resolves `name` against -L folders, $SANDRAY_LIBRARY_PATH, the folder of the file
  // that says `link`, and the installed folder, in that order; dlopens it with RTLD_NOW
  // unless the trust policy sandboxes it. Linking the same file twice is a no-op. Reports
  // and returns false on failure.
  bool link(const std::string& name, const SourceLocation& at);

  // The first linked library (in link order) that exports `symbol`.
  SymbolLocation locate(const std::string& symbol) const;
  // The address of `symbol` in the first library that has it, when that library is loaded here.
  void* find(const std::string& symbol, std::string* library = nullptr) const;

  const std::vector<LinkedLibraryFile>& libraries() const { return libraries_; }
  bool anySandboxed() const;
  const LibrarySearchPaths& paths() const { return paths_; }
  size_t size() const { return libraries_.size(); }
  size_t symbolLookups() const { return lookups_; }

 private:
  std::vector<std::string> foldersFor(const SourceLocation& at) const;

  Messages& messages_;
  LibrarySearchPaths paths_;
  std::vector<LinkedLibraryFile> libraries_;
  // "the constructors of FILE", one per library loaded: the breadcrumb that names a library
  // whose constructors crash or hang as it loads (its address is the breadcrumb's key, so it
  // must not move).
  std::deque<std::string> loadingNames_;
  mutable size_t lookups_ = 0;
};

}  // namespace sandray::plugins
