// scripts/bench incremental: how long a second `render` takes to prepare (compile the
// scene, build BVHs) when one small object changed, against the first render of the same
// scene: a 1M-triangle grid and 200 small boxes. Also: nothing changed, and the big grid
// touched (which must cost about as much as the first time).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "common/bench_scene.h"
#include "cmd/session.h"
#include "render/renderer.h"

namespace {

std::string box(const std::string& name, float size) {
  char v[512];
  std::snprintf(v, sizeof v,
                "object \"%s\" group\n"
                "  %g %g %g  %g %g %g  %g %g %g  %g %g %g\n  %g %g %g  %g %g %g  %g %g %g  %g %g %g\n"
                "  v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7\n"
                "  c 0 3 2 1 c 4 5 6 7 c 0 1 5 4 c 2 3 7 6 c 0 4 7 3 c 1 2 6 5\nend group end object\n",
                name.c_str(), -size, -size, 0.0, size, -size, 0.0, size, size, 0.0, -size, size, 0.0, -size, -size,
                2 * size, size, -size, 2 * size, size, size, 2 * size, -size, size, 2 * size);
  return v;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_incremental FOLDER_OF_bench_shaders.so [repeats]\n");
    return 2;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  const int boxes = 200;
  bench::Grid grid(707);  // 999,698 triangles
  std::string scene =
      "link \"bench_shaders.so\"\n"
      "declare shader color \"b_point_light\" (color \"color\") version 1 apply light end declare\n"
      "declare shader color \"b_lambert\" (color \"diffuse\", array light \"lights\") version 1 end declare\n"
      "options \"opt\" samples 0 0 end options\n"
      "camera \"cam\" focal 1 aperture 1.6 aspect 1.7777778 resolution 64 36 end camera\n"
      "instance \"cam_i\" \"cam\" transform 0.9 0 0 0  0 0.9 0 0  0 0 1 0  0 0 -6 1 end instance\n"
      "light \"l\" \"b_point_light\" (\"color\" 1 1 1) origin 1 2 3 end light\n"
      "instance \"l_i\" \"l\" end instance\n"
      "material \"m\" \"b_lambert\" (\"diffuse\" 0.8 0.8 0.8, \"lights\" [\"l_i\"]) end material\n" +
      grid.asTrilist() + "instance \"g\" \"grid\" material \"m\" end instance\n";
  std::string members = "\"cam_i\" \"l_i\" \"g\"";
  for (int i = 0; i < boxes; ++i) {
    std::string name = "box" + std::to_string(i);
    char transform[160];
    std::snprintf(transform, sizeof transform, "transform 1 0 0 0 0 1 0 0 0 0 1 0 %g %g 0 1", -3.5 + 0.35 * (i % 20),
                  -3.5 + 0.7 * (i / 20));
    scene += box(name, 0.1f) + "instance \"" + name + "_i\" \"" + name + "\" material \"m\" " + transform + " end instance\n";
    members += " \"" + name + "_i\"";
  }
  scene += "instgroup \"root\" " + members + " end instgroup\n";

  bench::RenderingSession run(argv[1]);
  sandray::Session& session = run.session;
  sandray::render::Renderer& renderer = run.renderer;
  session.parseText(scene + "render \"root\" \"cam_i\" \"opt\"\n", "bench.mi");
  if (session.messages().errorCount()) return 1;
  const sandray::render::RenderStatistics first = renderer.statistics();

  std::vector<double> changed, unchanged;
  size_t changedBuilt = 0, unchangedBuilt = 0;
  for (int r = 0; r < repeats; ++r) {
    // One small box redefined (a different size each time), then a render.
    session.parseText("incremental " + box("box7", 0.1f + 0.01f * float(r + 1)) + "render \"root\" \"cam_i\" \"opt\"\n",
                      "change.mi");
    changed.push_back(renderer.statistics().compileSeconds);
    changedBuilt = renderer.statistics().meshesBuilt;
    session.parseText("render \"root\" \"cam_i\" \"opt\"\n", "again.mi");
    unchanged.push_back(renderer.statistics().compileSeconds);
    unchangedBuilt = renderer.statistics().meshesBuilt;
  }
  session.parseText("touch \"grid\"\nrender \"root\" \"cam_i\" \"opt\"\n", "touch.mi");
  const sandray::render::RenderStatistics touched = renderer.statistics();
  if (session.messages().errorCount()) return 1;

  std::printf("scene: %zu triangles in 1 grid and %d boxes\n", first.triangles, boxes);
  std::printf("first render: preparation %.3f s (%zu meshes built)\n", first.compileSeconds, first.meshesBuilt);
  std::printf("one box changed: preparation %.4f s, median of %d (%zu mesh built) = %.4f of the first\n", median(changed),
              repeats, changedBuilt, median(changed) / first.compileSeconds);
  std::printf("nothing changed: preparation %.4f s, median of %d (%zu meshes built) = %.4f of the first\n",
              median(unchanged), repeats, unchangedBuilt, median(unchanged) / first.compileSeconds);
  std::printf("grid touched: preparation %.3f s (%zu mesh built)\n", touched.compileSeconds, touched.meshesBuilt);
  return 0;
}
