#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <regex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "image_measures.h"
#include "level_oracle.h"
#include "suites.h"

namespace sandray::accuracy {

namespace {

struct Point {
  double x, rmse;  // x: seconds or samples per pixel
};

// Where a curve (x: time or samples) first reaches `target`, interpolated in log-log
// between its neighbours; a negative number when it never does.
double whereReaches(std::vector<Point> curve, double target) {
  std::sort(curve.begin(), curve.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
  for (size_t i = 0; i < curve.size(); ++i) {
    if (curve[i].rmse > target) continue;
    if (i == 0) return curve[0].x;
    const Point &a = curve[i - 1], &b = curve[i];
    double f = (std::log(target) - std::log(a.rmse)) / (std::log(b.rmse) - std::log(a.rmse));
    return std::exp(std::log(a.x) + f * (std::log(b.x) - std::log(a.x)));
  }
  return -1;
}

const int kAaWidth = 384, kAaHeight = 288, kAaPixels = kAaWidth * kAaHeight;

// The uniform renders' per-pixel errors and times for cheapestLevels. A pixel's time is what
// its samples cost: `missSeconds` each, plus `hitSeconds` more for its share `coverage` that
// something covers; level l takes 4^l samples.
std::vector<LevelCosts> uniformLevelCosts(const std::vector<Measured>& uniform, const Image& reference,
                                          const std::vector<double>& coverage, double missSeconds, double hitSeconds) {
  std::vector<double> sampleSeconds;
  for (double c : coverage) sampleSeconds.push_back(missSeconds + hitSeconds * c);
  std::vector<LevelCosts> levels;
  for (size_t level = 0; level < uniform.size(); ++level) {
    LevelCosts l;
    l.squaredError = squaredErrors(readImage(uniform[level].image), reference);
    if (l.squaredError.size() != sampleSeconds.size())
      throw std::runtime_error(uniform[level].image + " cannot be compared with the reference");
    for (double t : sampleSeconds) l.seconds.push_back(double(1 << (2 * level)) * t);
    levels.push_back(std::move(l));
  }
  return levels;
}

// The oracle's lines of the summary and CSV rows: the least time any choice of a uniform
// level per pixel needs to reach uniform 16's error (see level_oracle.h), from each first level.
// `measured`: a part's renders (AaGrid::render), uniform levels 0 to 3 first and, last, uniform
// 16 on the scene with nothing but its camera and light, for the cost of a sample where nothing
// is hit.
void levelOracle(BenchContext& bench, const std::vector<Measured>& measured, const Measured& reference,
                 std::vector<std::string>& rows) {
  const std::vector<Measured> uniform(measured.begin(), measured.begin() + 4);
  const Measured& empty = measured.back();
  const Image ref = readImage(reference.image);
  std::vector<double> coverage;  // the reference's alpha, pixel by pixel
  double covered = 0;
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x) covered += coverage.emplace_back(std::clamp(ref.at(x, y)[3], 0.0f, 1.0f));
  const double pixels = double(ref.width) * ref.height;
  const double samples16 = 16.0 * pixels, missSeconds = empty.renderSeconds / samples16;
  const double hitSeconds = std::max(0.0, uniform[2].renderSeconds - empty.renderSeconds) / (16.0 * covered);
  std::vector<LevelCosts> levels = uniformLevelCosts(uniform, ref, coverage, missSeconds, hitSeconds);
  double target = 0;
  for (double e : levels[2].squaredError) target += e;
  bench.summary(format("\nA sample costs %.1f ns where nothing is hit and %.1f ns more where something is (fitted to uniform 16 "
                       "and the scene emptied, %.3f s). Were every pixel's error at each uniform level known in advance, "
                       "the cheapest levels per pixel that match uniform 16's error would cost, at those prices:\n",
                       missSeconds * 1e9, hitSeconds * 1e9, empty.renderSeconds));
  for (size_t first : {size_t(0), size_t(1)}) {
    LevelChoice c = cheapestLevels(levels, first, target);
    if (!c.reached) continue;
    double spp = 0;
    std::string shares;
    for (size_t l = first; l < c.shareAtLevel.size(); ++l) {
      spp += c.shareAtLevel[l] * double(1 << (2 * l));
      shares += format("%s%.1f%% %d", shares.empty() ? "" : ", ", 100 * c.shareAtLevel[l], 1 << (2 * l));
    }
    const double rmse = std::sqrt(c.squaredError / (3.0 * pixels));
    rows.push_back(format("oracle %zu..3,-,-,%.2f,%.5f,%.6f,-", first, spp, c.seconds, rmse));
    bench.summary(format("- from %d sample%s a pixel: %.3f s, **%.2fx** uniform 16's time, with %.2f samples per pixel "
                         "(pixels given %s samples)", 1 << (2 * first), first ? "s" : "", c.seconds,
                         c.seconds / uniform[2].renderSeconds, spp, shares.c_str()));
  }
}

}  // namespace

double eyeRays(const std::string& log) {
  std::smatch m;
  return std::regex_search(log, m, std::regex("([0-9]+) eye rays")) ? std::stod(m[1]) : 0;
}

namespace {

// One anti-aliasing setting, and what it measured: its row of aa.csv and of the page's table,
// and its point on its method's curves.
struct AaSetting {
  std::string method;  // "uniform", "adaptive 1..3", ...
  bool jitter;
  int minLevel, maxLevel;
  std::string contrast;  // "-" for uniform sampling
  int growth = 1;        // -contrast_growth; 1 is mental ray's rule
  bool uniform() const { return contrast == "-"; }
  std::string name() const { return method + (jitter ? " jitter" : ""); }
};

struct AaResult {
  std::string row;
  Point byTime, bySamples;
};

// An adaptive range's settings, by time and by samples per pixel.
struct AaCurve {
  std::string name;
  std::vector<Point> byTime, bySamples;
};

AaResult measureAa(const AaSetting& s, const Measured& m, const std::string& reference, int pixels) {
  Difference d = difference(m.image, reference);
  if (!d.comparable) throw std::runtime_error(m.image + " cannot be compared with the reference");
  const double spp = eyeRays(m.log) / pixels;
  return {format("%s,%d %d,%s,%.2f,%.5f,%.6f,%.5f", s.name().c_str(), s.minLevel, s.maxLevel, s.contrast.c_str(), spp,
                 m.renderSeconds, d.rmse, d.maxError),
          {m.renderSeconds, d.rmse},
          {spp, d.rmse}};
}

// The reference: 256 jittered samples a pixel (sandray's most) at twice the resolution,
// averaged 2 x 2, which is 1024 a pixel through the scene's one-pixel box filter. Its own
// error is shown by `check`, 256 jittered samples at the image's resolution, against it.
Measured aaReference(BenchContext& bench, const std::string& scene, int width, int height, const std::string& name) {
  Measured fine = bench.render(scene, name + "_2x",
                               {"-samples", "4", "4", "-jitter", "1", "-resolution", std::to_string(2 * width),
                                std::to_string(2 * height)},
                               1);
  std::string error;
  Image image = readImage(fine.image, &error);
  if (image.empty()) throw std::runtime_error(fine.image + ": " + error);
  fine.image = bench.work() + "/" + name + ".exr";
  if (!writeImage(averageBlocks(image, 2), fine.image, &error)) throw std::runtime_error(fine.image + ": " + error);
  return fine;
}

// The headline: where the best of `curves` reaches uniform 16's RMSE, against uniform 16's time;
// where that best uses sandray's contrast growth, also the best of mental ray's rule alone.
void equalRmseSummary(BenchContext& bench, const std::string& what, const Measured& uniform16, double uniform16Rmse,
                      const std::vector<AaCurve>& curves) {
  for (bool withGrowth : {true, false}) {
    double best = -1, bestSpp = -1;
    std::string bestCurve;
    for (const AaCurve& c : curves) {
      if (!withGrowth && c.name.find("growth") != std::string::npos) continue;
      double t = whereReaches(c.byTime, uniform16Rmse);
      if (t > 0 && (best < 0 || t < best)) best = t, bestSpp = whereReaches(c.bySamples, uniform16Rmse), bestCurve = c.name;
    }
    const std::string rule = withGrowth ? "" : ", mental ray's rule";
    if (best > 0)
      bench.summary(format("\n%s%s: adaptive sampling (%s) reaches the RMSE of uniform 16 samples per pixel (%.5f) in %.3f s "
                           "against %.3f s: **%.2fx** its time (goal <= 0.4x), with %.1f samples per pixel "
                           "(%.2fx as many).\n",
                           what.c_str(), rule.c_str(), bestCurve.c_str(), uniform16Rmse, best, uniform16.renderSeconds,
                           best / uniform16.renderSeconds, bestSpp, bestSpp / 16));
    else
      bench.summary(format("\n%s%s: no adaptive setting reached the RMSE of uniform 16 samples per pixel (%.5f).\n",
                           what.c_str(), rule.c_str(), uniform16Rmse));
    if (bestCurve.find("growth") == std::string::npos) break;
  }
}

// An anti-aliasing part's settings and their render jobs, named `prefix` and the setting.
struct AaGrid {
  std::string scene, prefix;
  std::vector<std::string> extraArgs;  // for every setting, such as -resolution
  std::vector<AaSetting> settings;
  std::vector<RenderJob> jobs;

  void add(bool jitter, int minLevel, int maxLevel, const std::string& contrast, int growth = 1) {
    const std::string mn = std::to_string(minLevel), mx = std::to_string(maxLevel);
    const bool uniform = contrast == "-";
    std::vector<std::string> args{"-samples", mn, mx};
    if (!uniform) args.insert(args.end(), {"-contrast", contrast, contrast, contrast, contrast});
    if (growth != 1) args.insert(args.end(), {"-contrast_growth", std::to_string(growth)});
    if (jitter) args.insert(args.end(), {"-jitter", "1"});
    args.insert(args.end(), extraArgs.begin(), extraArgs.end());
    const std::string grown = growth != 1 ? format(" growth %d", growth) : "";
    const std::string method = uniform ? "uniform" : format("adaptive %d..%d%s", minLevel, maxLevel, grown.c_str());
    settings.push_back({method, jitter, minLevel, maxLevel, contrast, growth});
    jobs.push_back({scene, prefix + (jitter ? "j" : "") + mn + "_" + mx + "_" + contrast + (growth != 1 ? "_g" + std::to_string(growth) : ""),
                    args});
  }
  // Every setting in rounds, each once a round, then uniform 16 on the scene with nothing but
  // its camera and light (the oracle's price of a sample that hits nothing): one Measured each.
  std::vector<Measured> render(BenchContext& bench) const {
    std::vector<RenderJob> all = jobs;
    all.push_back({bench.variant("aa.mi", "\"cam_i\" \"lamp_i\" \"bars_i\" \"floor_i\"", "\"cam_i\" \"lamp_i\""),
                   prefix + "empty", {"-samples", "2", "2"}});
    all.back().args.insert(all.back().args.end(), extraArgs.begin(), extraArgs.end());
    return bench.renderRounds(all);
  }
};

// Every setting of `grid` measured against the reference: the page's table (its header too)
// and the CSV rows, and per jitter, uniform 16 and the adaptive curves.
struct AaTable {
  std::vector<std::string> rows;
  std::map<bool, std::pair<size_t, double>> uniform16;  // its job and RMSE
  std::map<bool, std::vector<AaCurve>> curves;
};

AaTable tabulateAa(BenchContext& bench, const AaGrid& grid, const std::vector<Measured>& measured,
                   const std::string& reference, int pixels) {
  bench.summary("| method | samples | contrast | samples per pixel | render s | RMSE | max error |\n"
                "| --- | --- | --- | ---: | ---: | ---: | ---: |");
  AaTable table;
  for (size_t k = 0; k < grid.settings.size(); ++k) {
    const AaSetting& s = grid.settings[k];
    AaResult r = measureAa(s, measured[k], reference, pixels);
    table.rows.push_back(r.row);
    bench.summary("| " + std::regex_replace(r.row, std::regex(","), " | ") + " |");
    if (s.uniform()) {
      if (s.minLevel == 2) table.uniform16[s.jitter] = {k, r.byTime.rmse};
      continue;
    }
    auto& named = table.curves[s.jitter];
    if (named.empty() || named.back().name != s.name()) named.push_back({s.name(), {}, {}});
    named.back().byTime.push_back(r.byTime);
    named.back().bySamples.push_back(r.bySamples);
  }
  return table;
}

}  // namespace

void antiAliasing(BenchContext& bench) {
  AaGrid grid{bench.scene("aa.mi"), "aa_", {}, {}, {}};
  const Measured reference = aaReference(bench, grid.scene, kAaWidth, kAaHeight, "aa_reference");
  const Measured check = bench.render(grid.scene, "aa_reference_check", {"-samples", "4", "4", "-jitter", "1"}, 1);

  // Every setting in rounds: adaptive sampling's time is compared with uniform sampling's.
  // Level 3 refines edges past uniform 16's accuracy; level 2 stops where it does. The scene
  // as it is (no jitter: samples on a regular lattice), then with `jitter 1` for uniform
  // sampling and the adaptive ranges that start at 4 samples a pixel.
  const std::pair<int, int> ranges[] = {{-1, 3}, {0, 3}, {1, 3}, {0, 2}, {1, 2}};
  // 0.4 and 0.3 lie where `samples 1 3` crosses uniform 16's RMSE, which is then measured, not
  // interpolated across 0.5 to 0.2 (that put it 11% earlier in one run, 5% later in another).
  const char* const contrasts[] = {"0.5", "0.4", "0.3", "0.2", "0.1", "0.05", "0.02"};
  for (bool jitter : {false, true}) {
    for (int level = 0; level <= 3; ++level) grid.add(jitter, level, level, "-");
    for (auto [minLevel, maxLevel] : ranges) {
      if (jitter && minLevel < 1) continue;
      for (const char* contrast : contrasts) grid.add(jitter, minLevel, maxLevel, contrast);
    }
  }
  // sandray's contrast growth 4 (a cell's contrast weighed by its area), at the contrasts
  // where it crosses uniform 16's RMSE from 4 samples a pixel and from 1.
  for (const char* contrast : {"0.4", "0.3", "0.25", "0.2", "0.15", "0.1"}) grid.add(false, 1, 3, contrast, 4);
  for (const char* contrast : {"0.1", "0.05", "0.03", "0.02"}) grid.add(false, 0, 3, contrast, 4);
  const std::vector<Measured> measured = grid.render(bench);

  bench.summary(format("### Anti-aliasing (`bench/scenes/aa.mi`, %d x %d, box filter; reference: 1024 jittered samples per "
                       "pixel)\n",
                       kAaWidth, kAaHeight));
  bench.summary(format("_The reference is 256 jittered samples a pixel at twice the resolution, averaged 2 x 2; 256 jittered "
                       "samples at the image's resolution differ from it by RMSE %.5f. Its settings ran in rounds, each once a "
                       "round, so that the machine's load fell on all of them alike._\n",
                       difference(check.image, reference.image).rmse));
  AaTable table = tabulateAa(bench, grid, measured, reference.image, kAaPixels);
  for (bool jitter : {false, true})
    equalRmseSummary(bench, jitter ? "With `jitter 1`" : "On a regular lattice (the scene as it is)",
                     measured[table.uniform16[jitter].first], table.uniform16[jitter].second, table.curves[jitter]);
  levelOracle(bench, measured, reference, table.rows);
  bench.writeCsv("aa", "method,samples,contrast,spp,render_s,rmse,max_error", table.rows);
}

void antiAliasingLarge(BenchContext& bench) {
  // The aa part's scene at a size frames are rendered at, 4:3 as the scene is: its bars are
  // 1.5 to 10 pixels wide there, and a smaller share of the pixels lies on an edge.
  constexpr int kWidth = 1920, kHeight = 1440;
  AaGrid grid{bench.scene("aa.mi"), "aa_large_", {"-resolution", std::to_string(kWidth), std::to_string(kHeight)}, {}, {}};
  const Measured reference = aaReference(bench, grid.scene, kWidth, kHeight, "aa_large_reference");
  for (int level = 0; level <= 3; ++level) grid.add(false, level, level, "-");
  const std::pair<int, int> ranges[] = {{1, 2}, {0, 3}, {1, 3}};
  // Each range's contrasts around where it crosses uniform 16's RMSE.
  const std::vector<const char*> contrasts[] = {{"0.1", "0.05"}, {"0.2", "0.15", "0.1"}, {"0.5", "0.25", "0.2"}};
  for (size_t r = 0; r < std::size(ranges); ++r)
    for (const char* contrast : contrasts[r]) grid.add(false, ranges[r].first, ranges[r].second, contrast);
  for (const char* contrast : {"0.05", "0.04", "0.03"}) grid.add(false, 0, 3, contrast, 4);
  const std::vector<Measured> measured = grid.render(bench);

  bench.summary(format("### Anti-aliasing at %d x %d (`bench/scenes/aa.mi`, box filter; reference: 1024 jittered samples "
                       "per pixel)\n",
                       kWidth, kHeight));
  AaTable table = tabulateAa(bench, grid, measured, reference.image, kWidth * kHeight);
  equalRmseSummary(bench, format("At %d x %d", kWidth, kHeight), measured[table.uniform16[false].first],
                   table.uniform16[false].second, table.curves[false]);
  levelOracle(bench, measured, reference, table.rows);
  bench.writeCsv("aa_large", "method,samples,contrast,spp,render_s,rmse,max_error", table.rows);
}

void areaLightNoise(BenchContext& bench) {
  const std::string lambert = "\"mib_illum_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"light_i\"])";
  const std::string closedForm =
      "\"acc_polygon_irradiance\" (\"radiance\" 2 2 2, \"c0\" -0.5 -0.7 3, \"c1\" 1.5 -0.7 3, \"c2\" 1.5 1.3 3, "
      "\"c3\" -0.5 1.3 3)";
  Measured exact = bench.render(bench.variant("area_light.mi", lambert, closedForm), "area_closed_form", {}, 1);
  std::vector<std::string> rows;
  bench.summary("### Area-light noise (`bench/scenes/area_light.mi`, 320 x 240, one eye ray per pixel; "
                "error against Lambert's closed form)\n");
  bench.summary("| light samples | render s | RMSE | max error | RMSE x sqrt(N) |\n| ---: | ---: | ---: | ---: | ---: |");
  double firstRmse = 0, sxy = 0, sx = 0, sy = 0, sxx = 0;
  int n = 0;
  for (int side : {1, 2, 4, 8, 16, 32}) {
    const std::string k = std::to_string(side);
    Measured m = bench.render(bench.variant("area_light.mi", "rectangle 2 0 0 0 2 0 8 8", "rectangle 2 0 0 0 2 0 " + k + " " + k),
                              "area_" + k, {});
    Difference d = difference(m.image, exact.image);
    const int samples = side * side;
    if (side == 1) firstRmse = d.rmse;
    rows.push_back(format("%d,%.5f,%.6f,%.5f,%.6f", samples, m.renderSeconds, d.rmse, d.maxError, firstRmse / std::sqrt(samples)));
    bench.summary(format("| %d | %.4f | %.6f | %.5f | %.4f |", samples, m.renderSeconds, d.rmse, d.maxError,
                         d.rmse * std::sqrt(double(samples))));
    double x = std::log(double(samples)), y = std::log(d.rmse);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  bench.writeCsv("area_light", "light_samples,render_s,rmse,max_error,inverse_sqrt_n", rows);
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  bench.summary(format("\nRMSE falls as N^%.2f (least squares over N = 1..1024; independent samples would give "
                       "N^-0.50: the light's samples are stratified).\n",
                       slope));
}

void pixelFilters(BenchContext& bench) {
  const std::string scene = bench.scene("edge.mi");
  Measured reference = bench.render(scene, "edge_reference", {"-samples", "4", "4", "-filter", "box", "1", "1"}, 1);
  std::vector<std::string> rows;
  bench.summary("### Pixel filters (`bench/scenes/edge.mi`, 256 x 192, mental ray's default widths; error against the "
                "pixel-area average of 256 samples per pixel; edge width and ringing at 16 samples per pixel)\n");
  bench.summary("| filter | 10%-90% edge width (pixels) | overshoot | undershoot | render s at 16 spp | RMSE at 16 spp |\n"
                "| --- | ---: | ---: | ---: | ---: | ---: |");
  for (const char* filter : {"box", "triangle", "gauss", "mitchell", "lanczos"}) {
    for (int level = 0; level <= 3; ++level) {
      const std::string l = std::to_string(level);
      Measured m = bench.render(scene, std::string("edge_") + filter + l, {"-samples", l, l, "-filter", filter});
      Difference d = difference(m.image, reference.image);
      EdgeMeasure e = measureEdge(readImage(m.image));
      rows.push_back(format("%s,%d,%.5f,%.6f,%.5f,%.3f,%.4f,%.4f", filter, 1 << (2 * level), m.renderSeconds, d.rmse,
                            d.maxError, e.widthPixels, e.overshoot, e.undershoot));
      if (level == 2)
        bench.summary(format("| %s | %.2f | %.4f | %.4f | %.4f | %.5f |", filter, e.widthPixels, e.overshoot,
                             e.undershoot, m.renderSeconds, d.rmse));
    }
  }
  bench.writeCsv("filters", "filter,spp,render_s,rmse,max_error,edge_width_px,overshoot,undershoot", rows);
  bench.summary("");
}

void traceDepth(BenchContext& bench) {
  const std::string scene = bench.scene("trace_depth.mi");
  Measured reference = bench.render(scene, "depth_reference", {"-trace_depth", "16", "16", "16"}, 1);
  std::vector<std::string> rows;
  bench.summary("### Trace depth (`bench/scenes/trace_depth.mi`, 320 x 240; error against depth 16)\n");
  bench.summary("| depth | render s | RMSE | max error |\n| ---: | ---: | ---: | ---: |");
  for (int depth = 1; depth <= 8; ++depth) {
    const std::string d = std::to_string(depth);
    Measured m = bench.render(scene, "depth_" + d, {"-trace_depth", d, d, d});
    Difference diff = difference(m.image, reference.image);
    rows.push_back(format("%d,%.5f,%.6f,%.5f", depth, m.renderSeconds, diff.rmse, diff.maxError));
    bench.summary(format("| %d | %.4f | %.6f | %.5f |", depth, m.renderSeconds, diff.rmse, diff.maxError));
  }
  bench.writeCsv("trace_depth", "depth,render_s,rmse,max_error", rows);
  bench.summary(format("\nDepth 16 itself: %.4f s.\n", reference.renderSeconds));
}

}  // namespace sandray::accuracy
