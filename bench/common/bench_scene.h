// What the scene benchmarks share: a quiet diagnostic sink, the waved grid (grid_scene.h),
// this process's memory, and a session with a renderer.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "base/messages.h"
#include "common/grid_scene.h"
#include "cmd/session.h"
#include "render/renderer.h"

namespace bench {

class QuietSink final : public sandray::DiagnosticSink {
 public:
  void report(const sandray::Diagnostic& d) override {
    if (d.severity <= sandray::Severity::Error) std::fprintf(stderr, "%s\n", d.text.c_str());
  }
};

// Resident and peak memory of this process, in MiB.
inline double residentMB() {
  long pages = 0, resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / 1048576.0;
}
inline double peakMB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // KiB on Linux
}

// A session that finds the bench shaders in `libraryFolder`, with a renderer attached.
struct RenderingSession {
  QuietSink sink;
  sandray::Session session;
  sandray::render::Renderer renderer;
  explicit RenderingSession(const std::string& libraryFolder)
      : session(sink, options(libraryFolder)), renderer(session.shaders()) {
    session.builder().setRenderHandler(&renderer);
  }
  static sandray::SessionOptions options(const std::string& libraryFolder) {
    sandray::SessionOptions o;
    o.libraryPaths = {libraryFolder};
    return o;
  }
};

}  // namespace bench
