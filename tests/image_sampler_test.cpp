// The adaptive image sampler against images known in closed form: where it samples,
// how many samples it takes, and what the pixels come out as.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "render/image_sampler.h"

namespace sandray::render {
namespace {

// An image given as a function of the raster position.
class FunctionSource : public SampleSource {
 public:
  explicit FunctionSource(std::function<float(float, float)> f) : f_(std::move(f)) {}
  bool sample(float x, float y, float values[]) override {
    ++count;
    float v = f_(x, y);
    values[0] = values[1] = values[2] = v;
    values[3] = 1;
    values[4] = 1 + x;  // a depth that grows to the right
    return true;
  }
  std::atomic<uint64_t> count{0};

 private:
  std::function<float(float, float)> f_;
};

constexpr int kSize = 32;

std::vector<float> render(const SamplingSettings& s, SampleSource& source, int threads = 2) {
  std::vector<float> pixels(size_t(kSize) * kSize * 4, -1.0f);
  tbb::task_arena arena(threads);
  arena.execute([&] { sampleImage(s, source, pixels.data(), nullptr, kSize, nullptr); });
  return pixels;
}

SamplingSettings settings(int minLevel, int maxLevel) {
  SamplingSettings s;
  s.minLevel = minLevel;
  s.maxLevel = maxLevel;
  s.x1 = s.y1 = kSize;
  return s;
}

// A slanted edge: 1 on one side of the line, 0 on the other.
float edge(float x, float y) { return 0.31f * x + 0.95f * y > 14.3f ? 1.0f : 0.0f; }

// The part of pixel (px, py) the edge's bright side covers, by midpoint integration on a
// 256 x 256 grid: the exact coverage to within 1/256 along the edge.
float coverage(int px, int py) {
  int in = 0;
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 256; ++i) in += edge(px + (i + 0.5f) / 256, py + (j + 0.5f) / 256) > 0 ? 1 : 0;
  return in / 65536.0f;
}

// A pixel's depth is its nearest own sample, not a filtered blend.
TEST(ImageSampler, DepthIsTheNearestSampleOfThePixel) {
  FunctionSource source([](float, float) { return 0.0f; });
  SamplingSettings s = settings(2, 2);
  s.filter = PixelFilter::named("gauss", nullptr);
  std::vector<float> pixels(size_t(kSize) * kSize * 4), depth(size_t(kSize) * kSize, -1.0f);
  tbb::task_arena arena(2);
  arena.execute([&] { sampleImage(s, source, pixels.data(), depth.data(), kSize, nullptr); });
  for (int x = 0; x < kSize; ++x) ASSERT_FLOAT_EQ(depth[size_t(5) * kSize + x], 1 + x + 0.125f) << x;
}

// Where a cell's corners partly hit and partly miss, the points filled between them take the
// hitting corners' depth, never a blend of an object's depth with the 0 of nothing: every
// pixel's depth is the object's (10) or none.
TEST(ImageSampler, DepthBesideASilhouetteIsTheObjectsOrNone) {
  class HalfPlane final : public SampleSource {
   public:
    bool sample(float x, float, float values[]) override {
      if (x >= 10.3f) return false;
      values[0] = values[1] = values[2] = 0.5f;
      values[3] = 1;
      values[4] = 10;
      return true;
    }
  };
  struct Case {
    int minLevel, maxLevel;
    float contrast;
  };
  for (Case c : {Case{-2, -1, 0.1f}, Case{-3, -1, 1}, Case{-2, 0, 1}, Case{-1, 1, 1}}) {
    SCOPED_TRACE(::testing::Message() << "samples " << c.minLevel << " " << c.maxLevel << ", contrast " << c.contrast);
    SamplingSettings s = settings(c.minLevel, c.maxLevel);
    std::fill_n(s.contrast, 4, c.contrast);
    std::vector<float> pixels(size_t(kSize) * kSize * 4), depth(size_t(kSize) * kSize, -1.0f);
    HalfPlane source;
    sampleImage(s, source, pixels.data(), depth.data(), kSize, nullptr);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const float z = depth[size_t(y) * kSize + x];
        ASSERT_TRUE(z == 0 || z == 10) << x << "," << y << ": " << z;
        if (x <= 9) {
          ASSERT_EQ(z, 10) << x << "," << y;  // covered
        }
        if (x >= 20) {
          ASSERT_EQ(z, 0) << x << "," << y;  // a whole min cell and more away
        }
      }
  }
}

// A filter narrower than the lattice spacing reads no neighbours, yet the pixels' own points
// and the band edges must stay until they are used: a tall image crosses many bands.
TEST(ImageSampler, NarrowFiltersOnTallImagesKeepTheRowsTheyNeed) {
  FunctionSource source([](float x, float y) { return x + 100 * y; });
  SamplingSettings s = settings(0, 1);
  s.filter = PixelFilter::named("box", nullptr);
  s.filter.width = s.filter.height = 0.4f;
  const int width = 4, height = 300;
  s.x1 = width;
  s.y1 = height;
  std::vector<float> pixels(size_t(width) * height * 4), depth(size_t(width) * height);
  tbb::task_arena arena(2);
  arena.execute([&] { sampleImage(s, source, pixels.data(), depth.data(), width, nullptr); });
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) ASSERT_FLOAT_EQ(depth[size_t(y) * width + x], 1 + x + 0.25f) << x << "," << y;
}

TEST(ImageSampler, OneSamplePerPixelAtTheCentre) {
  FunctionSource source([](float x, float y) { return x * 100 + y; });
  std::vector<float> im = render(settings(0, 0), source);
  EXPECT_EQ(source.count.load(), uint64_t(kSize * kSize));
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) ASSERT_FLOAT_EQ(im[(y * kSize + x) * 4], (x + 0.5f) * 100 + y + 0.5f);
}

TEST(ImageSampler, UniformLevelTwoAveragesSixteenStrata) {
  FunctionSource source(edge);
  std::vector<float> im = render(settings(2, 2), source);
  EXPECT_EQ(source.count.load(), uint64_t(16 * kSize * kSize));
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      float expected = 0;
      for (int k = 0; k < 16; ++k) expected += edge(x + (k % 4 + 0.5f) / 4, y + (k / 4 + 0.5f) / 4) / 16;
      ASSERT_FLOAT_EQ(im[(y * kSize + x) * 4], expected) << x << "," << y;
    }
}

// A lattice row wider than the sampler's trace chunk (65,536 points) reaches the source in
// pieces, so its per-ray buffers stay bounded, and the pixels are what one batch would give.
TEST(ImageSampler, AWideWindowReachesTheSourceInBoundedBatches) {
  struct LargestBatch : FunctionSource {
    using FunctionSource::FunctionSource;
    void sampleMany(int count, const float* xy, float* values, uint8_t* answered) override {
      int seen = largest.load();
      while (count > seen && !largest.compare_exchange_weak(seen, count)) {}
      SampleSource::sampleMany(count, xy, values, answered);
    }
    std::atomic<int> largest{0};
  } source([](float x, float) { return x / 4096; });
  const int width = 4200;  // 67,200 points a lattice row at level 4
  SamplingSettings s = settings(4, 4);
  s.x1 = width;
  s.y1 = 1;
  std::vector<float> pixels(size_t(width) * 4, -1.0f);
  tbb::task_arena arena(2);
  arena.execute([&] { sampleImage(s, source, pixels.data(), nullptr, width, nullptr); });
  EXPECT_EQ(source.count.load(), uint64_t(256) * width);
  EXPECT_GT(source.largest.load(), 60000);
  EXPECT_LE(source.largest.load(), 65536);
  for (int x = 0; x < width; ++x) ASSERT_NEAR(pixels[size_t(x) * 4], (x + 0.5f) / 4096, 1e-6f) << x;
}

// A straight edge cannot pass through a cell whose corners all lie on one side, so refining
// where corners differ finds every edge cell: adaptive -2..2 gives the uniform 16-sample image
// with a fraction of the samples.
TEST(ImageSampler, AdaptiveRefinementMatchesUniformSamplingAtAnEdge) {
  FunctionSource uniformSource(edge), adaptiveSource(edge);
  std::vector<float> uniform = render(settings(2, 2), uniformSource);
  std::vector<float> adaptive = render(settings(-2, 2), adaptiveSource);
  double squaredError = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      ASSERT_FLOAT_EQ(adaptive[(y * kSize + x) * 4], uniform[(y * kSize + x) * 4]) << x << "," << y;
      double e = adaptive[(y * kSize + x) * 4] - coverage(x, y);
      squaredError += e * e;
    }
  EXPECT_LT(std::sqrt(squaredError / (kSize * kSize)), 0.03);  // against the exact coverage
  EXPECT_LT(adaptiveSource.count.load(), uniformSource.count.load() / 3);
}

TEST(ImageSampler, FlatRegionsTakeOneSamplePerMinCell) {
  FunctionSource source([](float, float) { return 0.5f; });
  std::vector<float> im = render(settings(-2, 2), source);
  EXPECT_EQ(source.count.load(), uint64_t((kSize / 4 + 1) * (kSize / 4 + 1)));  // the corners of 4x4-pixel cells
  for (int i = 0; i < kSize * kSize; ++i) ASSERT_FLOAT_EQ(im[i * 4], 0.5f);
}

// Below the contrast the corners are interpolated bilinearly, which reproduces a linear ramp.
TEST(ImageSampler, InterpolationBelowTheContrastReproducesARamp) {
  auto ramp = [](float x, float y) { return 0.004f * x + 0.002f * y; };
  FunctionSource source(ramp);
  std::vector<float> im = render(settings(-2, 0), source);
  EXPECT_EQ(source.count.load(), uint64_t((kSize / 4 + 1) * (kSize / 4 + 1)));
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) ASSERT_NEAR(im[(y * kSize + x) * 4], ramp(x + 0.5f, y + 0.5f), 1e-6);
}

TEST(ImageSampler, ContrastDecidesWhereToRefine) {
  auto ramp = [](float x, float) { return 0.04f * x; };  // 0.16 across a 4-pixel cell
  FunctionSource coarse(ramp), fine(ramp);
  SamplingSettings loose = settings(-2, 0), tight = settings(-2, 0);
  for (float& c : loose.contrast) c = 0.2f;
  for (float& c : tight.contrast) c = 0.1f;
  render(loose, coarse);
  render(tight, fine);
  EXPECT_EQ(coarse.count.load(), uint64_t((kSize / 4 + 1) * (kSize / 4 + 1)));
  // Split once: the corners of 2-pixel cells differ by 0.08, within the contrast.
  EXPECT_EQ(fine.count.load(), uint64_t((kSize / 2 + 1) * (kSize / 2 + 1)));
}

// sandray's contrast growth: each level finer than `min` splits on the contrast times the
// growth as many times over. The ramp's corners differ by 0.16 across a 4-pixel cell and 0.08
// across a 2-pixel one, against a contrast of 0.05.
TEST(ImageSampler, ContrastGrowthRaisesTheContrastOfFinerLevels) {
  auto ramp = [](float x, float) { return 0.04f * x; };
  auto countFor = [&](float growth) {
    FunctionSource source(ramp);
    SamplingSettings s = settings(-2, 0);
    for (float& c : s.contrast) c = 0.05f;
    s.contrastGrowth = growth;
    render(s, source);
    return source.count.load();
  };
  const uint64_t everyPixel = uint64_t(kSize + 1) * (kSize + 1), everyOther = uint64_t(kSize / 2 + 1) * (kSize / 2 + 1);
  EXPECT_EQ(countFor(1), everyPixel);      // 0.08 > 0.05: the 2-pixel cells split too
  EXPECT_EQ(countFor(1.5f), everyPixel);   // 0.08 > 0.075
  EXPECT_EQ(countFor(2), everyOther);      // 0.08 < 0.1: they do not
  EXPECT_EQ(countFor(100), everyOther);    // the `min` cells still split on the contrast itself
}

// Two levels below `min` (8-pixel cells, 0.32 across; 4-pixel 0.16; 2-pixel 0.08, contrast
// 0.05): the growth compounds, contrast * g^k at the k-th finer level; below 1 it is taken as 1.
TEST(ImageSampler, ContrastGrowthCompoundsOverLevels) {
  auto ramp = [](float x, float) { return 0.04f * x; };
  auto countFor = [&](float growth, float contrast) {
    FunctionSource source(ramp);
    SamplingSettings s = settings(-3, 0);
    for (float& c : s.contrast) c = contrast;
    s.contrastGrowth = growth;
    render(s, source);
    return source.count.load();
  };
  auto lattice = [](int cellPixels) { return uint64_t(kSize / cellPixels + 1) * (kSize / cellPixels + 1); };
  EXPECT_EQ(countFor(1.2f, 0.05f), lattice(1));  // 0.08 > 0.05 * 1.44
  EXPECT_EQ(countFor(1.5f, 0.05f), lattice(2));  // 0.16 > 0.075, 0.08 < 0.1125
  EXPECT_EQ(countFor(3, 0.05f), lattice(2));     // 0.16 > 0.15, 0.08 < 0.45
  EXPECT_EQ(countFor(4, 0.05f), lattice(4));     // 0.16 < 0.2
  EXPECT_EQ(countFor(0.5f, 0.1f), lattice(2));   // as growth 1: 0.16 > 0.1, 0.08 < 0.1
  EXPECT_EQ(countFor(1, 0.1f), lattice(2));
}

// A neighbour's feature is followed only where it differs by the level's own contrast: pixel
// 0's corner catches a bright spot, and its cell's point on its right edge a faint bar (0.3)
// along the row. With mental ray's rule (contrast 0.1 at every level) pixel 1's cell follows
// it and finds it as uniform sampling does; with growth 5 it would need 0.5 and does not.
TEST(ImageSampler, ContrastGrowthAppliesToFollowingANeighboursFeature) {
  auto spotAndBar = [](float x, float y) {
    if (x < 0.3f && y < 0.7f) return 1.0f;
    return x < 20 && y > 0.55f && y < 0.7f ? 0.3f : 0.0f;
  };
  FunctionSource uniformSource(spotAndBar);
  const std::vector<float> uniform = render(settings(2, 2), uniformSource);
  auto pixelOne = [&](float growth, uint64_t& samples) {
    FunctionSource source(spotAndBar);
    SamplingSettings s = settings(-1, 2);
    s.contrastGrowth = growth;
    const float value = render(s, source)[4];
    samples = source.count.load();
    return value;
  };
  uint64_t followed = 0, notFollowed = 0;
  EXPECT_NEAR(uniform[4], 0.075f, 1e-6);  // one of the four rows of samples on the bar
  EXPECT_FLOAT_EQ(pixelOne(1, followed), uniform[4]);
  const float grown = pixelOne(5, notFollowed);
  EXPECT_GT(grown, 0.0f);  // the bar's points on the edge pixel 0's split cell traced
  EXPECT_LT(grown, 0.05f);
  EXPECT_LT(notFollowed, followed);
}

// The price of starting coarse: a line thinner than the min cell falls between its corners.
TEST(ImageSampler, ALineThinnerThanTheMinCellIsMissed) {
  auto line = [](float x, float) { return x > 9.3f && x < 9.5f ? 1.0f : 0.0f; };
  FunctionSource coarse(line), fine(line);
  std::vector<float> missed = render(settings(-2, 2), coarse);
  std::vector<float> found = render(settings(2, 2), fine);
  float missedSum = 0, foundSum = 0;
  for (int y = 0; y < kSize; ++y) {
    missedSum += missed[(y * kSize + 9) * 4];
    foundSum += found[(y * kSize + 9) * 4];
  }
  EXPECT_EQ(missedSum, 0.0f);
  EXPECT_NEAR(foundSum / kSize, 0.25f, 1e-6);  // one of the four sample columns lands on it
}

// A bar along the first cell row, between the rows of its cells' corners, which only the
// first cell's corner catches: each split cell's point on its right edge hits the bar, so the
// next cell splits too, along the whole bar.
TEST(ImageSampler, AFeatureANeighbourCaughtIsFollowedBetweenTheCorners) {
  auto bar = [](float x, float y) { return (x < 0.3f && y < 0.7f) || (x < 20 && y > 0.55f && y < 0.7f) ? 1.0f : 0.0f; };
  FunctionSource adaptiveSource(bar), uniformSource(bar);
  std::vector<float> adaptive = render(settings(0, 2), adaptiveSource);
  std::vector<float> uniform = render(settings(2, 2), uniformSource);
  for (int x = 1; x < 20; ++x) {
    // One of the four rows of samples of a pixel at level 2 lies on the bar.
    ASSERT_FLOAT_EQ(adaptive[x * 4], 0.25f) << "pixel " << x;
    ASSERT_FLOAT_EQ(adaptive[x * 4], uniform[x * 4]) << "pixel " << x;
  }
  for (int x = 21; x < kSize; ++x) ASSERT_FLOAT_EQ(adaptive[x * 4], 0.0f) << "pixel " << x;
  EXPECT_LT(adaptiveSource.count.load(), uniformSource.count.load() / 4);
}

TEST(ImageSampler, NegativeLevelsShareOneSampleAmongPixels) {
  FunctionSource source([](float x, float) { return x; });
  std::vector<float> im = render(settings(-1, -1), source);
  EXPECT_EQ(source.count.load(), uint64_t((kSize / 2 + 1) * (kSize / 2 + 1)));
  // Even pixels hold a sample at their centre, odd ones the mean of their neighbours: x + 0.5 either way.
  for (int x = 0; x < kSize; ++x) ASSERT_NEAR(im[x * 4], x + 0.5f, 1e-5);
}

TEST(ImageSampler, ImagesDoNotDependOnTheThreads) {
  SamplingSettings s = settings(-2, 2);
  s.jitter = 1;
  s.filter = PixelFilter::named("mitchell", nullptr);
  FunctionSource a(edge), b(edge);
  EXPECT_EQ(render(s, a, 1), render(s, b, 2));
  EXPECT_EQ(a.count.load(), b.count.load());
}

// Thin rings and the slanted edge: enough contrast at every scale for refinement to matter.
float ringsAndEdge(float x, float y) {
  const float r = std::hypot(x - 11.3f, y - 17.9f);
  return 0.6f * edge(x, y) + (std::fmod(r, 2.7f) < 0.4f ? 0.4f : 0.0f);
}

// A source whose answers take long in some rows: rows of cells finish in a different order
// on each run, and a row beside a slow one waits for it.
class UnevenSource : public FunctionSource {
 public:
  using FunctionSource::FunctionSource;
  bool sample(float x, float y, float values[]) override {
    if (int(y) % 7 == 3) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(20);
      while (std::chrono::steady_clock::now() < until) {
      }
    }
    return FunctionSource::sample(x, y, values);
  }
};

TEST(ImageSampler, RowsOfCellsFinishingInAnyOrderGiveTheSameImage) {
  // Cells of one pixel, refined three levels where thin rings cross them: a row's refinement
  // traces points on the edges it shares with the rows above and below.
  SamplingSettings s = settings(0, 3);
  s.contrast[0] = s.contrast[1] = s.contrast[2] = s.contrast[3] = 0.05f;
  FunctionSource alone(ringsAndEdge);
  const std::vector<float> expected = render(s, alone, 1);
  for (int run = 0; run < 4; ++run) {
    UnevenSource uneven(ringsAndEdge);
    EXPECT_EQ(render(s, uneven, 4), expected) << "run " << run;
    EXPECT_EQ(uneven.count.load(), alone.count.load()) << "run " << run;
  }
}

// Streamed with the least lattice it can do with (blocks given back and reused all the way
// down, and split cells' neighbours searched for instead of indexed), or band by band, on one
// thread or four whose rows finish in any order: the same image, depth and samples.
TEST(ImageSampler, StreamingWithTheLeastRoomOrBandByBandGivesTheSameImage) {
  struct Case {
    int minLevel, maxLevel;
    const char* filter;
    bool depth;
    int x0, y0, x1, y1;
    float growth;
  };
  // Uniform sampling (`2 2`) runs band by band whatever the settings: with the least room, in
  // bands of 8 rows whose blocks are reused.
  const Case cases[] = {{0, 3, "box", false, 0, 0, kSize, kSize, 1},  {1, 3, "box", true, 0, 0, kSize, kSize, 1},
                        {-1, 2, "box", false, 2, 3, 30, 30, 1},       {-1, 2, "mitchell", false, 0, 0, kSize, kSize, 1},
                        {-2, 1, "gauss", true, 1, 0, kSize, 29, 1},   {-3, 0, "box", false, 0, 0, kSize, kSize, 1},
                        {0, 3, "box", true, 0, 0, kSize, kSize, 4},   {-1, 2, "mitchell", false, 0, 0, kSize, kSize, 2},
                        {2, 2, "gauss", true, 0, 0, kSize, kSize, 1}};
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "samples " << c.minLevel << " " << c.maxLevel << ", " << c.filter << ", growth "
                                      << c.growth);
    SamplingSettings s = settings(c.minLevel, c.maxLevel);
    s.filter = PixelFilter::named(c.filter, nullptr);
    std::fill_n(s.contrast, 4, 0.05f);
    s.contrastGrowth = c.growth;
    s.x0 = c.x0, s.y0 = c.y0, s.x1 = c.x1, s.y1 = c.y1;
    auto image = [&](SamplingSettings with, SampleSource& source, int threads, std::vector<float>& depth) {
      std::vector<float> pixels(size_t(kSize) * kSize * 4, -1.0f);
      depth.assign(size_t(kSize) * kSize, -1.0f);
      tbb::task_arena arena(threads);
      arena.execute([&] { sampleImage(with, source, pixels.data(), c.depth ? depth.data() : nullptr, kSize, nullptr); });
      return pixels;
    };
    FunctionSource plain(ringsAndEdge);
    std::vector<float> expectedDepth, depth;
    const std::vector<float> expected = image(s, plain, 2, expectedDepth);
    SamplingSettings leastRoom = s, inBands = s;
    leastRoom.latticeBytes = 1;
    inBands.streamRows = false;
    if (c.depth) {
      // Without a depth image the lattice keeps no depth: the colours stay (within rounding
      // where a narrow filter then weighs unsplit cells' corners instead of their points).
      FunctionSource noDepth(ringsAndEdge);
      std::vector<float> colours(size_t(kSize) * kSize * 4, -1.0f);
      tbb::task_arena arena(2);
      arena.execute([&] { sampleImage(s, noDepth, colours.data(), nullptr, kSize, nullptr); });
      for (size_t i = 0; i < colours.size(); ++i) ASSERT_NEAR(colours[i], expected[i], 1e-6) << "float " << i;
    }
    for (const SamplingSettings& with : {leastRoom, inBands})
      for (int threads : {1, 4}) {
        SCOPED_TRACE(::testing::Message() << (with.streamRows ? "least room" : "in bands") << ", " << threads << " threads");
        UnevenSource uneven(ringsAndEdge);
        EXPECT_EQ(image(with, uneven, threads, depth), expected);
        EXPECT_EQ(depth, expectedDepth);
        EXPECT_EQ(uneven.count.load(), plain.count.load());
      }
  }
}

// The window rendered in bands of `height` rows by sampleWindowRows, into the same layout
// as render(): rgba, then the depth image (none when `depth` is null).
std::vector<float> renderInBands(const SamplingSettings& s, SampleSource& source, int height, std::vector<float>* depth) {
  std::vector<float> pixels(size_t(kSize) * kSize * 4, -1.0f);
  if (depth) depth->assign(size_t(kSize) * kSize, -1.0f);
  const int width = s.x1 - s.x0, rows = s.y1 - s.y0;
  for (int first = 0; first < rows; first += height) {
    const int last = std::min(rows, first + height);
    std::vector<float> rgba(size_t(width) * (last - first) * 4), z(size_t(width) * (last - first));
    sampleWindowRows(s, source, first, last, rgba.data(), depth ? z.data() : nullptr);
    for (int p = first; p < last; ++p) {
      const size_t at = size_t(s.y0 + p) * kSize + s.x0, from = size_t(p - first) * width;
      std::copy_n(&rgba[4 * from], 4 * width, &pixels[4 * at]);
      if (depth) std::copy_n(&z[from], width, &(*depth)[at]);
    }
  }
  return pixels;
}

TEST(ImageSampler, BandsRenderedApartGiveTheWholeImageBitForBit) {
  struct Case {
    int minLevel, maxLevel;
    const char* filter;
    float jitter, contrast;
    int x0, y0, x1, y1;
  };
  const Case cases[] = {{0, 0, "box", 0, 0.1f, 0, 0, kSize, kSize},        {1, 1, "gauss", 0, 0.1f, 0, 0, kSize, kSize},
                        {-2, 0, "mitchell", 1, 0.1f, 0, 0, kSize, kSize},  {-1, 2, "lanczos", 0, 0.05f, 0, 0, kSize, kSize},
                        {-3, -1, "triangle", 0, 0.1f, 0, 0, kSize, kSize}, {-2, 1, "gauss", 1, 0.02f, 3, 5, 29, 30},
                        {0, 3, "box", 0, 0.2f, 2, 1, 31, 27}};
  for (const Case& c : cases) {
    SamplingSettings s = settings(c.minLevel, c.maxLevel);
    s.filter = PixelFilter::named(c.filter, nullptr);
    s.jitter = c.jitter;
    std::fill_n(s.contrast, 4, c.contrast);
    s.x0 = c.x0, s.y0 = c.y0, s.x1 = c.x1, s.y1 = c.y1;
    FunctionSource whole(ringsAndEdge);
    std::vector<float> pixels(size_t(kSize) * kSize * 4, -1.0f), depth(size_t(kSize) * kSize, -1.0f);
    tbb::task_arena arena(2);
    arena.execute([&] { sampleImage(s, whole, pixels.data(), depth.data(), kSize, nullptr); });
    for (int height : {1, 3, 7, 13, 20}) {  // 20: more rows than a filtering task takes
      SCOPED_TRACE(::testing::Message() << "samples " << c.minLevel << " " << c.maxLevel << ", " << c.filter
                                        << ", bands of " << height << " rows");
      FunctionSource bands(ringsAndEdge);
      std::vector<float> bandDepth;
      EXPECT_EQ(renderInBands(s, bands, height, &bandDepth), pixels);
      EXPECT_EQ(bandDepth, depth);
      // Bands sample the rows their filter reaches and the cell rows beside them again,
      // except when both are the band's own rows.
      if (c.minLevel == c.maxLevel && c.minLevel >= 0 && std::string(c.filter) == "box")
        EXPECT_EQ(bands.count.load(), whole.count.load());
      else
        EXPECT_GE(bands.count.load(), whole.count.load());
    }
  }
}

// Without a depth image, a narrow filter weighs the corners of a pixel's unsplit cells instead
// of the points they would fill: the same sum, so the same image to within rounding, and bands
// rendered apart still give the whole image bit for bit.
TEST(ImageSampler, PixelsFilteredFromCornersEqualPixelsFilteredFromPoints) {
  struct Case {
    int minLevel, maxLevel;
    const char* filter;
    float contrast;
    int x0, y0, x1, y1;
    float filterSize = 0;  // 0: the filter's default
  };
  const Case cases[] = {{1, 3, "box", 0.2f, 0, 0, kSize, kSize},   {0, 2, "box", 0.1f, 0, 0, kSize, kSize},
                        {0, 3, "box", 0.05f, 2, 1, 31, 27},         {1, 2, "box", 100, 0, 0, kSize, kSize},
                        {0, 1, "triangle", 0.1f, 0, 0, kSize, kSize}, {-1, 2, "box", 0.1f, 0, 0, kSize, kSize},
                        {-2, 1, "box", 0.05f, 3, 5, 29, 30},          {-3, -1, "box", 0.1f, 1, 2, 31, 27},
                        {-2, 0, "box", 0.1f, 0, 0, kSize, kSize},
                        // Taps on the filter's zeros: the weights sum to nothing, and both paths
                        // must then keep the pixel's own point.
                        {0, 1, "lanczos", 0.1f, 0, 0, kSize, kSize, 1}, {-1, 1, "lanczos", 0.1f, 0, 0, kSize, kSize, 1}};
  // The rings split most cells; the edge over a gentle ramp leaves most of them whole, and
  // their corners unequal.
  auto edgeOnARamp = [](float x, float y) { return 0.5f * edge(x, y) + 0.003f * x + 0.002f * y; };
  for (float (*image)(float, float) : {+ringsAndEdge, +edgeOnARamp})
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "samples " << c.minLevel << " " << c.maxLevel << ", " << c.filter
                                      << (image == ringsAndEdge ? ", rings and the edge" : ", the edge on a ramp"));
    SamplingSettings s = settings(c.minLevel, c.maxLevel);
    s.filter = PixelFilter::named(c.filter, nullptr);
    if (c.filterSize > 0) s.filter.width = s.filter.height = c.filterSize;
    std::fill_n(s.contrast, 4, c.contrast);
    s.x0 = c.x0, s.y0 = c.y0, s.x1 = c.x1, s.y1 = c.y1;
    std::vector<float> fromPoints(size_t(kSize) * kSize * 4, -1.0f), fromCorners(fromPoints), depth(size_t(kSize) * kSize);
    FunctionSource a(image), b(image);
    tbb::task_arena arena(2);
    arena.execute([&] {
      sampleImage(s, a, fromPoints.data(), depth.data(), kSize, nullptr);
      sampleImage(s, b, fromCorners.data(), nullptr, kSize, nullptr);
    });
    EXPECT_EQ(a.count.load(), b.count.load());  // the same samples
    for (size_t i = 0; i < fromPoints.size(); ++i) ASSERT_NEAR(fromCorners[i], fromPoints[i], 1e-6) << "float " << i;
    for (int height : {1, 3, 20}) {
      FunctionSource bands(image);
      EXPECT_EQ(renderInBands(s, bands, height, nullptr), fromCorners) << "bands of " << height << " rows";
    }
  }
}

// The host's bound on a worker's deadline restarts: as many as the band reports rows of samples.
TEST(ImageSampler, ABandsRowsOfSamplesAreCountedAhead) {
  class CountingSource final : public SampleSource {
   public:
    bool sample(float x, float, float values[]) override {
      std::fill_n(values, kSampleValues, x > 10 ? 1.0f : 0.0f);
      return true;
    }
    void batchDone() override { ++batches; }
    int batches = 0;
  };
  const int levelPairs[][2] = {{0, 0}, {1, 1}, {-2, 0}, {0, 3}, {-3, 1}};
  for (const auto& levels : levelPairs)
    for (const char* filter : {"box", "gauss", "lanczos"})
      for (int first : {0, 5, 30})
        for (int height : {1, 2, 9}) {
          SamplingSettings s = settings(levels[0], levels[1]);
          s.filter = PixelFilter::named(filter, nullptr);
          const int last = std::min(kSize, first + height);
          CountingSource source;
          std::vector<float> rgba(size_t(kSize) * (last - first) * 4);
          sampleWindowRows(s, source, first, last, rgba.data(), nullptr);
          EXPECT_EQ(source.batches, sampleRowsOfBand(s, first, last))
              << "samples " << levels[0] << " " << levels[1] << ", " << filter << ", rows " << first << "-" << last;
          EXPECT_GT(source.batches, 0);
        }
}

TEST(ImageSampler, OnlyTheWindowIsRendered) {
  SamplingSettings s = settings(0, 0);
  s.x0 = 4, s.x1 = 10, s.y0 = 20, s.y1 = 21;
  FunctionSource source([](float, float) { return 2.0f; });
  std::vector<float> im = render(s, source);
  EXPECT_EQ(source.count.load(), 6u);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      ASSERT_EQ(im[(y * kSize + x) * 4], (y == 20 && x >= 4 && x < 10) ? 2.0f : -1.0f) << x << "," << y;
}

// A window's jittered samples are those the whole image takes at the same places, so with
// uniform sampling and the box filter its pixels are the whole image's.
TEST(ImageSampler, AWindowJittersItsSamplesAsTheWholeImageDoes) {
  for (int level : {0, 1, 2}) {
    SCOPED_TRACE(::testing::Message() << "samples " << level << " " << level);
    SamplingSettings s = settings(level, level);
    s.jitter = 1;
    FunctionSource a(ringsAndEdge), b(ringsAndEdge);
    std::vector<float> whole = render(s, a);
    s.x0 = 5, s.y0 = 3, s.x1 = 20, s.y1 = 17;
    std::vector<float> window = render(s, b);
    for (int y = s.y0; y < s.y1; ++y)
      for (int x = s.x0; x < s.x1; ++x)
        for (int k = 0; k < 4; ++k)
          ASSERT_EQ(window[(size_t(y) * kSize + x) * 4 + k], whole[(size_t(y) * kSize + x) * 4 + k]) << x << "," << y;
  }
}

// A pixel is the filter-weighted mean of the samples within the filter's reach, cut off at
// the window's edges: summed here point by point in two dimensions, against the sampler's
// two passes (along rows, then down columns) for filters wider than a pixel.
TEST(ImageSampler, APixelIsTheFilterWeightedMeanOfTheSamplesAroundIt) {
  auto smooth = [](float x, float y) { return 0.5f + 0.3f * std::sin(0.7f * x) * std::cos(0.45f * y) + 0.004f * x * y; };
  for (const char* name : {"box", "triangle", "gauss", "mitchell", "lanczos"}) {
    for (int level : {0, 1, 2}) {
      SCOPED_TRACE(::testing::Message() << name << ", level " << level);
      SamplingSettings s = settings(level, level);
      s.filter = PixelFilter::named(name, nullptr);
      FunctionSource source(smooth);
      std::vector<float> im = render(s, source);
      const int side = 1 << level;
      for (int py : {0, 1, 13, kSize - 1})
        for (int px : {0, 2, 17, kSize - 1}) {
          double sum = 0, weights = 0;
          for (int j = 0; j < kSize * side; ++j)
            for (int i = 0; i < kSize * side; ++i) {
              const float x = (i + 0.5f) / side, y = (j + 0.5f) / side;
              const double w = double(s.filter.weight1d(x - (px + 0.5f), s.filter.width)) *
                               s.filter.weight1d(y - (py + 0.5f), s.filter.height);
              sum += w * smooth(x, y);
              weights += w;
            }
          ASSERT_NEAR(im[(py * kSize + px) * 4], sum / weights, 2e-6) << "pixel " << px << "," << py;
        }
    }
  }
}

TEST(ImageSampler, WideFiltersBlurAStepSymmetrically) {
  SamplingSettings s = settings(0, 0);
  s.filter = PixelFilter::named("gauss", nullptr);  // width 3: a pixel and its neighbours
  FunctionSource source([](float x, float) { return x < 16 ? 0.0f : 1.0f; });
  std::vector<float> im = render(s, source);
  const int row = 10 * kSize;
  EXPECT_FLOAT_EQ(im[(row + 14) * 4], 0.0f);
  EXPECT_NEAR(im[(row + 15) * 4] + im[(row + 16) * 4], 1.0f, 1e-6);
  EXPECT_GT(im[(row + 15) * 4], 0.0f);
  EXPECT_FLOAT_EQ(im[(row + 17) * 4], 1.0f);
}

// A shader may run TBB loops of its own. While its thread waits for such a loop, TBB may hand
// it another task of the render's arena: another row of cells, whose sampling would reuse the
// thread's scratch buffers that the waiting row still holds. The sampler keeps a source's
// nested loops apart from its own rows, so a row's sampling is never entered again on the
// thread that is inside it, and the image is the one a plain source gives.
TEST(ImageSampler, ASourceRunningTbbLoopsOfItsOwnIsNotReenteredByOtherRows) {
  class NestedLoopSource final : public FunctionSource {
   public:
    using FunctionSource::FunctionSource;
    void sampleMany(int count, const float* xy, float* values, uint8_t* answered) override {
      thread_local int inside = 0;
      if (inside > 0) reentered = true;
      ++inside;
      // Each sample takes 5 us, so that other threads take parts of the loop and this one waits.
      tbb::parallel_for(0, count, [&](int k) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(5);
        while (std::chrono::steady_clock::now() < until) {}
        answered[k] = sample(xy[2 * k], xy[2 * k + 1], values + kSampleValues * k) ? 1 : 0;
      }, tbb::simple_partitioner());
      --inside;
    }
    std::atomic<bool> reentered{false};
  };
  auto rings = [](float x, float y) { return std::sin(0.05f * ((x - 9) * (x - 9) + (y - 20) * (y - 20))) > 0 ? 1.0f : 0.0f; };
  for (int level : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << "samples 0 " << level);
    SamplingSettings s = settings(0, level);
    FunctionSource plain(rings);
    const std::vector<float> expected = render(s, plain);
    NestedLoopSource nested(rings);
    // More threads than this machine's cores, so that a thread can be idle while two others
    // hold rows: the case in which a waiting thread is given another row.
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 8);
    for (int run = 0; run < 20; ++run) {
      ASSERT_EQ(render(s, nested, 8), expected) << "run " << run;
      ASSERT_FALSE(nested.reentered) << "run " << run;
    }
  }
}

}  // namespace
}  // namespace sandray::render
