// Camera rays, pixel filters and sample random numbers against closed forms; the progress
// bar; the per-thread vectors that share no cache line with anything else (their large blocks
// paged in ahead), and the large buffers mapped for huge pages.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "base/cache_line_allocator.h"
#include "base/huge_page_allocator.h"
#include "map_ahead_support.h"
#include "render/camera_model.h"
#include "render/pixel_filter.h"
#include "render/progress_bar.h"
#include "render/sample_pattern.h"

namespace sandray::render {
namespace {

CameraModel camera(CameraSettings s) {
  CameraModel c;
  const char* problem = nullptr;
  EXPECT_TRUE(c.configure(s, &problem)) << problem;
  return c;
}

TEST(CameraModel, CentreRayLooksDownMinusZ) {
  CameraSettings s;
  s.xResolution = 640;
  s.yResolution = 480;
  s.aspect = 640.0f / 480;
  Ray r = camera(s).primaryRay(320, 240);
  EXPECT_FLOAT_EQ(r.direction.z, -1.0f);
  EXPECT_FLOAT_EQ(r.origin.x, 0.0f);
}

TEST(CameraModel, EdgeRaysMatchTheFieldOfView) {
  CameraSettings s;
  s.focal = 50;
  s.aperture = 36;
  s.xResolution = 360;
  s.yResolution = 240;
  s.aspect = 1.5f;
  CameraModel c = camera(s);
  // The right edge of the image: tan(angle) = (aperture / 2) / focal.
  Ray right = c.primaryRay(360, 120);
  EXPECT_NEAR(right.direction.x / -right.direction.z, 18.0 / 50.0, 1e-6);
  // The top edge: the film is aperture / aspect high.
  Ray top = c.primaryRay(180, 240);
  EXPECT_NEAR(top.direction.y / -top.direction.z, 12.0 / 50.0, 1e-6);
  // Raster y grows upwards, as in mental ray.
  EXPECT_GT(top.direction.y, 0.0f);
}

TEST(CameraModel, OrthographicRaysAreParallelAndSpanTheAperture) {
  CameraSettings s;
  s.orthographic = true;
  s.aperture = 4;
  s.aspect = 2;
  s.xResolution = 200;
  s.yResolution = 100;
  CameraModel c = camera(s);
  Ray a = c.primaryRay(0, 0), b = c.primaryRay(200, 100);
  EXPECT_FLOAT_EQ(a.direction.z, -1.0f);
  EXPECT_FLOAT_EQ(b.direction.z, -1.0f);
  EXPECT_FLOAT_EQ(b.origin.x - a.origin.x, 4.0f);
  EXPECT_FLOAT_EQ(b.origin.y - a.origin.y, 2.0f);
}

TEST(CameraModel, TheInstanceTransformIsWorldToCamera) {
  CameraSettings s;
  // World-to-camera translates by -5 in z: the camera sits at z = +5 in world space.
  s.worldToCamera = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -5, 1};
  s.clipNear = 1;
  s.clipFar = 10;
  Ray r = camera(s).primaryRay(s.xResolution / 2.0f, s.yResolution / 2.0f);
  EXPECT_FLOAT_EQ(r.origin.z, 5.0f);
  EXPECT_FLOAT_EQ(r.tnear, 1.0f);
  EXPECT_FLOAT_EQ(r.tfar, 10.0f);
}

// mental ray's clip planes are distances along the view axis: an off-axis ray's tnear and
// tfar end on the planes z = -near and z = -far of camera space, whatever the camera's
// rotation and position.
TEST(CameraModel, ClipDistancesAreAlongTheViewAxis) {
  CameraSettings s;
  s.focal = 1.2f;
  s.aperture = 1.6f;
  s.aspect = 1.5f;
  s.xResolution = 300;
  s.yResolution = 200;
  s.clipNear = 0.5f;
  s.clipFar = 40;
  const float c = std::cos(0.4f), n = std::sin(0.4f);  // turned about y, then moved
  s.worldToCamera = {c, 0, n, 0, 0, 1, 0, 0, -n, 0, c, 0, 2, -1, -7, 1};
  CameraModel camera;
  ASSERT_TRUE(camera.configure(s, nullptr));
  for (float x : {0.0f, 37.5f, 300.0f})
    for (float y : {0.0f, 200.0f}) {
      Ray r = camera.primaryRay(x, y);
      for (float t : {r.tnear, r.tfar}) {
        const Vec3 world{r.origin.x + t * r.direction.x, r.origin.y + t * r.direction.y, r.origin.z + t * r.direction.z};
        const float depth = -transformPoint(s.worldToCamera, world).z;
        const float plane = t == r.tnear ? s.clipNear : s.clipFar;
        EXPECT_NEAR(depth, plane, 4e-6f * (plane + 10)) << x << " " << y;
      }
    }
}

TEST(CameraModel, BadSettingsAreRejected) {
  CameraSettings s;
  s.aperture = 0;
  CameraModel c;
  const char* problem = nullptr;
  EXPECT_FALSE(c.configure(s, &problem));
  EXPECT_STREQ(problem, "the aperture must be positive");
  CameraSettings t;
  t.worldToCamera = {};
  EXPECT_FALSE(c.configure(t, &problem));
  EXPECT_STREQ(problem, "the camera instance's transform is singular");
  CameraSettings huge;
  huge.xResolution = kMaxResolution + 1;
  EXPECT_FALSE(c.configure(huge, &problem));
  EXPECT_STREQ(problem, "the resolution may be at most 1048576 x 1048576");
  huge.xResolution = kMaxResolution;
  EXPECT_TRUE(c.configure(huge, &problem));
}

TEST(PixelFilter, BoxAndTriangleIntegrateToTheirAreas) {
  bool known = false;
  PixelFilter box = PixelFilter::named("box", &known);
  ASSERT_TRUE(known);
  PixelFilter tri = PixelFilter::named("triangle", &known);
  double sb = 0, st = 0, dx = 1e-4;
  for (double x = -3; x <= 3; x += dx) {
    sb += box.weight1d(static_cast<float>(x), box.width) * dx;
    st += tri.weight1d(static_cast<float>(x), tri.width) * dx;
  }
  EXPECT_NEAR(sb, 1.0, 1e-3);  // width 1
  EXPECT_NEAR(st, 1.0, 1e-3);  // width 2, peak 1: area 1
  PixelFilter::named("sinc", &known);
  EXPECT_FALSE(known);
}

TEST(PixelFilter, MitchellIsAPartitionOfUnity) {
  // With B + 2C = 1 the Mitchell-Netravali kernel sums to 1 over integer shifts.
  bool known = false;
  PixelFilter m = PixelFilter::named("mitchell", &known);
  for (float x = 0; x < 1; x += 0.05f) {
    double sum = 0;
    for (int k = -3; k <= 3; ++k) sum += m.weight1d(x - k, m.width);
    EXPECT_NEAR(sum, 1.0, 1e-5) << x;
  }
  EXPECT_NEAR(m.weight1d(0, 4), 8.0f / 9.0f, 1e-6);
}

TEST(PixelFilter, LanczosAndGaussShape) {
  bool known = false;
  PixelFilter l = PixelFilter::named("lanczos", &known);
  EXPECT_FLOAT_EQ(l.weight1d(0, l.width), 1.0f);
  EXPECT_NEAR(l.weight1d(1, l.width), 0.0f, 1e-6);  // zero at the first integer
  EXPECT_LT(l.weight1d(1.5f, l.width), 0.0f);       // the negative lobe
  PixelFilter g = PixelFilter::named("gauss", &known);
  EXPECT_FLOAT_EQ(g.weight1d(0, g.width), 1.0f);
  EXPECT_NEAR(g.weight1d(1.5f, g.width), 0.0f, 1e-6);  // reaches zero at the radius
  EXPECT_FLOAT_EQ(g.weight1d(0.7f, g.width), g.weight1d(-0.7f, g.width));
}

TEST(SamplePattern, RandomNumbersAreUniform) {
  double sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    float r = sampleRandom(i % 317, i / 317, static_cast<uint32_t>(i), 3);
    ASSERT_GE(r, 0.0f);
    ASSERT_LT(r, 1.0f);
    sum += r;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
}

TEST(ProgressBar, LinesShowThePercentageTheBarAndTheTimeLeft) {
  EXPECT_EQ(ProgressBar::line(0, 0), "render   0% [--------------------]");
  // A quarter done in 3 s leaves 9 s.
  EXPECT_EQ(ProgressBar::line(0.25, 3), "render  25% [#####---------------] 9.0 s left");
  EXPECT_EQ(ProgressBar::line(1, 7), "render 100% [####################] 0.0 s left");
  EXPECT_EQ(ProgressBar::line(2, 7), ProgressBar::line(1, 7));  // clamped
}

std::string drawnBy(bool enabled) {
  std::FILE* f = std::tmpfile();
  {
    ProgressBar bar(1000, enabled, f);
    std::thread other([&] { for (int i = 0; i < 500; ++i) bar.advance(); });
    for (int i = 0; i < 500; ++i) bar.advance();
    other.join();
    bar.finish();
  }
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text.push_back(char(c));
  std::fclose(f);
  return text;
}

TEST(ProgressBar, FinishesAtOneHundredPercentOnItsOwnLine) {
  std::string text = drawnBy(true);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.rfind("\rrender 100% [####################]"), std::string::npos) << text;
  EXPECT_EQ(drawnBy(false), "");  // not a terminal: silent
}

// The contract the render threads rely on: a block starts on a cache line and owns every
// line it touches, so blocks allocated one after another (as a thread's scratch vectors and
// the scene's small objects are) never share one.
TEST(CacheLineAllocator, BlocksStartOnALineAndShareNoLineWithOtherAllocations) {
  CacheLineAllocator<float> floats;
  struct Block {
    uintptr_t first, last;  // the first and last cache line it may touch, as the allocator rounds
  };
  std::vector<Block> blocks;
  std::vector<std::pair<float*, size_t>> live;
  std::vector<std::unique_ptr<char[]>> neighbours;  // plain allocations in between
  for (size_t n : {1, 3, 15, 16, 17, 100, 1000}) {
    float* p = floats.allocate(n);
    live.push_back({p, n});
    neighbours.push_back(std::make_unique<char[]>(24));
    const auto at = reinterpret_cast<uintptr_t>(p);
    EXPECT_EQ(at % kCacheLine, 0u) << n << " floats";
    const size_t bytes = (n * sizeof(float) + kCacheLine - 1) / kCacheLine * kCacheLine;
    blocks.push_back({at / kCacheLine, (at + bytes - 1) / kCacheLine});
    const auto neighbour = reinterpret_cast<uintptr_t>(neighbours.back().get()) / kCacheLine;
    for (const Block& b : blocks) EXPECT_FALSE(neighbour >= b.first && neighbour <= b.last);
  }
  for (size_t i = 0; i < blocks.size(); ++i)
    for (size_t j = i + 1; j < blocks.size(); ++j)
      EXPECT_TRUE(blocks[i].last < blocks[j].first || blocks[j].last < blocks[i].first);
  for (auto& [p, n] : live) floats.deallocate(p, n);
  PerThreadVector<int> scratch(5, 7);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(scratch.data()) % kCacheLine, 0u);
  EXPECT_EQ(scratch[4], 7);
}

// A large block's pages are in memory as it is handed out, before anything is written to
// them: 64 MB, more than the C library ever takes from its heap instead of mapping afresh
// (its threshold grows to 32 MB at most), so its pages cannot be left over from earlier blocks.
TEST(CacheLineAllocator, LargeBlocksArePagedInAhead) {
  if (!sandray::test::kernelMapsPagesAhead()) GTEST_SKIP() << "this kernel has no MADV_POPULATE_WRITE (Linux 5.14)";
  CacheLineAllocator<char> chars;
  constexpr size_t kBytes = size_t(64) << 20;
  const size_t kPage = size_t(sysconf(_SC_PAGESIZE));
  char* block = chars.allocate(kBytes);
  const uintptr_t first = reinterpret_cast<uintptr_t>(block) / kPage * kPage;
  const size_t pages = (reinterpret_cast<uintptr_t>(block) + kBytes + kPage - 1) / kPage - first / kPage;
  std::vector<unsigned char> resident(pages);
  ASSERT_EQ(mincore(reinterpret_cast<void*>(first), pages * kPage, resident.data()), 0);
  size_t in = 0;
  for (unsigned char r : resident) in += r & 1;
  EXPECT_EQ(in, pages);
  chars.deallocate(block, kBytes);
}

// Large blocks start on a huge-page boundary (so the kernel can back them with huge pages),
// hold what is written to every byte, and go back whole; small ones come from the heap.
TEST(HugePageAllocator, LargeBlocksAreMappedOnHugePageBoundariesAndSmallOnesAreNot) {
  HugePageAllocator<float> floats;
  constexpr size_t kLarge = (size_t(3) << 20) / sizeof(float) + 7;  // a little over 3 MB
  float* large = floats.allocate(kLarge);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(large) % HugePageAllocator<float>::kHugePage, 0u);
  for (size_t i = 0; i < kLarge; ++i) large[i] = float(i % 1000);
  EXPECT_EQ(large[kLarge - 1], float((kLarge - 1) % 1000));
  floats.deallocate(large, kLarge);
  float* small = floats.allocate(100);
  small[99] = 1.5f;
  EXPECT_EQ(small[99], 1.5f);
  floats.deallocate(small, 100);
  std::vector<float, HugePageAllocator<float>> lattice(kLarge, 0.0f);
  lattice.erase(lattice.begin(), lattice.begin() + 1000);  // as LatticeRows drops rows
  lattice.resize(2 * kLarge, 2.0f);                        // and grows into a new mapping
  EXPECT_EQ(lattice.front(), 0.0f);
  EXPECT_EQ(lattice.back(), 2.0f);
}

}  // namespace
}  // namespace sandray::render
