#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "generated_scenes.h"
#include "image_measures.h"
#include "run_sandray.h"
#include "suites.h"

namespace sandray::accuracy {

namespace {

std::string firstError(const std::string& log) {
  std::smatch m;
  return std::regex_search(log, m, std::regex("error: ([^\n]*)")) ? m[1].str() : "(none)";
}

}  // namespace

void stability(BenchContext& bench) {
  // Adaptive sampling started too coarse for a line 0.2 pixels wide.
  bench.summary("### Stability: adaptive sampling misses a thin line\n");
  bench.summary("A white line 0.2 pixels wide over black (96 x 72, box filter), adaptive sampling up to level 3 at "
                "contrast 0.05 from several minimum levels; found: the share of the line's pixels (in a 256-sample "
                "render) that show it at all.\n");
  bench.summary("| samples | found | render s | RMSE |\n| --- | ---: | ---: | ---: |");
  const std::string line = bench.writeScene("thin_line", thinLineScene(0.2));
  Measured lineReference = bench.render(line, "thin_line_reference", {"-samples", "4", "4"}, 1);
  const Image ref = readImage(lineReference.image);
  std::vector<std::string> rows;
  for (int minLevel : {-2, -1, 0, 1, 3}) {
    const std::string mn = std::to_string(minLevel);
    Measured m = bench.render(line, "thin_line_" + mn, {"-samples", mn, "3", "-contrast", "0.05", "0.05", "0.05", "0.05"});
    const double share = shareFound(readImage(m.image), ref);
    Difference d = difference(m.image, lineReference.image);
    rows.push_back(format("%d,%.4f,%.5f,%.6f", minLevel, share, m.renderSeconds, d.rmse));
    bench.summary(format("| %d 3 | %.0f%% | %.4f | %.5f |", minLevel, 100 * share, m.renderSeconds, d.rmse));
  }
  bench.writeCsv("thin_line", "min_level,found,render_s,rmse", rows);

  // Self-intersection far from the origin.
  bench.summary("\n### Stability: self-intersection far from the origin\n");
  bench.summary("A gently waved grid that nothing can shadow, lit from 60 degrees, moved along x with its camera; "
                "acne: the share of its pixels that find a shadow anyway.\n");
  bench.summary("| offset | naive 1e-4 offset | sandray's offset |\n| ---: | ---: | ---: |");
  rows.clear();
  for (int e = 0; e <= 7; ++e) {
    const double offset = std::pow(10.0, e);
    double fractions[2];
    for (int naive = 0; naive < 2; ++naive) {
      const std::string name = format("acne_%d_%d", e, naive);
      Measured m = bench.render(bench.writeScene(name, acneScene(offset, naive)), name, {}, 1);
      fractions[naive] = acneShare(readImage(m.image));
    }
    rows.push_back(format("%g,%.5f,%.5f", offset, fractions[1], fractions[0]));
    bench.summary(format("| 1e%d | %.1f%% | %.1f%% |", e, 100 * fractions[1], 100 * fractions[0]));
  }
  bench.writeCsv("acne", "offset,naive,sandray", rows);

  // Degenerate and invalid input.
  bench.summary("\n### Stability: degenerate and invalid input\n");
  {
    Measured m = bench.render(bench.writeScene("degenerate", degenerateScene()), "degenerate", {}, 1);
    bench.summary(format("Zero-area triangles (collinear, two equal corners, one point thrice), a sliver, an edge-on "
                         "triangle and normals against the winding: %zu NaN or infinite pixels.\n",
                         nonFinitePixels(readImage(m.image))));
  }
  bench.summary("| a vertex coordinate written | sandray says |\n| --- | --- |");
  for (const char* text : {"nan", "inf", "1e999", "-1e40"}) {
    const std::string scene = bench.writeScene(std::string("bad_vertex_") + text, badVertexScene(text));
    Measured m;
    try {
      m = bench.render(scene, "bad_vertex", {}, 1);
      bench.summary(format("| `%s` | accepted |", text));
    } catch (const std::exception& failed) {
      std::string what = failed.what();
      std::string message = firstError(what);
      message = std::regex_replace(message, std::regex("^.*/bad_vertex_[^:]*\\.mi"), "scene.mi");
      bench.summary(format("| `%s` | %s |", text, message.c_str()));
    }
  }

  // Total internal reflection inside a closed glass box.
  bench.summary("\n### Stability: total internal reflection and deep recursion\n");
  bench.summary("The camera inside a closed glass cube (ior 1.5, nothing absorbed) over a floor of colours at most 1.\n");
  bench.summary("| trace depth | render s | largest pixel value | NaN pixels |\n| ---: | ---: | ---: | ---: |");
  rows.clear();
  for (int depth : {4, 16, 64, 256}) {
    const std::string name = format("glass_box_%d", depth);
    Measured m = bench.render(bench.writeScene(name, glassBoxScene(depth)), name, {}, 1);
    const Image img = readImage(m.image);
    const float largest = largestColour(img);
    const size_t nonFinite = nonFinitePixels(img);
    rows.push_back(format("%d,%.5f,%.6f,%zu", depth, m.renderSeconds, largest, nonFinite));
    bench.summary(format("| %d | %.4f | %.4f | %zu |", depth, m.renderSeconds, largest, nonFinite));
  }
  bench.writeCsv("glass_box", "depth,render_s,largest,nan_pixels", rows);
  bench.summary("");
}

}  // namespace sandray::accuracy
