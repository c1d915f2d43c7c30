// scripts/bench accuracy: renders the scenes of bench/scenes/ and generated_scenes.h with
// the sandray command line across their settings, and writes CSV files and the summary
// page (docs/charts/summary.md) that charts.gp and docs/benchmarks.md are made from.
//   bench_accuracy SANDRAY BUILD_DIR SOURCE_DIR CHARTS_DIR [runs] [part...]
// Parts: aa, aa_large, area_light, filters, trace_depth, sandbox, scaling, stability (default: all).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bench_context.h"
#include "suites.h"

int main(int argc, char** argv) {
  using namespace sandray::accuracy;
  if (argc < 5) {
    std::fprintf(stderr, "usage: bench_accuracy SANDRAY BUILD_DIR SOURCE_DIR CHARTS_DIR [runs] [part...]\n");
    return 2;
  }
  const std::string sandray = argv[1], build = argv[2], source = argv[3], charts = argv[4];
  const int runs = argc > 5 ? std::max(1, std::atoi(argv[5])) : 3;
  const std::vector<std::pair<std::string, std::function<void(BenchContext&)>>> parts{
      {"aa", antiAliasing}, {"aa_large", antiAliasingLarge}, {"area_light", areaLightNoise}, {"filters", pixelFilters}, {"trace_depth", traceDepth},
      {"sandbox", sandboxCost}, {"scaling", scaling}, {"stability", stability}};
  std::vector<std::string> chosen(argv + std::min(argc, 6), argv + argc);
  for (const std::string& name : chosen) {
    bool known = false;
    for (const auto& part : parts) known = known || part.first == name;
    if (!known) {
      std::fprintf(stderr, "bench_accuracy: no part '%s'\n", name.c_str());
      return 2;
    }
  }
  // The suite's own shader libraries are trusted: sampling is measured in-process, and only
  // the sandbox part puts shading in a worker (-sandbox all).
  SandrayCommand command(sandray, {build + "/base_shaders", build + "/bench"},
                         {source + "/base_shaders", source + "/bench/accuracy"},
                         {build + "/bench/accuracy_shaders.so", build + "/bench/bench_shaders.so"});
  BenchContext bench(command, source + "/bench/scenes", charts, runs);
  try {
    // Each part's text between markers: splice_summary.py replaces only the parts of this run.
    for (const auto& [name, run] : parts)
      if (chosen.empty() || std::find(chosen.begin(), chosen.end(), name) != chosen.end()) {
        bench.summary("<!-- part: " + name + " -->");
        bench.summary(format("_Every time is the median of %d runs (references: one run), in one session on one machine._\n",
                             runs));
        run(bench);
        bench.summary("<!-- part end: " + name + " -->");
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_accuracy: %s\n", e.what());
    return 1;
  }
  return 0;
}
