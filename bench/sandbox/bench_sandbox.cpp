// scripts/bench sandbox: the renderer's benchmark scene (a 1M-triangle grid at 1920x1080,
// Lambert and a shadowed point light, two threads) rendered by the sandray command line
// in-process (-sandbox off) and with every library sandboxed (-sandbox all), alternating,
// in one run. Prints the medians of the total wall time (process start to exit: parsing,
// worker start, BVH builds, rendering, output) and of the render phase, and their ratios;
// then the round trip of one `call` statement of a sandboxed shader (median and p99).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "common/bench_scene.h"
#include "cmd/session.h"
#include "sandbox/worker_pool.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, size_t(p * double(v.size())))];
}

// Runs the command; its stderr into `log`. Returns the wall time in seconds, or -1.
double timed(const std::string& command, std::string& log) {
  const std::string logFile = "/tmp/bench_sandbox_" + std::to_string(getpid()) + ".log";
  auto start = std::chrono::steady_clock::now();
  int rc = std::system((command + " 2>" + logFile).c_str());
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ifstream in(logFile);
  log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::remove(logFile.c_str());
  return rc == 0 ? seconds : -1;
}

double phase(const std::string& log, const char* name) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(std::string("([0-9.]+) s ") + name))) return 0;
  return std::stod(m[1]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_sandbox SANDRAY FOLDER_OF_bench_shaders.so [runs]\n");
    return 2;
  }
  const std::string sandray = argv[1], shaders = argv[2];
  const int runs = argc > 3 ? std::atoi(argv[3]) : 5;
  const std::string scene = std::getenv("BENCH_SCENE") ? std::getenv("BENCH_SCENE") : "/tmp/bench_sandbox_" + std::to_string(getpid()) + ".mi";
  std::ofstream(scene) << bench::lambertGridScene(707, 1920, 1080);
  const std::string image = "/tmp/bench_sandbox_" + std::to_string(getpid()) + ".exr";
  std::vector<double> total[2], render[2], start;
  for (int r = 0; r < runs; ++r)
    for (int sandboxed = 0; sandboxed < 2; ++sandboxed) {
      std::string log;
      double t = timed(sandray + " -threads 2 -verbose 4 -sandbox " + (sandboxed ? "all" : "off") + " -L " + shaders +
                           " -o " + image + " " + scene,
                       log);
      if (t < 0) {
        std::fprintf(stderr, "bench_sandbox: the render failed:\n%s", log.c_str());
        return 1;
      }
      total[sandboxed].push_back(t);
      render[sandboxed].push_back(phase(log, "rendering"));
      if (sandboxed) start.push_back(phase(log, "starting sandbox workers"));
    }
  if (!std::getenv("BENCH_SCENE")) std::remove(scene.c_str());
  std::remove(image.c_str());
  const double t0 = median(total[0]), t1 = median(total[1]), r0 = median(render[0]), r1 = median(render[1]);
  std::printf("%-22s %10s %10s %8s\n", "", "in-process", "sandboxed", "ratio");
  std::printf("%-22s %9.3fs %9.3fs %7.3fx   (goal <= 1.10x)\n", "total wall time", t0, t1, t1 / t0);
  std::printf("%-22s %9.3fs %9.3fs %7.3fx   (goal <= 1.03x)\n", "render phase", r0, r1, r1 / r0);
  std::printf("%-22s %10s %9.3fs\n", "starting workers", "", median(start));

  // One `call` statement of a sandboxed shader: a worker reads the scene as it is and runs it.
  bench::QuietSink sink;
  sandray::SessionOptions options;
  options.libraryPaths = {shaders};
  options.trust.mode = sandray::plugins::SandboxMode::All;
  sandray::Session session(sink, options);
  sandray::sandbox::WorkerPool pool(session.shaders(), session.libraries(), sandray::sandbox::SandboxSettings{});
  session.builder().setSandboxedCallHandler(&pool);
  session.parseText("link \"bench_shaders.so\"\n"
                    "declare shader color \"b_point_light\" (color \"color\") version 1 apply light end declare\n",
                    "call.mi");
  std::vector<double> calls;
  for (int i = 0; i < 20 * runs; ++i) {
    auto t = std::chrono::steady_clock::now();
    session.parseText("call \"b_point_light\" (\"color\" 1 1 1)\n", "call.mi");
    calls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count());
  }
  if (session.messages().errorCount()) return 1;
  std::printf("%-22s median %.1f ms, p99 %.1f ms (%zu calls)\n", "call statement", 1e3 * median(calls),
              1e3 * percentile(calls, 0.99), calls.size());
  std::printf("(median of %d runs each, alternating in one session)\n", runs);
  return 0;
}
