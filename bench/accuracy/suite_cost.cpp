#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "common/grid_scene.h"
#include "generated_scenes.h"
#include "suites.h"

namespace sandray::accuracy {

namespace {

// In-process and sandboxed renders of one scene with `args`, alternating run by run; the
// sandboxed ones with -task_size `taskSize` (0: sandray's choice of bands).
struct Pair {
  Measured inProcess, sandboxed;
};
Pair alternate(BenchContext& bench, const std::string& scene, const std::string& name, int taskSize,
               const std::vector<std::string>& args) {
  std::vector<std::string> inProcess = {"-threads", "2", "-sandbox", "off"}, sandboxed = {"-threads", "2", "-sandbox", "all"};
  if (taskSize > 0) sandboxed.insert(sandboxed.end(), {"-task_size", std::to_string(taskSize)});
  inProcess.insert(inProcess.end(), args.begin(), args.end());
  sandboxed.insert(sandboxed.end(), args.begin(), args.end());
  // At least five: the sandboxed runs vary most on a shared machine.
  std::vector<Measured> m = bench.renderRounds(
      {{scene, name + "_in_process", inProcess}, {scene, name + "_sandboxed", sandboxed}}, std::max(5, bench.runs()));
  return Pair{m[0], m[1]};
}

std::string triangles(int cells) { return std::to_string(2 * cells * cells); }

}  // namespace

void sandboxCost(BenchContext& bench) {
  std::vector<std::string> rows;
  bench.summary("### Sandbox cost (bench_shaders' Lambert grid, two threads; in-process against `-sandbox all`, "
                "alternating, median of at least 5 runs)\n");
  bench.summary("A worker's job is a band of rows, which it samples, shades and filters (by default 1/128 of a "
                "thread's share of the rows, at least 4,096 pixels; `-task_size n` makes it n x n pixels in whole rows): "
                "the first four rows vary the resolution at 100,352 triangles, the next four the triangles at 640 x 360, "
                "the next eight the task size at 1280 x 720 and 100,352 triangles, the last three adaptive sampling "
                "there (the others sample uniformly, `samples 0 0`), where a worker's bands each need a lattice of "
                "their own.\n");
  bench.summary("| pixels | triangles | task size (band rows) | samples | in-process wall s | sandboxed wall s | wall ratio | "
                "in-process render s | sandboxed render s | render ratio |\n"
                "| ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |");
  // Each grid scene is written once, however many rows render it.
  std::map<std::string, std::string> scenes;
  // `minLevel` and `maxLevel` empty: the scene's own uniform `samples 0 0`; else adaptive at contrast 0.1.
  auto measure = [&](const std::string& axis, int cells, int width, int height, int taskSize,
                     const std::string& minLevel = "", const std::string& maxLevel = "") {
    const std::string sceneName = format("sandbox_%d_%dx%d", cells, width, height);
    auto [at, fresh] = scenes.try_emplace(sceneName);
    if (fresh) at->second = bench.writeScene(sceneName, bench::lambertGridScene(cells, width, height));
    std::string samples = "0 0", name = sceneName;
    std::vector<std::string> sampling;
    if (!minLevel.empty()) {
      samples = minLevel + " " + maxLevel + " contrast 0.1", name += "_" + minLevel + maxLevel;
      sampling = {"-samples", minLevel, maxLevel, "-contrast", "0.1", "0.1", "0.1", "0.1"};
    }
    Pair p = alternate(bench, at->second, name, taskSize, sampling);
    const int bandRows = taskSize > 0 ? int((int64_t(taskSize) * taskSize + width - 1) / width) : 0;
    const std::string rowsShown = taskSize > 0 ? format("%d (%d)", taskSize, bandRows) : "auto";
    const double wallRatio = p.sandboxed.wallSeconds / p.inProcess.wallSeconds;
    const double renderRatio = p.sandboxed.renderSeconds / p.inProcess.renderSeconds;
    rows.push_back(format("%s,%d,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%s", axis.c_str(), width * height,
                          triangles(cells).c_str(), p.inProcess.wallSeconds, p.sandboxed.wallSeconds, wallRatio,
                          p.inProcess.renderSeconds, p.sandboxed.renderSeconds, renderRatio, bandRows, samples.c_str()));
    bench.summary(format("| %dx%d | %s | %s | %s | %.3f | %.3f | %.3f | %.4f | %.4f | %.3f |", width, height,
                         triangles(cells).c_str(), rowsShown.c_str(), samples.c_str(), p.inProcess.wallSeconds,
                         p.sandboxed.wallSeconds, wallRatio, p.inProcess.renderSeconds, p.sandboxed.renderSeconds,
                         renderRatio));
  };
  for (int width : {160, 320, 640, 1280}) measure("resolution", 224, width, width * 9 / 16, 0);
  for (int cells : {22, 71, 224, 707}) measure("triangles", cells, 640, 360, 0);
  // Task sizes whose n x n pixels fill 1, 2, 4, ... 128 rows of 1280.
  for (int bandRows : {1, 2, 4, 8, 16, 32, 64, 128})
    measure("band rows", 224, 1280, 720, int(std::sqrt(double(bandRows) * 1280)));
  for (auto [minLevel, maxLevel] : {std::pair<const char*, const char*>{"-2", "0"}, {"0", "2"}, {"1", "3"}})
    measure("sampling", 224, 1280, 720, 0, minLevel, maxLevel);
  bench.writeCsv("sandbox", "axis,pixels,triangles,in_process_wall_s,sandboxed_wall_s,wall_ratio,in_process_render_s,"
                            "sandboxed_render_s,render_ratio,band_rows,samples",
                 rows);
  bench.summary("");
}

void scaling(BenchContext& bench) {
  std::vector<std::string> rows;
  bench.summary("### Scaling (320 x 180 unless said; reading, preparing (incl. BVH builds) and rendering)\n");
  bench.summary("| what | count | triangles | read s | prepare s | render s | wall s |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: |");
  auto row = [&](const char* what, long count, const std::string& tris, const Measured& m) {
    rows.push_back(format("%s,%ld,%s,%.4f,%.4f,%.4f,%.4f", what, count, tris.c_str(), m.readSeconds, m.compileSeconds,
                          m.renderSeconds, m.wallSeconds));
    bench.summary(format("| %s | %ld | %s | %.4f | %.4f | %.4f | %.3f |", what, count, tris.c_str(), m.readSeconds,
                         m.compileSeconds, m.renderSeconds, m.wallSeconds));
  };
  // Triangles, 10^3 .. 10^7 (ACCURACY_MAX_TRIANGLES lowers the top on a small machine).
  const double maxTriangles = std::getenv("ACCURACY_MAX_TRIANGLES") ? std::atof(std::getenv("ACCURACY_MAX_TRIANGLES")) : 1e7;
  for (int cells : {22, 71, 224, 707, 2236}) {
    if (2.0 * cells * cells > maxTriangles * 1.01) break;
    const std::string name = format("triangles_%d", cells);
    std::string text = bench::lambertGridScene(cells, 320, 180);
    Measured m = bench.render(bench.writeScene(name, text), name, {"-sandbox", "off"});
    row("triangles", 2L * cells * cells, triangles(cells), m);
  }
  for (int count : {1, 10, 100, 1000, 10000, 100000}) {
    const std::string name = format("instances_%d", count);
    Measured m = bench.render(bench.writeScene(name, instancesScene(count)), name, {});
    row("instances", count, std::to_string(200L * count), m);
  }
  double base = 0, most = 0;
  for (int count : {0, 10, 100, 1000, 10000}) {
    const std::string name = format("unused_%d", count);
    Measured m = bench.render(bench.writeScene(name, unusedDeclarationsScene(count)), name, {});
    row("unused declarations (640 x 360)", count, "20000", m);
    const double work = m.compileSeconds + m.renderSeconds;
    if (count == 0) base = work;
    most = work;
  }
  bench.writeCsv("scaling", "what,count,triangles,read_s,prepare_s,render_s,wall_s", rows);
  bench.summary(format("\nWith 10,000 unused shader declarations, materials, objects and instances the scene "
                       "prepares and renders in %.4f s against %.4f s without them: **%.2fx**; only reading their "
                       "text costs time.\n",
                       most, base, most / base));
}

}  // namespace sandray::accuracy
