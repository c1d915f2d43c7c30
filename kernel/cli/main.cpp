// sandray: mental ray `ray`-style command line.
#include <cstdio>
#include <iostream>

#include "cli/command_line.h"
#include "cmd/session.h"
#include "cmd/version.h"
#include "render/renderer.h"
#include "sandbox/worker_pool.h"

int main(int argc, char** argv) {
  using namespace sandray;
  CommandLine cl;
  std::string problem;
  if (!parseCommandLine(argc, argv, cl, problem)) {
    std::fprintf(stderr, "sandray: %s\n(sandray -help lists the options)\n", problem.c_str());
    return 2;
  }
  if (cl.help) {
    std::fputs(cl.helpText.c_str(), stdout);
    return 0;
  }
  if (cl.version) {
    std::printf("sandray %s (mental ray %s scene language)\n", kSandrayVersion, kMentalRayVersion);
    return 0;
  }
  std::FILE* echo = nullptr;
  if (!cl.echoFile.empty()) {
    echo = cl.echoFile == "-" ? stdout : std::fopen(cl.echoFile.c_str(), "w");
    if (!echo) {
      std::perror(("sandray: cannot write " + cl.echoFile).c_str());
      return 2;
    }
  }
  StderrSink sink;
  SessionOptions options;
  options.includePaths = cl.includePaths;
  options.libraryPaths = cl.libraryPaths;
  options.allowSystem = cl.allowSystem;
  options.verbosity = cl.verbosity;
  options.echoTo = echo;
  options.trust.mode = cl.sandbox == "off" ? plugins::SandboxMode::Off
                       : cl.sandbox == "all" ? plugins::SandboxMode::All
                                             : plugins::SandboxMode::Untrusted;
  options.trust.trustedFiles = cl.trusted;
  int rc;
  {
    Session session(sink, options);
    render::Renderer renderer(session.shaders());
    renderer.setThreads(cl.threads);
    renderer.setTexturePaths(cl.texturePaths);
    sandbox::SandboxSettings sandboxSettings;
    sandboxSettings.jobTimeoutSeconds = cl.sandboxTimeout;
    sandboxSettings.memoryBytes = uint64_t(cl.sandboxMemory) << 20;
    sandbox::WorkerPool workers(session.shaders(), session.libraries(), sandboxSettings);
    if (options.trust.mode != plugins::SandboxMode::Off) {
      renderer.setSandbox(&workers);
      session.builder().setSandboxedCallHandler(&workers);
    }
    render::RenderOverrides overrides;
    if (cl.resolution.size() == 2) {
      overrides.xResolution = cl.resolution[0];
      overrides.yResolution = cl.resolution[1];
    }
    if (cl.window.size() == 4) {
      overrides.window = true;
      overrides.windowXl = cl.window[0];
      overrides.windowYl = cl.window[1];
      overrides.windowXh = cl.window[2];
      overrides.windowYh = cl.window[3];
    }
    if (cl.samples.size() == 2) {
      overrides.samples = true;
      overrides.minSamples = cl.samples[0];
      overrides.maxSamples = cl.samples[1];
    }
    if (cl.contrast.size() >= 3) {
      overrides.contrast = true;
      for (size_t k = 0; k < 4; ++k) overrides.contrastValues[k] = k < cl.contrast.size() ? cl.contrast[k] : 0.1f;
    }
    if (cl.contrastGrowth >= 1) {
      overrides.contrastGrowth = true;
      overrides.contrastGrowthFactor = cl.contrastGrowth;
    }
    if (cl.jitter >= 0) {
      overrides.jitter = true;
      overrides.jitterAmount = cl.jitter;
    }
    if (!cl.filter.empty()) {
      overrides.filterName = cl.filter[0];
      if (cl.filter.size() > 1) overrides.filterWidth = overrides.filterHeight = std::stof(cl.filter[1]);
      if (cl.filter.size() > 2) overrides.filterHeight = std::stof(cl.filter[2]);
    }
    if (cl.traceDepth.size() == 3) {
      overrides.traceDepth = true;
      overrides.reflectionDepth = cl.traceDepth[0];
      overrides.refractionDepth = cl.traceDepth[1];
      overrides.traceDepthSum = cl.traceDepth[2];
    }
    overrides.outputPath = cl.outputPath;
    overrides.outputType = cl.outputType;
    overrides.taskSize = cl.taskSize;
    renderer.setOverrides(overrides);
    session.builder().setRenderHandler(&renderer);
    session.parseFiles(cl.files);
    // 3: every render finished, but some shader failed in the sandbox and was replaced.
    rc = session.messages().errorCount() > 0 ? 1 : renderer.degradedRenders() > 0 ? 3 : 0;
    if (session.echoFailed()) {
      std::fprintf(stderr, "sandray: writing %s failed\n", cl.echoFile.c_str());
      rc = 1;
    }
  }
  if (echo && echo != stdout && std::fclose(echo) != 0) {
    std::fprintf(stderr, "sandray: writing %s failed\n", cl.echoFile.c_str());
    rc = 1;
  }
  return rc;
}
