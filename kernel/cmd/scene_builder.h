// The Target that builds the scene database and runs the commands of the
// Commands page the moment they are read.
#pragma once

#include <cstdio>
#include <string>

#include <map>

#include "base/messages.h"
#include "db/database.h"
#include "plugins/library_registry.h"
#include "plugins/param_layout.h"
#include "plugins/shader_host.h"
#include "mi/environment.h"
#include "mi/target.h"

namespace sandray {

struct SessionSettings {
  bool allowSystem = false;   // `system` runs only with -allow_system
  bool loadLibraries = true;  // `link` dlopens the library
};

// Hands a validated `render` to the renderer. A session without one (tests of the
// kernel alone) prints a scene summary and reports that no renderer is attached.
class RenderHandler {
 public:
  virtual ~RenderHandler() = default;
  virtual bool render(const db::Database& db, const db::StoredElement& root, const db::StoredElement& cameraInstance,
                      const db::StoredElement& options, const SourceLocation& at, Messages& messages) = 0;
};

// Runs `call` statements whose shaders are in sandboxed libraries (in a sandbox worker).
class SandboxedCallHandler {
 public:
  virtual ~SandboxedCallHandler() = default;
  // `statement` is the call as canonical .mi text; false after reporting a failure.
  virtual bool runCall(const db::Database& db, const std::string& statement, const SourceLocation& at,
                       Messages& messages) = 0;
  // The geometry shader of instance `instance`, in a sandboxed library: a worker reads the
  // scene as it is now, runs it, and sends back what it made as .mi text (`elements`), which
  // the caller checks. False after reporting a failure.
  virtual bool runGeometry(const db::Database& db, const std::string& instance, const SourceLocation& at,
                           Messages& messages, std::string& elements) = 0;
};

class SceneBuilder final : public mi::Target {
 public:
  SceneBuilder(db::Database& db, Messages& messages, const mi::Environment& environment, SessionSettings settings,
               plugins::LibraryRegistry& libraries, plugins::ShaderHost& shaders, std::FILE* out = stdout,
               std::FILE* err = stderr);

  void setRenderHandler(RenderHandler* h) { renderer_ = h; }
  void setSandboxedCallHandler(SandboxedCallHandler* h) { sandboxedCalls_ = h; }

  void link(const std::string& library, const SourceLocation& at) override;
  void setVariable(const std::string& name, const std::string* value, const SourceLocation& at) override;
  void registry(mi::Registry& r) override;
  void declaration(mi::Declaration& d) override;
  void gui(mi::GuiBlock& g) override;
  void element(mi::Element& e, bool incremental) override;
  void deleteElement(const std::string& name, const SourceLocation& at) override;
  void touch(const std::string& name, const SourceLocation& at) override;
  void call(mi::ShaderList& shaders, const std::string* cameraInstance, const std::string* options,
            const SourceLocation& at) override;
  void render(const std::string& root, const std::string& cameraInstance, const std::string& options,
              const SourceLocation& at) override;
  void verbose(int level, const SourceLocation& at) override;
  void echo(const std::string& message, const SourceLocation& at) override;
  void system(const std::string& command, const SourceLocation& at) override;
  void debug(const std::string& mode, const std::string* arg, const SourceLocation& at) override;
  void versionCheck(mi::VersionCheck kind, const std::string& version, const SourceLocation& at) override;
  void memory(int64_t megabytes, const SourceLocation& at) override;
  void code(const std::string& source, const SourceLocation& at) override;
  bool aborted() const override { return aborted_; }

  // Counters for `debug "job statistics"`.
  struct Jobs {
    uint64_t elements = 0, declarations = 0, calls = 0, systems = 0, renders = 0, debugs = 0, deletes = 0, touches = 0;
  };
  const Jobs& jobs() const { return jobs_; }
  bool imageDebugging() const { return imageDebug_; }

 private:
  void defineInlineShaders(mi::ShaderList& list);
  // Checks parameter names, types and counts of calls to declared shaders as they are read.
  void checkCalls(const mi::ShaderList& list);
  const plugins::BlockLayout* layoutFor(const mi::Declaration& d);
  bool checkRenderArguments(const std::string& root, const std::string& cam, const std::string& opt,
                            const SourceLocation& at, const db::StoredElement*& r, const db::StoredElement*& c,
                            const db::StoredElement*& o);
  // debug_dump.cpp
  void dumpSymbols(const std::string& which);
  void dumpRegistry();
  void dumpMemory();
  void dumpDatabase(bool statistics, bool summary, bool all);
  void dumpJobs();
  void sceneCheck(const std::string* arg, const SourceLocation& at);
  void sceneDump(const std::string* arg, bool verbose, const SourceLocation& at);
  void echoElement(const std::string* arg, const SourceLocation& at);

  db::Database& db_;
  Messages& messages_;
  const mi::Environment& environment_;
  SessionSettings settings_;
  std::FILE* out_;
  std::FILE* err_;
  plugins::LibraryRegistry& libraries_;
  plugins::ShaderHost& shaders_;
  std::map<const mi::Declaration*, plugins::BlockLayout> layouts_;
  SandboxedCallHandler* sandboxedCalls_ = nullptr;
  RenderHandler* renderer_ = nullptr;
  bool aborted_ = false;
  bool imageDebug_ = false;
  int64_t memoryLimitMb_ = 0;
  Jobs jobs_;
};

}  // namespace sandray
