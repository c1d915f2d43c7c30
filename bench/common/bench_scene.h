// What the scene benchmarks share: a quiet diagnostic sink, a waved grid of triangles as
// a .mi trilist, this process's memory, and a session with a renderer.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "base/messages.h"
#include "cmd/session.h"
#include "render/renderer.h"

namespace bench {

class QuietSink final : public sandray::DiagnosticSink {
 public:
  void report(const sandray::Diagnostic& d) override {
    if (d.severity <= sandray::Severity::Error) std::fprintf(stderr, "%s\n", d.text.c_str());
  }
};

// An n x n grid of quads (2 n^2 triangles) on [-4, 4]^2 at z = 0, gently waved.
struct Grid {
  int n;
  std::vector<float> xyz;  // 3 per vertex
  std::vector<uint32_t> tri;
  explicit Grid(int cells) : n(cells) {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        float x = -4 + 8.0f * i / n, y = -4 + 8.0f * j / n;
        xyz.insert(xyz.end(), {x, y, 0.1f * std::sin(3 * x) * std::cos(2 * y)});
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        uint32_t a = j * (n + 1) + i;
        tri.insert(tri.end(), {a, a + 1, a + n + 2, a, a + n + 2, a + uint32_t(n) + 1});
      }
  }
  std::string asTrilist() const {
    std::string s = "object \"grid\"\n  trilist vertex " + std::to_string(xyz.size() / 3) + " p triangle " +
                    std::to_string(tri.size() / 3) + "\n";
    char buf[96];
    for (size_t v = 0; v < xyz.size(); v += 3) {
      std::snprintf(buf, sizeof buf, "%.7g %.7g %.7g\n", xyz[v], xyz[v + 1], xyz[v + 2]);
      s += buf;
    }
    for (size_t t = 0; t < tri.size(); t += 3) {
      std::snprintf(buf, sizeof buf, "0 %u %u %u\n", tri[t], tri[t + 1], tri[t + 2]);
      s += buf;
    }
    return s + "  end trilist\nend object\n";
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
