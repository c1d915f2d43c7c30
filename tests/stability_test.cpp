// Where methods fail, through the sandray command line on the scenes of scripts/bench
// accuracy (bench/accuracy/generated_scenes.h): adaptive sampling started too coarse for a
// thin line, self-intersection far from the origin, degenerate and invalid geometry, and total
// internal reflection at great trace depths. docs/benchmarks.md shows the same as figures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "generated_scenes.h"
#include "image_measures.h"
#include "run_sandray.h"

namespace sandray::accuracy {
namespace {

namespace fs = std::filesystem;

class Stability : public ::testing::Test {
 protected:
  Stability()
      : dir_(fs::temp_directory_path() / ("sandray_stability_" + std::to_string(getpid()))),
        sandray_(SANDRAY_EXECUTABLE, {SANDRAY_BASE_SHADER_DIR, SANDRAY_ACCURACY_SHADER_DIR},
                 {SANDRAY_BASE_SHADER_SOURCE, SANDRAY_ACCURACY_SHADER_SOURCE}) {
    fs::create_directories(dir_);
  }
  ~Stability() override { fs::remove_all(dir_); }

  // Renders the scene text; the image is read back into `image`.
  RunResult render(const std::string& name, const std::string& text, const std::vector<std::string>& args,
                   Image* image = nullptr) {
    const std::string scene = (dir_ / (name + ".mi")).string(), output = (dir_ / (name + ".exr")).string();
    std::ofstream(scene) << text;
    RunResult run = sandray_.run(scene, output, args);
    if (image && run.ok()) *image = readImage(output);
    return run;
  }

  fs::path dir_;
  SandrayCommand sandray_;
};

TEST_F(Stability, AdaptiveSamplingStartedCoarserThanAThinLineMissesMostOfItAndAFinerStartFindsIt) {
  const std::string line = thinLineScene(0.2);
  Image reference, coarse, fine;
  ASSERT_TRUE(render("reference", line, {"-samples", "4", "4"}, &reference).ok());
  ASSERT_TRUE(render("coarse", line, {"-samples", "-2", "3", "-contrast", "0.05", "0.05", "0.05", "0.05"}, &coarse).ok());
  ASSERT_TRUE(render("fine", line, {"-samples", "1", "3", "-contrast", "0.05", "0.05", "0.05", "0.05"}, &fine).ok());
  EXPECT_GT(countPixels(reference, [](const float* p) { return p[0] > 0.02f; }), 60u);  // the line is there
  EXPECT_LT(shareFound(coarse, reference), 0.5);  // the failure: refinement never sees what falls between its first samples
  EXPECT_GT(shareFound(fine, reference), 0.85);   // the fix: a minimum level whose spacing is finer than the line's gaps
}

TEST_F(Stability, TheRenderersOffsetGivesNoAcneUpToTenMillionUnitsFromTheOrigin) {
  for (int e = 0; e <= 7; ++e) {
    Image image;
    ASSERT_TRUE(render("acne", acneScene(std::pow(10.0, e), false), {}, &image).ok());
    EXPECT_EQ(acneShare(image), 0.0) << "at 1e" << e;
  }
}

TEST_F(Stability, ANaiveFixedOffsetOnTheSameSceneShowsAcneFarFromTheOrigin) {
  // That the scene can show acne at all: a fixed 1e-4 is lost in the float spacing out there.
  Image nearOrigin, farOut;
  ASSERT_TRUE(render("naive_near", acneScene(1, true), {}, &nearOrigin).ok());
  ASSERT_TRUE(render("naive_far", acneScene(1e6, true), {}, &farOut).ok());
  EXPECT_EQ(acneShare(nearOrigin), 0.0);
  EXPECT_GT(acneShare(farOut), 0.1);
}

TEST_F(Stability, DegenerateTrianglesRenderWithoutANonFinitePixel) {
  Image image;
  RunResult run = render("degenerate", degenerateScene(), {}, &image);
  ASSERT_TRUE(run.ok()) << run.log;
  EXPECT_EQ(nonFinitePixels(image), 0u);
  EXPECT_GT(countPixels(image, [](const float* p) { return p[3] > 0.5f && p[0] > 0.05f; }), 100u);  // the good quad
  EXPECT_EQ(run.log.find("NaN or infinite"), std::string::npos) << run.log;
}

TEST_F(Stability, AVertexThatIsNotAFiniteFloatIsRejectedWhereItIsWritten) {
  for (const char* text : {"nan", "inf", "1e999", "-1e40"}) {
    RunResult run = render("bad", badVertexScene(text), {});
    EXPECT_NE(run.exitCode, 0) << text;
    EXPECT_NE(run.log.find("bad.mi:5:5: "), std::string::npos) << text << ": " << run.log;
    EXPECT_NE(run.log.find(text), std::string::npos) << run.log;  // says which word or number
  }
}

TEST_F(Stability, AClosedGlassBoxAtTraceDepth256TerminatesWithEveryPixelFiniteAndAtMostItsBrightestColour) {
  Image image;
  RunResult run = render("glass_box", glassBoxScene(256), {}, &image);
  ASSERT_TRUE(run.ok()) << run.log;
  EXPECT_EQ(nonFinitePixels(image), 0u);
  const float largest = largestColour(image);
  EXPECT_LE(largest, 1.0f + 1e-5f);  // nothing absorbed, nothing added: energy never grows
  EXPECT_GT(largest, 0.5f);          // and the floor is seen through the glass
}

}  // namespace
}  // namespace sandray::accuracy
