// The renderer against closed forms: which pixels a quad covers, what the shader
// sees, determinism, and that a second render rebuilds only what changed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>

#include <OpenImageIO/imageio.h>

#include "render/image_writer.h"
#include "render/renderer.h"
#include "sandbox/worker_pool.h"
#include "test_support.h"
#include "texture_file.h"

namespace sandray::test {
namespace {

const std::string kShaderDir = SANDRAY_TEST_SHADER_DIR;
const std::string kDeclarations = std::string(SANDRAY_TEST_SHADER_SOURCE) + "/test_shaders.mi";

// A session that finds the test shaders, with a renderer attached to its `render` command.
struct RenderSession {
  static SessionOptions withTestShaders() {
    SessionOptions o;
    o.libraryPaths = {kShaderDir};
    return o;
  }
  SceneRun run{withTestShaders()};
  render::Renderer renderer{run.session->shaders()};
  RenderSession() { run.session->builder().setRenderHandler(&renderer); }
};

struct RenderRun : RenderSession {
  explicit RenderRun(bool orthographic, const std::string& material = "\"t_const\" (\"value\" 1 0.5 0.25 1)") {
    run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n" +
              "options \"opt\" samples 0 0 end options\n"
              "camera \"cam\" " + std::string(orthographic ? "focal infinity aperture 8" : "focal 1 aperture 2") +
              " aspect 1 resolution 16 16 end camera\n"
              "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
              "material \"m\" " + material + " end material\n"
              "object \"quad\" group -3 -2 0 3 -2 0 3 2 0 -3 2 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
              "instance \"q\" \"quad\" material \"m\" transform 1 0 0 0 0 1 0 0 0 0 1 0 1 0 0 1 end instance\n"
              "instgroup \"root\" \"cam_i\" \"q\" end instgroup\n"
              "render \"root\" \"cam_i\" \"opt\"\n");
  }
  const float* pixel(int x, int y) const {
    const render::ImageBuffer& im = renderer.image();
    return &im.pixels[(size_t(y) * im.width + x) * 4];
  }
};

// The quad spans x in [-3, 3], y in [-2, 2] in object space; its instance moves it by -1 in x
// (world-to-local adds +1), so in world space it covers x in [-4, 2], y in [-2, 2] at z = 0.
bool insideQuad(float x, float y) { return x >= -4 && x <= 2 && y >= -2 && y <= 2; }

TEST(Renderer, OrthographicFootprintIsExact) {
  RenderRun r(true);
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  int covered = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      // Pixel centres: the aperture (8) spans the 16 pixels.
      float wx = (x + 0.5f - 8) * 0.5f, wy = (y + 0.5f - 8) * 0.5f;
      bool in = insideQuad(wx, wy);
      const float* p = r.pixel(x, y);
      EXPECT_FLOAT_EQ(p[3], in ? 1.0f : 0.0f) << x << "," << y;
      if (in) {
        ++covered;
        EXPECT_FLOAT_EQ(p[0], 1.0f);
        EXPECT_FLOAT_EQ(p[1], 0.5f);
        EXPECT_FLOAT_EQ(p[2], 0.25f);
      }
    }
  EXPECT_EQ(covered, 12 * 8);
}

TEST(Renderer, PerspectiveFootprintMatchesTheProjection) {
  RenderRun r(false);
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      // Film at distance 1 spans [-1, 1]; the quad plane is 5 away: world = film * 5.
      float fx = (x + 0.5f - 8) * 2 / 16, fy = (y + 0.5f - 8) * 2 / 16;
      EXPECT_FLOAT_EQ(r.pixel(x, y)[3], insideQuad(fx * 5, fy * 5) ? 1.0f : 0.0f) << x << "," << y;
    }
}

TEST(Renderer, ShadersSeeTheHitFacingTheRay) {
  RenderRun r(true, "\"t_uv\" ()");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  const float* centre = r.pixel(7, 8);
  EXPECT_FLOAT_EQ(centre[2], 1.0f);  // t_uv returns normal.z: +Z faces the camera at z = +5
  EXPECT_FLOAT_EQ(centre[3], 1.0f);  // and 1 for eye rays
}

TEST(Renderer, FaceCullsTheSideItNames) {
  RenderRun r(true);  // the quad's winding makes +Z, towards the camera, its front
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  EXPECT_FLOAT_EQ(r.pixel(7, 8)[3], 1.0f);
  r.run.text("options \"back\" samples 0 0 face back end options\nrender \"root\" \"cam_i\" \"back\"\n", "back.mi");
  EXPECT_FLOAT_EQ(r.pixel(7, 8)[3], 0.0f);  // only back faces are seen: the quad is gone
  r.run.text("options \"front\" samples 0 0 face front end options\nrender \"root\" \"cam_i\" \"front\"\n", "front.mi");
  EXPECT_FLOAT_EQ(r.pixel(7, 8)[3], 1.0f);
  // The instance's own `face` wins over the options'.
  r.run.text("incremental instance \"q\" \"quad\" material \"m\" face back\n"
              "  transform 1 0 0 0 0 1 0 0 0 0 1 0 1 0 0 1 end instance\n"
              "render \"root\" \"cam_i\" \"front\"\n", "instance.mi");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  EXPECT_FLOAT_EQ(r.pixel(7, 8)[3], 0.0f);
}

// The geometric normal goes through the instance transform: a quad wound to face +Y in its
// object space, turned by its instance to face +Z (the camera), is a front face.
TEST(Renderer, GeometricNormalsFollowTheInstanceTransform) {
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"front\" samples 0 0 face front end options\n"
                   "options \"back\" samples 0 0 face back end options\n"
                   "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 8 8 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
                   "material \"m\" \"t_uv\" () end material\n"
                   "object \"quad\" group -3 0 2 3 0 2 3 0 -2 -3 0 -2 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                   "instance \"q\" \"quad\" material \"m\" transform 1 0 0 0 0 0 -1 0 0 1 0 0 0 0 0 1 end instance\n"
                   "instgroup \"root\" \"cam_i\" \"q\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"front\"\n");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  const render::PixelVector& im = session.renderer.image().pixels;
  EXPECT_FLOAT_EQ(im[(4 * 8 + 4) * 4 + 3], 1.0f);  // seen from the front
  EXPECT_FLOAT_EQ(im[(4 * 8 + 4) * 4 + 2], 1.0f);  // normal.z, facing the camera
  session.run.text("render \"root\" \"cam_i\" \"back\"\n", "back.mi");
  EXPECT_FLOAT_EQ(session.renderer.image().pixels[(4 * 8 + 4) * 4 + 3], 0.0f);  // culled
}

TEST(Renderer, RendersAreDeterministicAndIncremental) {
  RenderRun r(false);
  render::PixelVector first = r.renderer.image().pixels;
  EXPECT_EQ(r.renderer.statistics().meshesBuilt, 1u);
  r.run.text("render \"root\" \"cam_i\" \"opt\"\n", "again.mi");
  EXPECT_EQ(r.renderer.statistics().meshesBuilt, 0u);  // nothing changed: the BVH is reused
  EXPECT_EQ(r.renderer.image().pixels, first);
  r.run.text("touch \"quad\"\nrender \"root\" \"cam_i\" \"opt\"\n", "touched.mi");
  EXPECT_EQ(r.renderer.statistics().meshesBuilt, 1u);
  EXPECT_EQ(r.renderer.image().pixels, first);
}

// `samples -2 2` refines only the cells an edge of the quad crosses: the same image as 16
// samples everywhere, from far fewer eye rays.
TEST(Renderer, AdaptiveSamplingRefinesOnlyWhereTheContrastIs) {
  RenderRun r(false);
  r.run.text("options \"uniform\" samples 2 2 end options\nrender \"root\" \"cam_i\" \"uniform\"\n", "uniform.mi");
  render::PixelVector uniform = r.renderer.image().pixels;
  uint64_t uniformRays = r.renderer.statistics().eyeRays;
  EXPECT_EQ(uniformRays, 16u * 16 * 16);
  r.run.text("options \"adaptive\" samples -2 2 contrast 0.1 0.1 0.1 0.1 end options\n"
             "render \"root\" \"cam_i\" \"adaptive\"\n", "adaptive.mi");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  EXPECT_EQ(r.renderer.image().pixels, uniform);
  EXPECT_LT(r.renderer.statistics().eyeRays, uniformRays / 2);
}

// Light lists: a shader's own (inclusive, exclusive) and the instances' light linking, which
// an instance of a group passes on to what the group holds; light origins by mi_query and
// mi_light_info.
TEST(Renderer, LightListsAndLightQueries) {
  RenderSession session;
  SceneRun& run = session.run;
  std::string lights;
  for (int i : {1, 2, 4})
    lights += "light \"l" + std::to_string(i) + "\" \"t_point_light\" (\"color\" 1 1 1) origin " + std::to_string(i) +
              " 0 0 end light\ninstance \"l" + std::to_string(i) + "_i\" \"l" + std::to_string(i) + "\" end instance\n";
  auto quad = [](const std::string& name, const std::string& material, int x, const std::string& extra) {
    return "instance \"" + name + "\" \"quad\" material \"" + material + "\" " + extra + " transform 1 0 0 0 0 1 0 0 0 0 1 0 " +
           std::to_string(-x) + " 0 0 1 end instance\n";
  };
  run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n" + lights +
           "options \"opt\" samples 0 0 end options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 16 16 end camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
           "material \"linked\" \"t_lights\" (\"mode\" 4) end material\n"
           "material \"allbut\" \"t_lights\" (\"mode\" 2, \"lights\" [\"l2_i\"]) end material\n"
           "object \"quad\" group -1 -1 0 1 -1 0 1 1 0 -1 1 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n" +
           quad("a", "linked", -3, "light [\"l1_i\", \"l4_i\"]") + quad("b", "linked", 0, "") +
           "instgroup \"bgroup\" \"b\" end instgroup\n"
           "instance \"bg\" \"bgroup\" light \"exclusive\" [\"l1_i\"] transform 1 0 0 0 0 1 0 0 0 0 1 0 1 0 0 1 end instance\n" +
           quad("c", "linked", 1, "") + quad("d", "allbut", 3, "") +
           "instgroup \"root\" \"cam_i\" \"l1_i\" \"l2_i\" \"l4_i\" \"a\" \"bg\" \"c\" \"d\" end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(run.errors().empty()) << run.errors().front();
  auto at = [&](int x) { return &session.renderer.image().pixels[(size_t(8) * 16 + x) * 4]; };
  struct Expect { int px; float count, originSum; };
  // a: its own list (l1, l4); b: the group instance's exclusive list (l2, l4);
  // c: no list, all three; d: the shader's exclusive list of l2 (l1, l4).
  for (Expect e : {Expect{2, 2, 5}, Expect{6, 2, 6}, Expect{10, 3, 7}, Expect{14, 2, 5}}) {
    EXPECT_FLOAT_EQ(at(e.px)[0], e.count) << e.px;
    EXPECT_FLOAT_EQ(at(e.px)[1], e.originSum) << e.px;
    EXPECT_FLOAT_EQ(at(e.px)[2], e.originSum) << e.px;
    EXPECT_FLOAT_EQ(at(e.px)[3], 3.0f) << e.px;  // miQ_NUM_GLOBAL_LIGHTS
  }
}

// -contrast, -jitter and -filter win over the options: a contrast of 1 refines nothing (only
// the corners of the 4x4-pixel cells are traced), and a triangle filter blends the pixels beside
// the edge at x = 8 that the options' box filter keeps apart. The edge lies at pixel x
// 8 + 2 `edgeX`.
std::vector<float> renderHalfPlane(const std::string& options, const render::RenderOverrides& overrides,
                                   uint64_t* eyeRays, float edgeX = 0, std::vector<std::string>* warnings = nullptr) {
  const std::string x = std::to_string(edgeX);
  RenderSession session;
  session.renderer.setOverrides(overrides);
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" " + options + " end options\n"
                   "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 16 16 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
                   "material \"m\" \"t_const\" (\"value\" 1 1 1 1) end material\n"
                   "object \"half\" group " + x + " -9 0 9 -9 0 9 9 0 " + x +
                   " 9 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                   "instance \"h\" \"half\" material \"m\" end instance\n"
                   "instgroup \"root\" \"cam_i\" \"h\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n");
  EXPECT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  if (eyeRays) *eyeRays = session.renderer.statistics().eyeRays;
  if (warnings) *warnings = session.run.warnings();
  return {session.renderer.image().pixels.begin(), session.renderer.image().pixels.end()};
}

TEST(Renderer, ContrastAndFilterOverridesWinOverTheOptions) {
  render::RenderOverrides contrast;
  contrast.contrast = true;
  for (float& c : contrast.contrastValues) c = 1;
  uint64_t eyeRays = 0;
  renderHalfPlane("samples -2 0 contrast 0.1 0.1 0.1 0.1", contrast, &eyeRays);
  EXPECT_EQ(eyeRays, 5u * 5u);
  render::RenderOverrides filter;
  filter.filterName = "triangle";
  filter.filterWidth = filter.filterHeight = 3;
  std::vector<float> box = renderHalfPlane("samples 0 0 filter box", {}, nullptr);
  std::vector<float> triangle = renderHalfPlane("samples 0 0 filter box", filter, nullptr);
  EXPECT_FLOAT_EQ(box[(8 * 16 + 7) * 4], 0.0f);
  EXPECT_GT(triangle[(8 * 16 + 7) * 4], 0.0f);
  EXPECT_LT(triangle[(8 * 16 + 7) * 4], 0.5f);
}

// The options' `contrast growth` (sandray's own) and -contrast_growth over it: a growth of 16
// keeps the 2-pixel cells beside the edge from splitting at contrast 0.1 (they would need a
// difference of 1.6), so fewer eye rays than mental ray's rule; one below 1 is refused with a
// warning at the statement (what the sampler then does is ContrastGrowthCompoundsOverLevels').
TEST(Renderer, ContrastGrowthComesFromTheOptionsOrTheCommandLine) {
  uint64_t plain = 0, grown = 0, fromCommandLine = 0;
  renderHalfPlane("samples -2 0 contrast 0.1 0.1 0.1 0.1", {}, &plain, 0.1f);
  renderHalfPlane("samples -2 0 contrast 0.1 0.1 0.1 0.1 contrast growth 16", {}, &grown, 0.1f);
  render::RenderOverrides growth;
  growth.contrastGrowth = true;
  growth.contrastGrowthFactor = 16;
  renderHalfPlane("samples -2 0 contrast 0.1 0.1 0.1 0.1 contrast growth 1", growth, &fromCommandLine, 0.1f);
  EXPECT_LT(grown, plain);
  EXPECT_EQ(fromCommandLine, grown);

  std::vector<std::string> warnings;
  renderHalfPlane("samples -2 0\n  contrast growth 0.5", {}, nullptr, 0.1f, &warnings);
  bool warned = false;
  for (const std::string& w : warnings)
    warned |= w.find("t.mi:4:3: contrast growth takes a number of at least 1") != std::string::npos;
  EXPECT_TRUE(warned);
}

// -window renders only its pixels, and those as the whole image has them.
TEST(Renderer, WindowOverrideRendersOnlyItsPixels) {
  const std::vector<float> whole = renderHalfPlane("samples 0 1", {}, nullptr, 0.1f);
  render::RenderOverrides window;
  window.window = true;
  window.windowXl = 5, window.windowYl = 3, window.windowXh = 12, window.windowYh = 40;  // past the image: cut at 16
  const std::vector<float> part = renderHalfPlane("samples 0 1", window, nullptr, 0.1f);
  int inside = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int k = 0; k < 4; ++k) {
        const size_t i = (size_t(y) * 16 + x) * 4 + k;
        if (x >= 5 && x < 12 && y >= 3) {
          ASSERT_EQ(part[i], whole[i]) << x << "," << y;
          inside += k == 3 && part[i] > 0;
        } else {
          ASSERT_EQ(part[i], 0.0f) << x << "," << y;
        }
      }
  EXPECT_GT(inside, 0);
}

TEST(Renderer, JitterOverrideWinsOverTheOptions) {
  // The edge at pixel x 8.2: one sample a pixel at the centre always sees pixel 8 covered;
  // jittered by up to half a pixel, some rows' samples fall left of the edge.
  std::vector<float> still = renderHalfPlane("samples 0 0", {}, nullptr, 0.1f);
  std::vector<float> fromOptions = renderHalfPlane("samples 0 0 jitter 1", {}, nullptr, 0.1f);
  render::RenderOverrides jitter;
  jitter.jitter = true;
  jitter.jitterAmount = 1;
  std::vector<float> fromCommandLine = renderHalfPlane("samples 0 0 jitter 0", jitter, nullptr, 0.1f);
  int uncovered = 0;
  for (int y = 0; y < 16; ++y) {
    EXPECT_EQ(still[(size_t(y) * 16 + 8) * 4], 1.0f) << y;
    uncovered += fromOptions[(size_t(y) * 16 + 8) * 4] == 0.0f;
  }
  EXPECT_GT(uncovered, 0);
  EXPECT_LT(uncovered, 16);
  EXPECT_EQ(fromCommandLine, fromOptions);
  jitter.jitterAmount = 0;
  EXPECT_EQ(renderHalfPlane("samples 0 0 jitter 1", jitter, nullptr, 0.1f), still);
}

// The `z` output: depth along the view axis, so a plane facing a perspective camera 5 units
// away has depth 5 in every pixel that sees it (whatever the ray's angle), 0 elsewhere.
TEST(Renderer, DepthOutputHoldsTheViewAxisDistance) {
  std::string path = "/tmp/sandray_depth_" + std::to_string(::getpid()) + ".exr";
  RenderRun r(false);
  r.run.text("incremental camera \"cam\" focal 1 aperture 2 aspect 1 resolution 16 16 output \"z\" \"exr\" \"" + path +
             "\" end camera\nrender \"root\" \"cam_i\" \"opt\"\n", "z.mi");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  const render::ImageBuffer& z = r.renderer.depth();
  int seen = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      float alpha = r.pixel(x, y)[3], depth = z.pixels[size_t(y) * 16 + x];
      if (alpha > 0) {
        ++seen;
        EXPECT_NEAR(depth, 5.0f, 1e-5) << x << "," << y;
      } else {
        EXPECT_EQ(depth, 0.0f) << x << "," << y;
      }
    }
  EXPECT_GT(seen, 0);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << OIIO::geterror();
  EXPECT_EQ(in->spec().nchannels, 1);
  std::vector<float> file(16 * 16);
  in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, file.data());
  in->close();
  EXPECT_NEAR(file[size_t(15 - 8) * 16 + 8], 5.0f, 1e-5);  // the file's first row is the top
  std::remove(path.c_str());
}

// Every texture space, bump bases and surface derivatives reach the state (vectors through
// the instance transform, here a scale by 2), with the object's label; a trilist's second
// 2D space and its triangle labels too.
TEST(Renderer, StatesCarryEveryTextureSpaceDerivativesAndLabels) {
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" samples 0 0 end options\n"
                   "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 8 8 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
                   "material \"m\" \"t_spaces\" () end material\n"
                   "object \"quad\" tag 42 group -1 -1 0 1 -1 0 1 1 0 -1 1 0  0.25 0 0 0.75 0 0 2 0 0 0 3 0 5 0 0 0 5 0\n"
                   "  v 0 d 8 9 t 4 t 5 6 7 v 1 d 8 9 t 4 t 5 6 7 v 2 d 8 9 t 4 t 5 6 7 v 3 d 8 9 t 4 t 5 6 7\n"
                   "  c 0 1 2 3 end group end object\n"
                   "object \"tri\" trilist vertex 3 p t 2 2 triangle 1\n"
                   "  0 0 0 0 0 0.6 0.6  2 0 0 0 0 0.6 0.6  0 2 0 0 0 0.6 0.6\n  7 0 1 2\n"
                   "  end trilist end object\n"
                   "instance \"q\" \"quad\" material \"m\" transform 0.5 0 0 0 0 0.5 0 0 0 0 0.5 0 1 0 0 1 end instance\n"
                   "instance \"t\" \"tri\" material \"m\" transform 1 0 0 0 0 1 0 0 0 0 1 0 -1 1 0 1 end instance\n"
                   "instgroup \"root\" \"cam_i\" \"q\" \"t\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  const render::PixelVector& im = session.renderer.image().pixels;
  const float* quad = &im[(size_t(4) * 8 + 1) * 4];  // world (-2.5, 0.5): the quad spans [-4, 0] x [-2, 2]
  EXPECT_FLOAT_EQ(quad[0], 0.75f);
  EXPECT_FLOAT_EQ(quad[1], 4.0f);
  EXPECT_FLOAT_EQ(quad[2], 10.0f);
  EXPECT_FLOAT_EQ(quad[3], 42.0f);
  const float* tri = &im[(size_t(3) * 8 + 5) * 4];  // world (1.5, -0.5): the triangle spans (1, -1) (3, -1) (1, 1)
  EXPECT_FLOAT_EQ(tri[0], 0.6f);
  EXPECT_FLOAT_EQ(tri[1], -1.0f);  // no bump basis
  EXPECT_FLOAT_EQ(tri[2], -1.0f);  // no derivatives
  EXPECT_FLOAT_EQ(tri[3], 7.0f);   // the triangle's label
  // mi_tri_vectors: the quad point (-0.25, 0.25) in object space lies in its second triangle,
  // vertices 0 2 3 (x -1, 1, -1); mi_luminance with the default weights.
  session.run.text("incremental material \"m\" \"t_trivec\" () end material\nrender \"root\" \"cam_i\" \"opt\"\n", "tv.mi");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  const float* vectors = &session.renderer.image().pixels[(size_t(4) * 8 + 1) * 4];
  EXPECT_FLOAT_EQ(vectors[0], -1.0f);
  EXPECT_FLOAT_EQ(vectors[1], 2.25f);
  EXPECT_FLOAT_EQ(vectors[2], 0.299f);
  // The quad has two derivatives (dP/du, dP/dv); the three a state can hold past them read as
  // zero (mib_texture_vector's select -7 to -9 reads them).
  session.run.text("incremental material \"m\" \"t_derivs\" () end material\nrender \"root\" \"cam_i\" \"opt\"\n", "td.mi");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  const float* derivs = &session.renderer.image().pixels[(size_t(4) * 8 + 1) * 4];
  EXPECT_FLOAT_EQ(derivs[0], 0.0f);
  EXPECT_FLOAT_EQ(derivs[1], 10.0f);  // vector 9 (0 5 0) through the instance's scale by 2
}

TEST(Renderer, CameraOutputsAreWritten) {
  std::string path = "/tmp/sandray_render_" + std::to_string(::getpid()) + ".exr";
  RenderSession session;
  SceneRun& run = session.run;
  run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\noptions \"opt\" end options\n"
           "camera \"cam\" output \"rgba_fp\" \"exr\" \"" + path + "\" resolution 4 4 aperture 1 aspect 1 focal 1 end camera\n"
           "instance \"cam_i\" \"cam\" end instance\ninstgroup \"root\" \"cam_i\" end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n");
  EXPECT_TRUE(run.errors().empty()) << run.errors().front();
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  std::remove(path.c_str());
}

// A Lambert plane under a point light h = 2 above (0, 0) in world space: with mental ray's
// point light (no distance falloff) a point (x, y, 0) receives diffuse * color * cos(theta),
// cos(theta) = h / sqrt(x^2 + y^2 + h^2).
struct LitRun : RenderSession {
  static constexpr const char* kPointLight = "origin 0 0 0";
  explicit LitRun(const std::string& extra, const std::string& lightPlacement = kPointLight) {
    run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n" +
              "options \"opt\" samples 0 0 end options\n"
              "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 32 32 end camera\n"
              "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
              "light \"l\" \"t_point_light\" (\"color\" 0.8 0.6 0.4, \"shadow\" on) " + lightPlacement + " end light\n"
              // world-to-local moves by -2 in z: the light sits at z = +2
              "instance \"l_i\" \"l\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
              "material \"m\" \"t_lambert\" (\"diffuse\" 0.5 1 0.25, \"lights\" [\"l_i\"]) end material\n"
              "object \"plane\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
              "instance \"p\" \"plane\" material \"m\" end instance\n" + extra +
              "render \"root\" \"cam_i\" \"opt\"\n");
  }
  const float* pixel(int x, int y) const { return &renderer.image().pixels[(size_t(y) * 32 + x) * 4]; }
};

TEST(Renderer, LambertUnderAPointLightMatchesTheClosedForm) {
  LitRun r("instgroup \"root\" \"cam_i\" \"l_i\" \"p\" end instgroup\n");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  double worst = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      double wx = (x + 0.5 - 16) * 0.25, wy = (y + 0.5 - 16) * 0.25, h = 2;
      double cosTheta = h / std::sqrt(wx * wx + wy * wy + h * h);
      const float* p = r.pixel(x, y);
      double expected[3] = {0.5 * 0.8 * cosTheta, 1.0 * 0.6 * cosTheta, 0.25 * 0.4 * cosTheta};
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(p[k] - expected[k]) / expected[k]);
    }
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(r.renderer.statistics().shadowRays, 32u * 32u);
}

// Verbosity 4 adds one statistics line per render; the default level (3) does not.
std::vector<std::string> statisticsLines(const SceneRun& run) {
  std::vector<std::string> lines;
  for (const Diagnostic& d : run.sink.all)
    if (d.text.rfind("statistics:", 0) == 0) lines.push_back(d.text);
  return lines;
}

TEST(Renderer, VerbosityFourReportsRenderStatistics) {
  LitRun quiet("instgroup \"root\" \"cam_i\" \"l_i\" \"p\" end instgroup\n");
  EXPECT_TRUE(statisticsLines(quiet.run).empty());
  LitRun r("instgroup \"root\" \"cam_i\" \"l_i\" \"p\" end instgroup\nverbose 4\n");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  std::vector<std::string> lines = statisticsLines(r.run);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("1024 eye rays, 1024 shadow rays, 0 secondary rays"), std::string::npos) << lines[0];
  for (const char* phase : {"s reading the scene", "s compiling", "s building BVHs", "s rendering", "s writing output", "peak memory"})
    EXPECT_NE(lines[0].find(phase), std::string::npos) << phase;
}

TEST(Renderer, ShadowShadersFilterTheLight) {
  // The blocker's material has a shadow shader passing half the red, a quarter of the rest.
  LitRun r("material \"glass\" \"t_const\" (\"value\" 0 0 0 1) shadow \"t_tint_shadow\" (\"tint\" 0.5 0.25 0.25) end material\n"
           "object \"blocker\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"b\" \"blocker\" material \"glass\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" \"b\" end instgroup\n");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  // Pixel (13, 13): world (-0.625, -0.625) is in the shadow ring, outside the blocker itself.
  double wx = (13 + 0.5 - 16) * 0.25, wy = wx, h = 2;
  double cosTheta = h / std::sqrt(wx * wx + wy * wy + h * h);
  const float* p = r.pixel(13, 13);
  EXPECT_NEAR(p[0], 0.5 * 0.8 * cosTheta * 0.5, 1e-5);
  EXPECT_NEAR(p[1], 1.0 * 0.6 * cosTheta * 0.25, 1e-5);
}

TEST(Renderer, ImagesDoNotDependOnTheNumberOfThreads) {
  LitRun one("instgroup \"root\" \"cam_i\" \"l_i\" \"p\" end instgroup\n");
  one.renderer.setThreads(1);
  one.run.text("render \"root\" \"cam_i\" \"opt\"\n", "one.mi");
  render::PixelVector single = one.renderer.image().pixels;
  one.renderer.setThreads(2);
  one.run.text("render \"root\" \"cam_i\" \"opt\"\n", "two.mi");
  EXPECT_EQ(one.renderer.image().pixels, single);
  EXPECT_TRUE(one.run.errors().empty());
}

TEST(Renderer, OccludersCastShadows) {
  // A 1x1 square at z = 1 between the light (z = 2) and the plane: its shadow on the plane
  // is the 2x2 square around the origin (twice as far from the light).
  LitRun r("object \"blocker\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"b\" \"blocker\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" \"b\" end instgroup\n");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      double wx = (x + 0.5 - 16) * 0.25, wy = (y + 0.5 - 16) * 0.25;
      bool underBlocker = std::fabs(wx) < 0.5 && std::fabs(wy) < 0.5;  // seen: the blocker itself (no material)
      bool inShadow = std::fabs(wx) < 1 && std::fabs(wy) < 1;
      const float* p = r.pixel(x, y);
      if (underBlocker) {
        EXPECT_FLOAT_EQ(p[3], 0.0f);  // the blocker has no material: nothing is shaded
      } else if (inShadow) {
        EXPECT_FLOAT_EQ(p[0], 0.0f) << x << "," << y;
      } else {
        EXPECT_GT(p[0], 0.0f) << x << "," << y;
      }
    }
}

// The blocker's front faces +Z, away from the plane: shadow rays meet its back. `face front`
// on the blocker lets the light through, `face back` hides it from the eye but keeps the
// shadow, and `shadow off` turns every shadow off.
TEST(Renderer, ShadowRaysHonourFaceCullingAndShadowOff) {
  auto blocker = [](const std::string& face) {
    return "object \"blocker\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"b\" \"blocker\" " + face + " transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" \"b\" end instgroup\n";
  };
  const int shadowed = 13, under = 16;  // a pixel in the shadow beside the blocker, one under it
  LitRun front(blocker("face front"));
  ASSERT_TRUE(front.run.errors().empty()) << front.run.errors().front();
  EXPECT_GT(front.pixel(shadowed, 16)[0], 0.0f);
  EXPECT_FLOAT_EQ(front.pixel(under, 16)[3], 0.0f);  // the eye still sees the blocker's front
  LitRun back(blocker("face back"));
  EXPECT_FLOAT_EQ(back.pixel(shadowed, 16)[0], 0.0f);
  EXPECT_FLOAT_EQ(back.pixel(under, 16)[3], 1.0f);  // the plane, seen through the culled blocker
  EXPECT_FLOAT_EQ(back.pixel(under, 16)[0], 0.0f);  // and in its shadow
  back.run.text("options \"noshadow\" samples 0 0 shadow off end options\nrender \"root\" \"cam_i\" \"noshadow\"\n", "off.mi");
  ASSERT_TRUE(back.run.errors().empty()) << back.run.errors().front();
  EXPECT_GT(back.pixel(shadowed, 16)[0], 0.0f);
  EXPECT_GT(back.pixel(under, 16)[0], 0.0f);
}

// mi_trace_probe finds the plane behind a quad without shading it; mi_trace_continue shades
// it as the same eye ray (t_uv's alpha is 1 for eye rays), mi_trace_transparent as a
// transparency ray.
TEST(Renderer, ProbeAndContinueRays) {
  auto scene = [](const std::string& front) {
    return "object \"near\" group -1 -1 0 1 -1 0 1 1 0 -1 1 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "material \"front\" " + front + " end material\n"
           "material \"behind\" \"t_uv\" () end material\n"
           "instance \"n\" \"near\" material \"front\" end instance\n"
           "instance \"far\" \"plane\" material \"behind\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 3 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"n\" \"far\" end instgroup\n";
  };
  LitRun probe(scene("\"t_probe\" ()"));
  ASSERT_TRUE(probe.run.errors().empty()) << probe.run.errors().front();
  EXPECT_FLOAT_EQ(probe.pixel(16, 16)[1], 1.0f);            // something was hit
  EXPECT_NEAR(probe.pixel(16, 16)[0], 3.0f - 0.001f, 1e-4);  // 3 units on, from 0.001 past the quad
  LitRun continued(scene("\"t_continue\" (\"transparent\" off)"));
  EXPECT_FLOAT_EQ(continued.pixel(16, 16)[3], 1.0f);
  LitRun transparent(scene("\"t_continue\" (\"transparent\" on)"));
  EXPECT_FLOAT_EQ(transparent.pixel(16, 16)[3], 0.0f);
  EXPECT_FLOAT_EQ(transparent.pixel(16, 16)[2], 1.0f);  // it did reach the plane (normal.z)
}

// Volumes. The camera's volume fogs eye rays by their length (rays to infinity: fully) and
// the light by its distance; the result is the closed form lambert * (1 - dl/max) * (1 - de/max)
// with black fog, once per light ray or (`shadow segments`) per shadow-ray segment.
std::string foggyScene(const std::string& shadowMode, const std::string& fog) {
  return "link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
         "options \"opt\" samples 0 0 shadow " + shadowMode + " end options\n"
         "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 32 32 volume \"t_fog\" (" + fog + ") end camera\n"
         "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
         "light \"l\" \"t_point_light\" (\"color\" 1 1 1, \"shadow\" on) origin 0 0 0 end light\n"
         "instance \"l_i\" \"l\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
         "material \"m\" \"t_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"l_i\"]) end material\n"
         "object \"plane\" group -3 -3 0 3 -3 0 3 3 0 -3 3 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
         "instance \"p\" \"plane\" material \"m\" end instance\n"
         "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" end instgroup\n"
         "render \"root\" \"cam_i\" \"opt\"\n";
}

TEST(Renderer, CameraVolumeFogsEyeAndLightRays) {
  for (const char* mode : {"on", "segments"}) {
    RenderSession session;
    session.run.text(foggyScene(mode, "\"fog\" 0 0 0, \"max\" 20"));
    ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
    const render::PixelVector& im = session.renderer.image().pixels;
    double worst = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        double wx = (x + 0.5 - 16) * 0.25, wy = (y + 0.5 - 16) * 0.25;
        const float* p = &im[(size_t(y) * 32 + x) * 4];
        if (std::fabs(wx) > 3 || std::fabs(wy) > 3) {
          EXPECT_FLOAT_EQ(p[3], 1.0f);  // the sky, fully fogged
          EXPECT_FLOAT_EQ(p[0], 0.0f);
          continue;
        }
        double dl = std::sqrt(wx * wx + wy * wy + 4), cosTheta = 2 / dl;
        double expected = cosTheta * (1 - dl / 20) * (1 - 10.0 / 20);
        worst = std::max(worst, std::fabs(p[0] - expected) / expected);
      }
    EXPECT_LT(worst, 1e-4) << "shadow " << mode;
  }
}

// A transparency ray into a material with a volume travels through that volume: red fog
// over the 3 units from the glass to the plane.
TEST(Renderer, MaterialVolumesFogRaysThatEnterThem) {
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" samples 0 0 end options\n"
                   "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 8 8 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
                   "material \"white\" \"t_const\" (\"value\" 1 1 1 1) end material\n"
                   "material \"glass\" \"t_continue\" (\"transparent\" on) volume \"t_fog\" (\"fog\" 1 0 0, \"max\" 10) end material\n"
                   "object \"quad\" group -9 -9 0 9 -9 0 9 9 0 -9 9 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                   "instance \"plane\" \"quad\" material \"white\" end instance\n"
                   "instance \"pane\" \"quad\" material \"glass\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -3 1 end instance\n"
                   "instgroup \"root\" \"cam_i\" \"plane\" \"pane\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  const float* p = &session.renderer.image().pixels[(4 * 8 + 4) * 4];
  EXPECT_NEAR(p[0], 1.0f, 1e-5);
  EXPECT_NEAR(p[1], 0.7f, 1e-5);
  EXPECT_NEAR(p[2], 0.7f, 1e-5);
}

// A directional light travelling along (0, -1, -1): every lit point gets cos = 1/sqrt(2), and
// the blocker at z = 1 casts its shadow one unit towards -y.
TEST(Renderer, DirectionalLightIsUniformAndShadowsAlongItsDirection) {
  LitRun r("object \"blocker\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"b\" \"blocker\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" \"b\" end instgroup\n",
           "direction 0 -1 -1");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  const double cosTheta = 1 / std::sqrt(2.0);
  int shadowed = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      double wx = (x + 0.5 - 16) * 0.25, wy = (y + 0.5 - 16) * 0.25;
      if (std::fabs(wx) < 0.5 && std::fabs(wy) < 0.5) continue;  // the blocker itself
      bool inShadow = std::fabs(wx) < 0.5 && wy > -1.5 && wy < -0.5;
      const float* p = r.pixel(x, y);
      if (inShadow) {
        ++shadowed;
        EXPECT_FLOAT_EQ(p[0], 0.0f) << x << "," << y;
      } else {
        EXPECT_NEAR(p[0], 0.5 * 0.8 * cosTheta, 1e-5) << x << "," << y;
        EXPECT_NEAR(p[2], 0.25 * 0.4 * cosTheta, 1e-5) << x << "," << y;
      }
    }
  EXPECT_EQ(shadowed, 4 * 4);
}

// A directional light on a sphere: Lambert's cosine against the exact sphere. The sphere is
// a 96 x 48 UV mesh with vertex normals; each pixel's orthographic ray is intersected with
// the true sphere and shaded with its true normal, so what remains is the mesh's error.
TEST(Renderer, DirectionalLightOnASphereFallsOffWithTheCosine) {
  const int slices = 96, stacks = 48;
  std::string vectors, vertices, polygons;
  char buf[160];
  for (int j = 0; j <= stacks; ++j)
    for (int i = 0; i <= slices; ++i) {
      double theta = M_PI * j / stacks, phi = 2 * M_PI * i / slices;
      double x = std::sin(theta) * std::cos(phi), y = std::sin(theta) * std::sin(phi), z = std::cos(theta);
      std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", x, y, z);
      vectors += buf;
    }
  const int points = (slices + 1) * (stacks + 1);
  for (int v = 0; v < points; ++v) vertices += "v " + std::to_string(v) + " n " + std::to_string(v) + " ";  // unit sphere: normal = point
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      int a = j * (slices + 1) + i, b = a + 1, c = a + slices + 2, d = a + slices + 1;
      polygons += "c " + std::to_string(a) + " " + std::to_string(d) + " " + std::to_string(c) + " " + std::to_string(b) + "\n";
    }
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" samples 0 0 end options\n"
                   "camera \"cam\" focal infinity aperture 2.5 aspect 1 resolution 40 40 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
                   "light \"sun\" \"t_point_light\" (\"color\" 1 1 1) direction -1 -1 -2 end light\n"
                   "instance \"sun_i\" \"sun\" end instance\n"
                   "material \"m\" \"t_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"sun_i\"]) end material\n"
                   "object \"ball\" group\n" + vectors + vertices + "\n" + polygons + "end group end object\n"
                   "instance \"b\" \"ball\" material \"m\" end instance\n"
                   "instgroup \"root\" \"cam_i\" \"sun_i\" \"b\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  const double toLight[3] = {1 / std::sqrt(6.0), 1 / std::sqrt(6.0), 2 / std::sqrt(6.0)};
  double worst = 0;
  int checked = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      double wx = (x + 0.5 - 20) * 2.5 / 40, wy = (y + 0.5 - 20) * 2.5 / 40, rr = wx * wx + wy * wy;
      if (rr > 0.9 * 0.9) continue;  // near the silhouette the mesh and the sphere part ways
      double n[3] = {wx, wy, std::sqrt(1 - rr)};  // where the ray down -z meets the unit sphere
      double expected = std::max(0.0, n[0] * toLight[0] + n[1] * toLight[1] + n[2] * toLight[2]);
      worst = std::max(worst, std::fabs(session.renderer.image().pixels[(size_t(y) * 40 + x) * 4] - expected));
      ++checked;
    }
  EXPECT_GT(checked, 600);  // the disc of radius 0.9 covers about 650 pixels
  EXPECT_LT(worst, 0.005);
}

// The same lit plane moved 123456.7 units away, where floats are 1/128 apart: shading may move
// by a few spacings, but shadow rays must leave their surface without overshooting the light
// (an offset of 1e-4 times the coordinates once started them 12 units away, past it).
TEST(Renderer, AFarAwaySceneShadesLikeOneAtTheOrigin) {
  LitRun r("instgroup \"root\" \"cam_i\" \"l_i\" \"p\" end instgroup\n");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  render::PixelVector nearOrigin = r.renderer.image().pixels;
  r.run.text("incremental instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 -123456.7 0 -10 1 end instance\n"
              "incremental instance \"l_i\" \"l\" transform 1 0 0 0 0 1 0 0 0 0 1 0 -123456.7 0 -2 1 end instance\n"
              "incremental instance \"p\" \"plane\" material \"m\" transform 1 0 0 0 0 1 0 0 0 0 1 0 -123456.7 0 0 1 end instance\n"
              "render \"root\" \"cam_i\" \"opt\"\n", "far.mi");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  const render::PixelVector& far = r.renderer.image().pixels;
  ASSERT_EQ(far.size(), nearOrigin.size());
  double worst = 0;
  for (size_t i = 0; i < far.size(); ++i) worst = std::max(worst, double(std::fabs(far[i] - nearOrigin[i])));
  EXPECT_LT(worst, 5e-3);
}

// A glass slab 2 thick (index 1.5) tilted 45 degrees about y over a backdrop at z = -20 that is
// red for x < 0 and blue for x >= 0. Each orthographic eye ray is followed through both faces with
// Snell's law here, independently of the renderer, to say which colour it must reach.
TEST(Renderer, ARefractingSlabDisplacesWhatIsBehindIt) {
  RenderSession session;
  SceneRun& run = session.run;
  render::Renderer& renderer = session.renderer;
  const double c = std::sqrt(0.5), s = std::sqrt(0.5), thickness = 2, ior = 1.5;
  const std::string rotation = std::to_string(c) + " 0 " + std::to_string(s) + " 0 0 1 0 0 " + std::to_string(-s) +
                               " 0 " + std::to_string(c) + " 0 0 0 0 1";
  run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
           "options \"opt\" samples 0 0 trace depth 4 4 8 end options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 32 32 end camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
           "material \"glass\" \"t_glass\" (\"ior\" 1.5) end material\n"
           "material \"red\" \"t_const\" (\"value\" 1 0 0 1) end material\n"
           "material \"blue\" \"t_const\" (\"value\" 0 0 1 1) end material\n"
           // the slab's faces point out of it: +z on top (z = 0), -z below (z = -2)
           "object \"slab\" group -12 -12 0 12 -12 0 12 12 0 -12 12 0 -12 -12 -2 12 -12 -2 12 12 -2 -12 12 -2\n"
           "  v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 c 0 1 2 3 c 7 6 5 4 end group end object\n"
           "instance \"slab_i\" \"slab\" material \"glass\" transform " + rotation + " end instance\n"
           "object \"left\" group -20 -20 0 0 -20 0 0 20 0 -20 20 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "object \"right\" group 0 -20 0 20 -20 0 20 20 0 0 20 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"l_i\" \"left\" material \"red\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 20 1 end instance\n"
           "instance \"r_i\" \"right\" material \"blue\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 20 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"slab_i\" \"l_i\" \"r_i\" end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(run.errors().empty()) << run.errors().front();
  // World-space slab: top face n.p = 0, bottom n.p = -thickness, n = (s, 0, c).
  auto refract = [](const double d[3], const double n[3], double eta, double out[3]) {
    double cosi = -(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    double k = 1 - eta * eta * (1 - cosi * cosi);
    for (int i = 0; i < 3; ++i) out[i] = eta * d[i] + (eta * cosi - std::sqrt(k)) * n[i];
  };
  const double n[3] = {s, 0, c}, down[3] = {0, 0, -1};
  double inside[3], outside[3];
  refract(down, n, 1 / ior, inside);
  refract(inside, n, ior, outside);  // n faces this ray too; it leaves parallel to the eye ray
  int shifted = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      double wx = (x + 0.5 - 16) * 0.25;
      double p[3] = {wx, 0, -wx * s / c};  // where the eye ray enters (n.p = 0)
      double t = -thickness / (inside[0] * n[0] + inside[2] * n[2]);
      double q[3] = {p[0] + inside[0] * t, 0, p[2] + inside[2] * t};  // where it leaves
      double atBackdrop = q[0] + outside[0] * (-20 - q[2]) / outside[2];
      if (std::fabs(atBackdrop) < 0.01) continue;  // too close to the edge to say
      bool red = atBackdrop < 0;
      shifted += red != (wx < 0);
      const float* px = &renderer.image().pixels[(size_t(y) * 32 + x) * 4];
      EXPECT_NEAR(px[0], red ? 1 : 0, 1e-5) << x << "," << y;
      EXPECT_NEAR(px[2], red ? 0 : 1, 1e-5) << x << "," << y;
    }
  EXPECT_GT(shifted, 0);  // the slab moves the edge by whole pixels: the test sees refraction
}

// Mirrors through mi_trace_reflection, under the options' trace depths.
struct MirrorRun : RenderSession {
  MirrorRun(const std::string& depth, bool second) {
    run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n" +
              "options \"opt\" samples 0 0 trace depth " + depth + " end options\n"
              "camera \"cam\" focal infinity aperture 2 aspect 1 resolution 4 4\n"
              "  environment \"t_const\" (\"value\" 0.2 0.4 0.6 1)\nend camera\n"
              "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -0.5 1 end instance\n"
              "material \"mirror\" \"t_mirror\" (\"base\" 0.1 0.1 0.1, \"k\" 0.5) end material\n"
              "object \"quad\" group -5 -5 0 5 -5 0 5 5 0 -5 5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
              "instance \"a\" \"quad\" material \"mirror\" end instance\n"
              // world-to-local -1 in z: the second mirror is at z = 1, above the camera (z = 0.5)
              "instance \"b\" \"quad\" material \"mirror\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
              "instgroup \"root\" \"cam_i\" \"a\" " + std::string(second ? "\"b\" " : "") + "end instgroup\n"
              "render \"root\" \"cam_i\" \"opt\"\n");
  }
  float red() const { return renderer.image().pixels[0]; }
};

TEST(Renderer, AMirrorReflectsTheEnvironment) {
  MirrorRun r("2 2 4", false);
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  // The reflection leaves straight up and meets only the environment: 0.1 + 0.5 * 0.2.
  EXPECT_FLOAT_EQ(r.red(), 0.2f);
  EXPECT_FLOAT_EQ(r.renderer.image().pixels[2], 0.1f + 0.5f * 0.6f);
}

TEST(Renderer, ReflectionDepthLimitsTheBounces) {
  // Facing mirrors: every allowed bounce adds 0.1 * 0.5^j; beyond the depth the trace fails.
  for (int depth : {0, 1, 3, 6}) {
    MirrorRun r(std::to_string(depth) + " 0 " + std::to_string(depth), true);
    ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
    double expected = 0;
    for (int j = 0; j <= depth; ++j) expected += 0.1 * std::pow(0.5, j);
    EXPECT_NEAR(r.red(), expected, 1e-6) << "depth " << depth;
    EXPECT_EQ(r.renderer.statistics().secondaryRays, 16u * depth) << "depth " << depth;
  }
}

// Facing mirrors under trace depths no stack holds: the ray tree is cut where its stack runs
// out (at the same depth on every thread), the render completes and says so.
TEST(Renderer, ARayTreeDeeperThanTheStackIsCutNotACrash) {
  MirrorRun r("1000000 0 1000000", true);
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  const render::RenderStatistics& stats = r.renderer.statistics();
  EXPECT_EQ(stats.raysCut, 16u);  // one cut per pixel's chain of bounces
  EXPECT_GT(stats.secondaryRays, 16u * 100);
  EXPECT_LT(stats.secondaryRays, 16u * 100000);
  EXPECT_EQ(stats.secondaryRays % 16, 0u);  // every pixel's chain as deep as the others
  EXPECT_NEAR(r.red(), 0.2, 1e-6);          // 0.1 * (1 + 0.5 + 0.25 + ...)
  bool warned = false;
  for (const std::string& w : r.run.warnings()) warned |= w.find("rays were not traced") != std::string::npos;
  EXPECT_TRUE(warned);
}

// An edge through a pixel boundary: the box filter keeps it sharp; wider filters blend the
// pixels next to it and leave flat regions exactly flat.
std::vector<float> renderEdge(const std::string& filter, std::vector<std::string>* warnings = nullptr) {
  RenderSession session;
  SceneRun& run = session.run;
  render::Renderer& renderer = session.renderer;
  run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
           "options \"opt\" samples 1 1 jitter 0 " + filter + " end options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 16 4 end camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
           "material \"m\" \"t_const\" (\"value\" 1 1 1 1) end material\n"
           "object \"half\" group 0 -9 0 9 -9 0 9 9 0 0 9 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"h\" \"half\" material \"m\" end instance\n"
           "instgroup \"root\" \"cam_i\" \"h\" end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n");
  EXPECT_TRUE(run.errors().empty()) << run.errors().front();
  std::vector<float> row;
  for (int x = 0; x < 16; ++x) row.push_back(renderer.image().pixels[(size_t(1) * 16 + x) * 4]);
  if (warnings) *warnings = run.warnings();
  return row;
}

// A filter of absurd size is clamped with a warning (its taps were computed by converting
// 1e30 to int), and the image is the widest filter's: a blur of the whole edge.
TEST(Renderer, FilterSizesBeyondTheLimitAreClamped) {
  std::vector<std::string> warnings;
  std::vector<float> huge = renderEdge("filter gauss 1e30 -2", &warnings);
  ASSERT_EQ(warnings.size(), 3u);  // the third: the camera has no output
  EXPECT_NE(warnings[0].find("the filter's width 1e+30 is outside 0 .. 64 pixels: 64 is used"), std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[1].find("the filter's height -2 is outside 0 .. 64 pixels: 1 is used"), std::string::npos)
      << warnings[1];
  std::vector<float> widest = renderEdge("filter gauss 64 1");
  for (int x = 0; x < 16; ++x) EXPECT_FLOAT_EQ(huge[x], widest[x]) << x;
  EXPECT_GT(huge[0], 0.1f);  // the edge's light reaches across the 16-pixel image
}

TEST(Renderer, PixelFiltersBlendOnlyAcrossEdges) {
  std::vector<float> box = renderEdge("filter box");
  for (int x = 0; x < 16; ++x) EXPECT_FLOAT_EQ(box[x], x >= 8 ? 1.0f : 0.0f) << x;
  std::vector<float> triangle = renderEdge("filter triangle 2 2");
  EXPECT_GT(triangle[7], 0.0f);
  EXPECT_LT(triangle[7], 0.5f);
  EXPECT_GT(triangle[8], 0.5f);
  EXPECT_LT(triangle[8], 1.0f);
  EXPECT_FLOAT_EQ(triangle[3], 0.0f);
  EXPECT_FLOAT_EQ(triangle[12], 1.0f);
  std::vector<float> mitchell = renderEdge("filter mitchell");
  EXPECT_NEAR(mitchell[14], 1.0f, 1e-6);  // flat regions stay flat (the weights are normalized)
  EXPECT_NEAR(mitchell[7] + mitchell[8], 1.0f, 0.05);  // about symmetric across the edge
}

TEST(Renderer, LensShadersTraceTheEyeRays) {
  // The lens moves every orthographic eye ray by +1 in x: the quad's footprint moves 2 pixels left.
  RenderSession session;
  SceneRun& run = session.run;
  render::Renderer& renderer = session.renderer;
  run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
           "options \"opt\" samples 0 0 end options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 16 16\n"
           "  lens \"t_shift_lens\" (\"offset\" 1 0 0)\nend camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
           "material \"m\" \"t_const\" (\"value\" 1 1 1 1) end material\n"
           "object \"quad\" group -3 -2 0 3 -2 0 3 2 0 -3 2 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"q\" \"quad\" material \"m\" end instance\n"
           "instgroup \"root\" \"cam_i\" \"q\" end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(run.errors().empty()) << run.errors().front();
  for (int x = 0; x < 16; ++x) {
    float wx = (x + 0.5f - 8) * 0.5f + 1;  // where the shifted ray meets z = 0
    EXPECT_FLOAT_EQ(renderer.image().pixels[(size_t(8) * 16 + x) * 4 + 3], wx >= -3 && wx <= 3 ? 1.0f : 0.0f) << x;
  }
}

// A quad of t_const (1 0.5 0.25 1) filling x -3 .. 3, y -2 .. 2 of an orthographic 16 x 16
// view from 5 units away, the camera's other statements `camera`; sandboxed: every library
// in sandbox workers.
struct QuadRender {
  SceneRun run;
  render::Renderer renderer{run.session->shaders()};
  sandbox::WorkerPool workers{run.session->shaders(), run.session->libraries(), sandbox::SandboxSettings{}};
  static SessionOptions options(bool sandboxed) {
    SessionOptions o = RenderSession::withTestShaders();
    if (sandboxed) o.trust.mode = plugins::SandboxMode::All;
    return o;
  }
  explicit QuadRender(const std::string& camera, bool sandboxed = false, const std::string& file = "t.mi")
      : run(options(sandboxed)) {
    run.session->builder().setRenderHandler(&renderer);
    if (sandboxed) {
      renderer.setSandbox(&workers);
      run.session->builder().setSandboxedCallHandler(&workers);
    }
    run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
             "options \"opt\" samples 0 0 end options\n"
             "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 16 16\n" + camera + "\nend camera\n"
             "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
             "material \"m\" \"t_const\" (\"value\" 1 0.5 0.25 1) end material\n"
             "object \"quad\" group -3 -2 0 3 -2 0 3 2 0 -3 2 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
             "instance \"q\" \"quad\" material \"m\" end instance\n"
             "instgroup \"root\" \"cam_i\" \"q\" end instgroup\n"
             "render \"root\" \"cam_i\" \"opt\"\n",
             file);
  }
};

// The 16 x 16 image of `channels` floats in `path` (then removed), top row first.
std::vector<float> readAndRemove(const std::string& path, int channels) {
  std::vector<float> px(size_t(16) * 16 * channels, -1.0f);
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << path;
  if (in) in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, px.data());
  std::remove(path.c_str());
  return px;
}

// A lens shader's sample has the depth of its first mi_trace_eye ray's hit, along the view
// axis from where the sample's eye ray began: the quad 5 units in front of the camera.
TEST(Renderer, LensShaderSamplesHaveTheirEyeRaysDepth) {
  const std::string z = "/tmp/sandray_lens_depth_" + std::to_string(getpid()) + ".exr";
  QuadRender r("output \"z\" \"exr\" \"" + z + "\"\nlens \"t_shift_lens\" (\"offset\" 1 0 0)");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  std::remove(z.c_str());
  const render::ImageBuffer& depth = r.renderer.depth();
  ASSERT_EQ(depth.pixels.size(), size_t(16) * 16);
  for (int x = 0; x < 16; ++x) {
    float wx = (x + 0.5f - 8) * 0.5f + 1;
    EXPECT_NEAR(depth.pixels[size_t(8) * 16 + x], wx >= -3 && wx <= 3 ? 5.0f : 0.0f, 1e-4) << x;
  }
}

// The options' feature switches: `lens off` renders as if the camera had no lens shader,
// `volume off` as if it had no volume, `geometry off` runs no geometry shader.
TEST(Renderer, FeatureSwitchesTurnShaderKindsOff) {
  auto render = [](const std::string& options) {
    RenderSession session;
    session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                     "options \"opt\" samples 0 0 " + options + " end options\n"
                     "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 16 16\n"
                     "  lens \"t_shift_lens\" (\"offset\" 1 0 0)\n"
                     "  volume \"t_fog\" (\"fog\" 0 0 1, \"max\" 10)\nend camera\n"
                     "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
                     "material \"m\" \"t_const\" (\"value\" 1 1 1 1) end material\n"
                     "object \"quad\" group -3 -2 0 3 -2 0 3 2 0 -3 2 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                     "instance \"q\" \"quad\" material \"m\" end instance\n"
                     "instance \"made\" geometry \"t_geo_invisible\" () end instance\n"
                     "instgroup \"root\" \"cam_i\" \"q\" \"made\" end instgroup\n"
                     "render \"root\" \"cam_i\" \"opt\"\n");
    EXPECT_TRUE(session.run.errors().empty()) << session.run.errors().front();
    bool made = false;
    session.run.db().forEach([&](const db::StoredElement& e) {
      made = made || (e.element.kind == mi::ElementKind::Object && e.element.name.find("invisible") != std::string::npos);
    });
    return std::make_pair(session.renderer.image().pixels, made);
  };
  // Pixel 1's ray meets z = 0 at x = -3.25: outside the quad, inside it once the lens moves it by 1.
  const auto [all, made] = render("");
  const float* shifted = &all[(size_t(8) * 16 + 1) * 4];
  EXPECT_FLOAT_EQ(shifted[3], 1.0f);
  EXPECT_NEAR(shifted[0], 0.5f, 1e-5);  // white fogged half way to blue over the 5 units
  EXPECT_TRUE(made);
  const auto [noLens, made2] = render("lens off volume off");  // the fog makes misses opaque
  EXPECT_FLOAT_EQ(noLens[(size_t(8) * 16 + 1) * 4 + 3], 0.0f);
  EXPECT_FLOAT_EQ(noLens[(size_t(8) * 16 + 4) * 4 + 3], 1.0f);
  const auto [noVolume, made3] = render("volume off");
  EXPECT_FLOAT_EQ(noVolume[(size_t(8) * 16 + 1) * 4 + 0], 1.0f);  // unfogged white
  const auto [noGeometry, madeNone] = render("geometry off");
  EXPECT_FALSE(madeNone);
  (void)made2;
  (void)made3;
}

// Outputs run in order: a file written before an output shader has the image as rendered,
// one written after has what the shader made of it (t_output_invert: 1 - r, g, b, depth x 3).
TEST(Renderer, OutputShadersRunInOrderOnTheFrameBuffers) {
  const std::string stem = "/tmp/sandray_output_" + std::to_string(getpid());
  QuadRender r("output \"rgba_fp\" \"exr\" \"" + stem + "_before.exr\"\n"
               "output \"+rgba,+z\" \"t_output_invert\" (\"gain\" 3)\n"
               "output \"rgba_fp\" \"exr\" \"" + stem + "_after.exr\"\n"
               "output \"z\" \"exr\" \"" + stem + "_z.exr\"");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  const std::vector<float> b = readAndRemove(stem + "_before.exr", 4), a = readAndRemove(stem + "_after.exr", 4),
                           z = readAndRemove(stem + "_z.exr", 1);
  // The file's row 8 from the top; pixel 8 is on the quad, pixel 0 off it.
  const size_t on = (size_t(8) * 16 + 8), off = size_t(8) * 16;
  EXPECT_FLOAT_EQ(b[on * 4 + 1], 0.5f);
  EXPECT_FLOAT_EQ(a[on * 4 + 0], 0.0f);
  EXPECT_FLOAT_EQ(a[on * 4 + 1], 0.5f);
  EXPECT_FLOAT_EQ(a[on * 4 + 2], 0.75f);
  EXPECT_FLOAT_EQ(a[on * 4 + 3], 1.0f);
  EXPECT_FLOAT_EQ(a[off * 4 + 0], 1.0f);  // black background, inverted
  EXPECT_FLOAT_EQ(a[off * 4 + 3], 0.0f);
  EXPECT_FLOAT_EQ(z[on], 15.0f);  // 5 units away, times 3
  EXPECT_FLOAT_EQ(r.renderer.image().pixels[on * 4 + 0], 0.0f);  // the buffer itself changed
}

// An output shader from a sandboxed library runs in a worker of its own on a copy of the
// frame buffers, which the host takes back checked: the same image as in-process.
TEST(Renderer, SandboxedOutputShadersRunInAWorkerOfTheirOwn) {
  const std::string z = "/tmp/sandray_sandboxed_output_" + std::to_string(getpid()) + ".exr";
  QuadRender r("output \"+rgba,+z\" \"t_output_invert\" (\"gain\" 3)\noutput \"z\" \"exr\" \"" + z + "\"", true);
  std::remove(z.c_str());
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  EXPECT_TRUE(r.renderer.statistics().sandboxed);
  const size_t on = size_t(8) * 16 + 8, off = size_t(8) * 16;
  EXPECT_FLOAT_EQ(r.renderer.image().pixels[on * 4 + 0], 0.0f);
  EXPECT_FLOAT_EQ(r.renderer.image().pixels[on * 4 + 2], 0.75f);
  EXPECT_FLOAT_EQ(r.renderer.image().pixels[off * 4 + 0], 1.0f);
  EXPECT_FLOAT_EQ(r.renderer.depth().pixels[on], 15.0f);
  EXPECT_TRUE(r.workers.failures().empty());
}

// A sandboxed output shader that crashes costs its worker, not the render: the failure is
// reported with the shader's name and the image is written as rendered.
TEST(Renderer, ASandboxedOutputShaderThatCrashesLeavesTheImageAsRendered) {
  QuadRender r("output \"+rgba\" \"t_output_crash\" ()", true, "crash.mi");
  ASSERT_EQ(r.run.errors().size(), 1u);
  EXPECT_NE(r.run.errors()[0].find("crash.mi:5:1: output shader: the sandbox worker failed"), std::string::npos)
      << r.run.errors()[0];
  EXPECT_NE(r.run.errors()[0].find("t_output_crash"), std::string::npos) << r.run.errors()[0];
  EXPECT_FLOAT_EQ(r.renderer.image().pixels[(size_t(8) * 16 + 8) * 4 + 0], 1.0f);  // as rendered
  ASSERT_EQ(r.workers.failures().size(), 1u);
  EXPECT_EQ(r.workers.failures()[0].outcome, sandbox::Outcome::Signaled);
}

// `framebuffer` statements (mental ray 3.10): the primary buffer is the colour image and a
// `z` buffer the depth, each written to its file after the output statements; a later
// statement of the same name changes the same buffer.
TEST(Renderer, PrimaryAndDepthFrameBuffersAreWrittenToTheirFiles) {
  const std::string stem = "/tmp/sandray_fb_" + std::to_string(getpid());
  QuadRender r("framebuffer \"main\" datatype \"rgba_fp\" filtering true filename \"" + stem + "_old.exr\" primary true\n"
               "framebuffer \"depth\" datatype \"z\" filename \"" + stem + "_z.exr\"\n"
               "output \"+rgba\" \"t_output_invert\" ()\n"
               "framebuffer \"main\" filename \"" + stem + "_main.exr\"");
  ASSERT_TRUE(r.run.errors().empty()) << r.run.errors().front();
  EXPECT_NE(access((stem + "_old.exr").c_str(), F_OK), 0);  // renamed by the later statement
  const std::vector<float> main = readAndRemove(stem + "_main.exr", 4), z = readAndRemove(stem + "_z.exr", 1);
  const size_t on = size_t(8) * 16 + 8;
  EXPECT_FLOAT_EQ(main[on * 4 + 0], 0.0f);  // after the output shader: 1 - 1
  EXPECT_FLOAT_EQ(main[on * 4 + 1], 0.5f);
  EXPECT_FLOAT_EQ(z[on], 5.0f);
}

// Lambert's formula for the irradiance at (px, py, 0) (normal +z) from a polygon of
// radiance 1: E = 1/2 |sum_i angle(r_i, r_i+1) n.(r_i x r_i+1) / |r_i x r_i+1||.
double polygonIrradiance(const std::vector<std::array<double, 3>>& corners, double px, double py) {
  double sum = 0;
  for (size_t i = 0; i < corners.size(); ++i) {
    const std::array<double, 3>& a = corners[i];
    const std::array<double, 3>& b = corners[(i + 1) % corners.size()];
    double ra[3] = {a[0] - px, a[1] - py, a[2]}, rb[3] = {b[0] - px, b[1] - py, b[2]};
    double la = std::sqrt(ra[0] * ra[0] + ra[1] * ra[1] + ra[2] * ra[2]);
    double lb = std::sqrt(rb[0] * rb[0] + rb[1] * rb[1] + rb[2] * rb[2]);
    double angle = std::acos((ra[0] * rb[0] + ra[1] * rb[1] + ra[2] * rb[2]) / (la * lb));
    double cz = ra[0] * rb[1] - ra[1] * rb[0];
    double cl = std::sqrt(std::pow(ra[1] * rb[2] - ra[2] * rb[1], 2) + std::pow(ra[2] * rb[0] - ra[0] * rb[2], 2) + cz * cz);
    sum += angle * cz / cl;  // n = (0, 0, 1)
  }
  return 0.5 * std::fabs(sum);
}

// A 2x2 rectangle area light of radiance 1, 2 above a Lambert plane (diffuse 1), `extra` in
// the scene, rendered 8x8 over [-2, 2]^2.
std::vector<float> renderUnderAreaLight(const std::string& extra, const std::string& members, uint64_t* lightSamples,
                                        int samplesPerSide = 32) {
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" samples 0 0 end options\n"
                   "camera \"cam\" focal infinity aperture 4 aspect 1 resolution 8 8 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
                   "light \"area\" \"t_area_light\" (\"radiance\" 1 1 1, \"normal\" 0 0 -1, \"area\" 4, \"shadow\" on)\n"
                   "  origin 0 0 0 rectangle 2 0 0 0 2 0 " + std::to_string(samplesPerSide) + " " +
                   std::to_string(samplesPerSide) + " end light\n"
                   "instance \"l_i\" \"area\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
                   "material \"m\" \"t_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"l_i\"]) end material\n"
                   "object \"plane\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                   "instance \"p\" \"plane\" material \"m\" end instance\n" + extra +
                   "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" " + members + " end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n");
  EXPECT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  if (lightSamples) *lightSamples = session.renderer.statistics().lightSamples;
  return {session.renderer.image().pixels.begin(), session.renderer.image().pixels.end()};
}

// The largest relative error of an 8 x 8 image over [-2, 2]^2 of the plane z = 0 against
// Lambert's formula for the light of the square [-1, 1]^2 at z = 2 (radiance 1).
double worstErrorUnderTheSquareLight(const std::vector<float>& im) {
  double worst = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      double px = (x + 0.5 - 4) * 0.5, py = (y + 0.5 - 4) * 0.5;
      double expected = polygonIrradiance({{-1, -1, 2}, {1, -1, 2}, {1, 1, 2}, {-1, 1, 2}}, px, py);
      worst = std::max(worst, std::fabs(im[(size_t(y) * 8 + x) * 4] - expected) / expected);
    }
  return worst;
}

TEST(Renderer, RectangleAreaLightMatchesLambertsPolygonFormula) {
  uint64_t lightSamples = 0;
  std::vector<float> im = renderUnderAreaLight("", "", &lightSamples);
  const double worst = worstErrorUnderTheSquareLight(im);
  EXPECT_LT(worst, 0.01);  // 1024 stratified samples per point
  EXPECT_EQ(lightSamples, 64u * 1024u);
}

// An object light: its samples lie on an instance's triangles, uniform by area. A 2 x 2 square
// object (two triangles) 2 above the plane, unseen by the camera, lights it as the rectangle
// light above does: Lambert's closed form.
TEST(Renderer, ObjectAreaLightMatchesLambertsPolygonFormula) {
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" samples 0 0 end options\n"
                   "camera \"cam\" focal infinity aperture 4 aspect 1 resolution 8 8 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
                   "object \"square\" group -1 -1 0 1 -1 0 1 1 0 -1 1 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                   "instance \"sq_i\" \"square\" visible off transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
                   "light \"obj\" \"t_area_light\" (\"radiance\" 1 1 1, \"normal\" 0 0 -1, \"area\" 4, \"shadow\" on)\n"
                   "  origin 0 0 0 object \"sq_i\" 32 32 end light\n"
                   "instance \"l_i\" \"obj\" end instance\n"
                   "material \"m\" \"t_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"l_i\"]) end material\n"
                   "object \"plane\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                   "instance \"p\" \"plane\" material \"m\" end instance\n"
                   "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" \"sq_i\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  std::string warned;
  for (const std::string& w : session.run.warnings()) warned += w + "\n";
  EXPECT_TRUE(session.run.warnings().size() <= 1u) << warned;  // at most "no output"
  const render::PixelVector& px = session.renderer.image().pixels;
  const double worst = worstErrorUnderTheSquareLight({px.begin(), px.end()});
  EXPECT_LT(worst, 0.02);  // 1024 samples per point, stratified over the running area
  EXPECT_EQ(session.renderer.statistics().lightSamples, 64u * 1024u);
}

// An object light whose instance the render does not reach shines from its origin, and says so.
TEST(Renderer, AnObjectLightWithoutItsInstanceIsAPointLight) {
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" samples 0 0 end options\n"
                   "camera \"cam\" focal infinity aperture 4 aspect 1 resolution 8 8 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
                   "light \"obj\" \"t_point_light\" (\"color\" 1 1 1) origin 0 0 2 object \"nowhere\" 4 4 end light\n"
                   "instance \"l_i\" \"obj\" end instance\n"
                   "material \"m\" \"t_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"l_i\"]) end material\n"
                   "object \"plane\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                   "instance \"p\" \"plane\" material \"m\" end instance\n"
                   "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n", "lonely.mi");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  bool said = false;
  for (const std::string& w : session.run.warnings())
    said = said || w.find("lonely.mi:6:1: light \"obj\": its object \"nowhere\" is not an object instance") == 0;
  EXPECT_TRUE(said);
  EXPECT_EQ(session.renderer.statistics().lightSamples, 64u);
  EXPECT_NEAR(session.renderer.image().pixels[(size_t(4) * 8 + 4) * 4], 2 / std::sqrt(0.125 + 4), 1e-4);
}

// A light shader that returns 2 ends its light's sample loop: one sample per point instead
// of 32 x 32, and the shader's average is over that one (colour times the cosine).
TEST(Renderer, ALightShaderReturningTwoTakesNoMoreSamples) {
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" samples 0 0 end options\n"
                   "camera \"cam\" focal infinity aperture 4 aspect 1 resolution 8 8 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
                   "light \"area\" \"t_once_light\" (\"color\" 0.5 0.5 0.5) origin 0 0 0 rectangle 0.001 0 0 0 0.001 0 32 32 end light\n"
                   "instance \"l_i\" \"area\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
                   "material \"m\" \"t_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"l_i\"]) end material\n"
                   "object \"plane\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                   "instance \"p\" \"plane\" material \"m\" end instance\n"
                   "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  EXPECT_EQ(session.renderer.statistics().lightSamples, 64u);
  const float* centre = &session.renderer.image().pixels[(size_t(4) * 8 + 4) * 4];  // (0.25, 0.25, 0)
  EXPECT_NEAR(centre[0], 0.5 * 2 / std::sqrt(0.125 + 4), 1e-3);
}

// The area light's error against the closed form shrinks at least like 1 / sqrt(samples): the
// samples are stratified and jittered, so it shrinks faster, but never slower. The half-plane
// blocker gives the integrand an edge, where jittered strata converge slowest.
TEST(Renderer, AreaLightErrorShrinksWithTheSampleCount) {
  auto rmse = [](int side) {
    std::vector<float> im = renderUnderAreaLight(
        "object \"half\" group -9 -9 0 0 -9 0 0 9 0 -9 9 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
        "instance \"blocker\" \"half\" face back transform 1 0 0 0 0 1 0 0 0 0 1 0 0.13 0 -1 1 end instance\n",
        "\"blocker\"", nullptr, side);
    double sum = 0;
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        double px = (x + 0.5 - 4) * 0.5, py = (y + 0.5 - 4) * 0.5;
        // The blocker's edge is at x = -0.13, halfway up: it hides the light left of -0.26 - px.
        double left = std::max(-1.0, -0.26 - px);
        double expected = left >= 1 ? 0 : polygonIrradiance({{left, -1, 2}, {1, -1, 2}, {1, 1, 2}, {left, 1, 2}}, px, py);
        double e = im[(size_t(y) * 8 + x) * 4] - expected;
        sum += e * e;
      }
    return std::sqrt(sum / 64);
  };
  const double coarse = rmse(4), fine = rmse(16);  // 16 and 256 samples
  EXPECT_GT(coarse, 0.0);
  EXPECT_LT(fine, coarse / 4);  // 1 / sqrt(16 times the samples) = a quarter of the error
}

// Transparency rays count against the refraction depth: through three transparent panes to
// the floor takes three, which depth 2 does not allow and depth 3 does.
TEST(Renderer, TransparencyRaysSpendTheRefractionDepth) {
  auto render = [](int depth) {
    RenderSession session;
    std::string d = std::to_string(depth);
    session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                     "options \"opt\" samples 0 0 trace depth " + d + " " + d + " " + d + " end options\n"
                     "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 4 4 end camera\n"
                     "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
                     "material \"floor\" \"t_const\" (\"value\" 1 1 1 1) end material\n"
                     "material \"clear\" \"t_continue\" (\"transparent\" on) end material\n"
                     "object \"q\" group -9 -9 0 9 -9 0 9 9 0 -9 9 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                     "instance \"f\" \"q\" material \"floor\" end instance\n"
                     "instance \"p1\" \"q\" material \"clear\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
                     "instance \"p2\" \"q\" material \"clear\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
                     "instance \"p3\" \"q\" material \"clear\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -3 1 end instance\n"
                     "instgroup \"root\" \"cam_i\" \"f\" \"p1\" \"p2\" \"p3\" end instgroup\n"
                     "render \"root\" \"cam_i\" \"opt\"\n");
    EXPECT_TRUE(session.run.errors().empty()) << session.run.errors().front();
    return session.renderer.image().pixels[(2 * 4 + 2) * 4 + 3];
  };
  EXPECT_FLOAT_EQ(render(2), 0.0f);
  EXPECT_FLOAT_EQ(render(3), 1.0f);
}

// A penumbra in closed form: a blocker over x < 0 halfway up hides, from (px, py, 0), the
// part of the light with x < -px; the rest shines by the polygon formula. (The blocker faces
// up and `face back` hides it from the eye, not from shadow rays.)
TEST(Renderer, AreaLightPenumbraMatchesThePartOfTheLightInView) {
  std::vector<float> im = renderUnderAreaLight(
      "object \"half\" group -9 -9 0 0 -9 0 0 9 0 -9 9 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
      "instance \"blocker\" \"half\" face back transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n",
      "\"blocker\"", nullptr);
  double worst = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      double px = (x + 0.5 - 4) * 0.5, py = (y + 0.5 - 4) * 0.5;
      double left = std::max(-1.0, -px);
      double expected = left >= 1 ? 0 : polygonIrradiance({{left, -1, 2}, {1, -1, 2}, {1, 1, 2}, {left, 1, 2}}, px, py);
      worst = std::max(worst, std::fabs(im[(size_t(y) * 8 + x) * 4] - expected));
    }
  EXPECT_LT(worst, 0.01);  // the full light gives up to 0.55 here
}

// `filter`: a 2x2 checker tiled 64 times across a 4x4-pixel orthographic view: each pixel
// covers 16 x 16 tiles, so the filtered lookup is their average (0.5) where the unfiltered one
// reads the single texel under the pixel centre (the coordinates put every centre on one).
TEST(Renderer, FilteredTexturesAverageWhatAPixelCovers) {
  std::string error;
  const std::string file = writeTexture("checker", {1, 1, 1, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1, 1}, error);
  ASSERT_FALSE(file.empty()) << error;
  RenderSession session;
  session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                   "options \"opt\" samples 0 0 end options\n"
                   "camera \"cam\" focal infinity aperture 2 aspect 1 resolution 4 4 end camera\n"
                   "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
                   "filter color texture \"smooth\" \"" + file + "\"\n"
                   "color texture \"sharp\" \"" + file + "\"\n"
                   "material \"m\" \"t_tex\" (\"tex\" \"smooth\") end material\n"
                   "material \"raw\" \"t_tex\" (\"tex\" \"sharp\") end material\n"
                   "object \"quad\" group -1 -1 0 1 -1 0 1 1 0 -1 1 0  0.25 0.25 0 64.25 0.25 0 64.25 64.25 0 0.25 64.25 0\n"
                   "  v 0 t 4 v 1 t 5 v 2 t 6 v 3 t 7 c 0 1 2 3 end group end object\n"
                   "instance \"q\" \"quad\" material \"m\" end instance\n"
                   "instgroup \"root\" \"cam_i\" \"q\" end instgroup\n"
                   "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(session.run.errors().empty()) << session.run.errors().front();
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(session.renderer.image().pixels[size_t(i) * 4], 0.5f, 0.05f) << i;
  session.run.text("incremental instance \"q\" \"quad\" material \"raw\" end instance\nrender \"root\" \"cam_i\" \"opt\"\n",
                   "raw.mi");
  for (int i = 0; i < 16; ++i) {
    float v = session.renderer.image().pixels[size_t(i) * 4];
    EXPECT_TRUE(v < 0.05f || v > 0.95f) << i << ": " << v;
  }
  std::remove(file.c_str());
}

// An image texture read through OpenImageIO: pixel centres of a 2x2 render fall on texel
// centres of a 2x2 image, so bilinear lookups return the texels exactly.
TEST(Renderer, ImageTexturesAreLookedUpAtTheTextureCoordinates) {
  // Raster order, row 0 at the bottom: red, green / blue, white.
  std::vector<float> texels = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1};
  std::string error;
  const std::string file = writeTexture("texture", texels, error);
  ASSERT_FALSE(file.empty()) << error;
  RenderSession session;
  SceneRun& run = session.run;
  render::Renderer& renderer = session.renderer;
  run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
           "options \"opt\" samples 0 0 end options\n"
           "camera \"cam\" focal infinity aperture 2 aspect 1 resolution 2 2 end camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
           "color texture \"tex\" \"" + file + "\"\n"
           "color texture \"gone\" \"/nonexistent/none.exr\"\n"
           "material \"m\" \"t_tex\" (\"tex\" \"tex\") end material\n"
           "material \"bad\" \"t_tex\" (\"tex\" \"gone\") end material\n"
           "object \"quad\" group -1 -1 0 1 -1 0 1 1 0 -1 1 0  0 0 0 1 0 0 1 1 0 0 1 0\n"
           "  v 0 t 4 v 1 t 5 v 2 t 6 v 3 t 7 c 0 1 2 3 end group end object\n"
           "instance \"q\" \"quad\" material \"m\" end instance\n"
           "instgroup \"root\" \"cam_i\" \"q\" end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(run.errors().empty()) << run.errors().front();
  const render::PixelVector& px = renderer.image().pixels;
  for (size_t i = 0; i < 16; ++i) {
    if (i % 4 != 3) {
      EXPECT_NEAR(px[i], texels[i], 1e-6) << i;
    }
  }
  run.text("incremental instance \"q\" \"quad\" material \"bad\" end instance\nrender \"root\" \"cam_i\" \"opt\"\n",
           "bad.mi");
  ASSERT_EQ(run.errors().size(), 1u);
  EXPECT_EQ(run.errors()[0].rfind("t.mi:7:1: texture \"gone\": cannot read \"/nonexistent/none.exr\": ", 0), 0u)
      << run.errors()[0];
  EXPECT_FLOAT_EQ(renderer.image().pixels[0], 1.0f);  // magenta
  EXPECT_FLOAT_EQ(renderer.image().pixels[1], 0.0f);
  // A new image in the same file is read again once the texture is touched.
  for (size_t i = 0; i < 16; ++i) texels[i] = i % 4 == 3 ? 1.0f : 0.5f;
  ASSERT_EQ(writeTexture("texture", texels, error), file) << error;
  run.text("incremental instance \"q\" \"quad\" material \"m\" end instance\ntouch \"tex\"\n"
           "render \"root\" \"cam_i\" \"opt\"\n", "touched.mi");
  EXPECT_NEAR(renderer.image().pixels[0], 0.5f, 1e-6);
  EXPECT_NEAR(renderer.image().pixels[5], 0.5f, 1e-6);
  std::remove(file.c_str());
}

// A texture file that breaks off inside its pixels: one error that names it and gives
// OpenImageIO's reason, magenta where it is looked up, and the render completes. Only the
// thread that read the file gets the reason; the others' lookups fail without one, and
// whichever came first used to be reported (with nothing after "cannot read ...: "; that
// rule failed this test in about one run of three, the race being rare in so small a scene).
// (An EXR: OpenImageIO 2.4's PNG reader leaks its error string when a file breaks off.)
TEST(Renderer, ATruncatedTextureFileIsReportedWithAReason) {
  render::ImageBuffer image;
  image.width = image.height = 64;
  image.pixels.assign(size_t(64) * 64 * 4, 0.25f);
  // A file of its own each time (OpenImageIO remembers a broken file for the process): the
  // render threads race for each.
  for (int attempt = 0; attempt < 8; ++attempt) {
    render::OutputSettings out;
    out.dataType = "rgba";
    out.path = "/tmp/sandray_truncated_" + std::to_string(::getpid()) + "_" + std::to_string(attempt) + ".exr";
    std::string error;
    ASSERT_TRUE(render::writeImage(image, out, error)) << error;
    ASSERT_EQ(::truncate(out.path.c_str(), 400), 0);  // the header survives, the pixels do not
    RenderSession session;
    session.run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"
                     "options \"opt\" samples 0 0 end options\n"
                     "camera \"cam\" focal infinity aperture 2 aspect 1 resolution 128 128 end camera\n"
                     "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
                     "color texture \"cut\" \"" + out.path + "\"\n"
                     "material \"m\" \"t_tex\" (\"tex\" \"cut\") end material\n"
                     "object \"quad\" group -1 -1 0 1 -1 0 1 1 0 -1 1 0  0 0 0 1 0 0 1 1 0 0 1 0\n"
                     "  v 0 t 4 v 1 t 5 v 2 t 6 v 3 t 7 c 0 1 2 3 end group end object\n"
                     "instance \"q\" \"quad\" material \"m\" end instance\n"
                     "instgroup \"root\" \"cam_i\" \"q\" end instgroup\n"
                     "render \"root\" \"cam_i\" \"opt\"\n");
    std::vector<std::string> errors = session.run.errors();
    ASSERT_EQ(errors.size(), 1u);
    const std::string said = "t.mi:6:1: texture \"cut\": cannot read \"" + out.path + "\": ";
    EXPECT_EQ(errors[0].rfind(said, 0), 0u) << errors[0];
    EXPECT_NE(errors[0].find("Unexpected end of file", said.size()), std::string::npos) << errors[0];
    EXPECT_FLOAT_EQ(session.renderer.image().pixels[0], 1.0f);   // magenta
    EXPECT_FLOAT_EQ(session.renderer.image().pixels[1], 0.0f);
    std::remove(out.path.c_str());
  }
}

}  // namespace
}  // namespace sandray::test
