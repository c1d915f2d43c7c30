#include "cmd/session.h"

#include <cstring>

#include "base/files.h"
#include "mi/parser.h"
#include "shader.h"

namespace sandray {

// The -I folders, then the installed library folder, where base.mi lives beside base.so.
std::vector<std::string> Session::includePaths() const {
  std::vector<std::string> paths = options_.includePaths;
  paths.push_back(SANDRAY_INSTALLED_LIBDIR);
  return paths;
}

namespace {
plugins::LibrarySearchPaths searchPathsOf(const SessionOptions& options) {
  plugins::LibrarySearchPaths paths;
  paths.libraryPaths = options.libraryPaths;
  paths.installedDirectory = SANDRAY_INSTALLED_LIBDIR;
  paths.trust = options.trust;
  paths.trust.trustedDirectories.push_back(SANDRAY_INSTALLED_LIBDIR);
  paths.trust.trustedDirectories.push_back(SANDRAY_BUILD_BASE_DIR);
  paths.loadEverything = options.insideWorker;
  return paths;
}
}  // namespace

Session::Session(DiagnosticSink& sink, SessionOptions options)
    : options_(std::move(options)),
      messages_(sink),
      libraries_(messages_, searchPathsOf(options_)),
      shaders_(db_, messages_, libraries_),
      builder_(db_, messages_, environment_, SessionSettings{options_.allowSystem, options_.loadLibraries}, libraries_, shaders_, options_.out,
               options_.err) {
  if (options_.verbosity >= 0) messages_.setCommandLineLevel(options_.verbosity);
  plugins::ShaderHost::setActive(&shaders_);
  if (options_.echoTo) echo_ = std::make_unique<mi::EchoWriter>(options_.echoTo);
  // Trust goes by a library's path, so a -trust that names no file trusts nothing, and the
  // library it was meant for would run in a sandbox worker without a word.
  if (options_.trust.mode == plugins::SandboxMode::Untrusted && !options_.insideWorker)
    for (const std::string& file : options_.trust.trustedFiles)
      if (!isRegularFile(file))
        messages_.warning(Module::Plugins, SourceLocation{},
                          "-trust " + file + ": no such library file, so it trusts nothing; give the path of the library "
                          "as `link` finds it (a relative path is taken from the working folder)");
}

Session::~Session() {
  // Shader exit functions run before their libraries are closed, with a null-filled state.
  miState state;
  std::memset(&state, 0, sizeof state);
  state.version = MI_STATE_VERSION;
  shaders_.exitAll(&state);
}

void Session::run(mi::Preprocessor& pre) {
  if (echo_) {
    mi::TargetTee tee(*echo_, builder_);
    mi::Parser parser(pre, tee, messages_, environment_);
    parser.parse();
    echo_->flush();
  } else {
    mi::Parser parser(pre, builder_, messages_, environment_);
    parser.parse();
  }
}

void Session::parseFiles(const std::vector<std::string>& files) {
  mi::Preprocessor pre(messages_, environment_, mi::IncludeSettings{includePaths(), 16});
  if (files.empty()) {
    pre.openStdin();
  } else {
    for (const std::string& f : files) {
      if (f == "-")
        pre.openStdin();
      else
        pre.openFile(f);
    }
  }
  run(pre);
}

void Session::parseText(const std::string& text, const std::string& name) {
  mi::Preprocessor pre(messages_, environment_, mi::IncludeSettings{includePaths(), 16});
  pre.openText(text, name);
  run(pre);
}

}  // namespace sandray
