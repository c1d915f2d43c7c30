// Render cases: every tests/cases/<name>/ with a tolerance.txt holds a scene.mi (using the
// test shaders or the base shaders) and the expected.exr that scripts/update-render-cases rendered from it and
// a person looked at. Each scene is rendered again, on one thread and on two, and compared
// with the expected image through OpenImageIO; and once more with every shader library
// sandboxed (-sandbox all), which must give the same bytes as the in-process render.
#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "render/renderer.h"
#include "sandbox/worker_pool.h"
#include "test_support.h"

namespace sandray::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> renderCases() {
  std::vector<std::string> names;
  for (const auto& dir : fs::directory_iterator(SANDRAY_TEST_CASES))
    if (fs::exists(dir.path() / "tolerance.txt")) names.push_back(dir.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// tolerance.txt: `fail X` (a pixel channel differing by more fails), `fail_fraction F` (at
// most this share of pixels may fail), `rmse R` (root mean square error over all channels),
// `in_process_only 1` (not compared with a sandboxed render, for what sandboxes cannot run
// yet; the file says why).
std::map<std::string, double> readTolerance(const fs::path& file) {
  std::map<std::string, double> t{{"fail", 0.01}, {"fail_fraction", 0.0}, {"rmse", 0.001}, {"in_process_only", 0}};
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    double value = 0;
    if (words >> key >> value) t[key] = value;
  }
  return t;
}

// `taskSize` as -task_size gives it (-1: the scene's); `eyeRays`, when not null, gets the render's count.
std::vector<float> renderCase(const fs::path& scene, const std::string& output, int threads, bool sandboxed = false,
                              int taskSize = -1, uint64_t* eyeRays = nullptr) {
  SessionOptions options;
  options.includePaths = {SANDRAY_TEST_SHADER_SOURCE, SANDRAY_BASE_SHADER_SOURCE};
  options.libraryPaths = {SANDRAY_TEST_SHADER_DIR, SANDRAY_BASE_SHADER_DIR};
  if (sandboxed) options.trust.mode = plugins::SandboxMode::All;
  SceneRun run(options);
  render::Renderer renderer(run.session->shaders());
  sandbox::WorkerPool workers(run.session->shaders(), run.session->libraries(), sandbox::SandboxSettings{});
  if (sandboxed) {
    renderer.setSandbox(&workers);
    run.session->builder().setSandboxedCallHandler(&workers);  // geometry shaders and `call` statements
  }
  render::RenderOverrides overrides;
  overrides.outputPath = output;
  overrides.taskSize = taskSize;
  renderer.setOverrides(overrides);
  renderer.setThreads(threads);
  run.session->builder().setRenderHandler(&renderer);
  run.session->parseFiles({scene.string()});
  EXPECT_TRUE(run.errors().empty()) << run.errors().front();
  EXPECT_EQ(renderer.statistics().sandboxed, sandboxed);
  EXPECT_TRUE(workers.failures().empty());
  if (eyeRays) *eyeRays = renderer.statistics().eyeRays;
  return {renderer.image().pixels.begin(), renderer.image().pixels.end()};
}

class RenderCase : public ::testing::TestWithParam<std::string> {};

TEST_P(RenderCase, MatchesTheExpectedImageOnAnyNumberOfThreads) {
  const fs::path dir = fs::path(SANDRAY_TEST_CASES) / GetParam();
  const std::string output = "/tmp/sandray_case_" + GetParam() + "_" + std::to_string(::getpid()) + ".exr";
  std::vector<float> one = renderCase(dir / "scene.mi", output, 1);
  std::vector<float> two = renderCase(dir / "scene.mi", output, 2);
  EXPECT_TRUE(one == two) << "the image depends on the number of threads";
  std::map<std::string, double> tolerance = readTolerance(dir / "tolerance.txt");
  if (tolerance["in_process_only"] == 0) {
    std::vector<float> sandboxed = renderCase(dir / "scene.mi", output + ".sandboxed.exr", 2, true);
    EXPECT_TRUE(one == sandboxed) << "the image shaded in sandbox workers differs from the one shaded in-process";
    std::remove((output + ".sandboxed.exr").c_str());
  }
  OIIO::ImageBuf rendered(output), expected((dir / "expected.exr").string());
  ASSERT_TRUE(rendered.read()) << rendered.geterror();
  ASSERT_TRUE(expected.read()) << expected.geterror() << " (scripts/update-render-cases makes it)";
  ASSERT_EQ(rendered.spec().width, expected.spec().width);
  ASSERT_EQ(rendered.spec().height, expected.spec().height);
  OIIO::ImageBufAlgo::CompareResults c =
      OIIO::ImageBufAlgo::compare(rendered, expected, float(tolerance["fail"]), float(tolerance["fail"]));
  const double pixels = double(expected.spec().width) * expected.spec().height;
  EXPECT_LE(double(c.nfail), tolerance["fail_fraction"] * pixels) << c.nfail << " pixels differ by more than "
                                                                  << tolerance["fail"] << " (worst " << c.maxerror
                                                                  << " at " << c.maxx << "," << c.maxy << ")";
  EXPECT_LE(c.rms_error, tolerance["rmse"]);
  std::remove(output.c_str());
}

INSTANTIATE_TEST_SUITE_P(Cases, RenderCase, ::testing::ValuesIn(renderCases()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(RenderCases, ThereAreSome) { EXPECT_GE(renderCases().size(), 4u); }

// `task size n` (options) and -task_size n make a sandboxed render's bands n x n pixels in
// whole rows (160 wide here: 1 row for n = 1, 10 rows for n = 40): the image is the same at any
// height, and the height shows in the samples, since a band of an adaptive render samples the
// cells beside its edges again (samples -1 1 here: cells two pixels high).
TEST(RenderCases, TaskSizeSetsTheSandboxsBandsAndNotTheImage) {
  const fs::path dir = fs::path(SANDRAY_TEST_CASES) / "render_soft_shadow";
  const std::string output = "/tmp/sandray_task_size_" + std::to_string(::getpid()) + ".exr";
  uint64_t inProcess = 0, oneRow = 0, manyRows = 0, fromOptions = 0;
  const std::vector<float> reference = renderCase(dir / "scene.mi", output, 2, false, 1, &inProcess);
  EXPECT_TRUE(renderCase(dir / "scene.mi", output, 2, true, 1, &oneRow) == reference);
  EXPECT_TRUE(renderCase(dir / "scene.mi", output, 2, true, 40, &manyRows) == reference);
  // The scene's own `task size`, with the command line leaving it alone.
  std::ifstream in(dir / "scene.mi");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t options = text.find("options \"opt\"");
  ASSERT_NE(options, std::string::npos);
  text.insert(text.find('\n', options) + 1, "    task size 1\n");
  const fs::path variant = fs::path("/tmp") / ("sandray_task_size_" + std::to_string(::getpid()) + ".mi");
  std::ofstream(variant) << text;
  EXPECT_TRUE(renderCase(variant, output, 2, true, -1, &fromOptions) == reference);
  EXPECT_GT(oneRow, manyRows) << "bands of one row sample the cells beside them again";
  EXPECT_GT(manyRows, inProcess);
  EXPECT_EQ(fromOptions, oneRow) << "the options' task size is the band height";
  std::remove(variant.c_str());
  std::remove(output.c_str());
}

}  // namespace
}  // namespace sandray::test
