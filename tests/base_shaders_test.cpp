// The base shader library against closed forms: mib_light_point (no falloff, linear
// attenuation, shadow factor), mib_light_spot (cone) and mib_light_infinite lighting
// mib_illum_lambert and mib_illum_phong on a plane, and base.mi against the compiled base.so.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "render/renderer.h"
#include "test_support.h"

namespace sandray::test {
namespace {

const std::string kBaseDir = SANDRAY_BASE_SHADER_DIR;
const std::string kBaseSource = SANDRAY_BASE_SHADER_SOURCE;

// An orthographic 32 x 32 view of the plane [-4, 4]^2 at z = 0 from z = 10, a point light 2
// above the origin; `material` and `light` are the shader calls, `extra` more elements.
struct BaseScene {
  SceneRun run{[] {
    SessionOptions o;
    o.libraryPaths = {kBaseDir};
    o.includePaths = {kBaseSource};
    return o;
  }()};
  render::Renderer renderer{run.session->shaders()};
  BaseScene(const std::string& material, const std::string& light, const std::string& extra = "",
            const std::string& members = "", const std::string& placement = "origin 0 0 0") {
    run.session->builder().setRenderHandler(&renderer);
    run.text("link \"base.so\"\n$include \"base.mi\"\n"
             "options \"opt\" samples 0 0 end options\n"
             "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 32 32 end camera\n"
             "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
             "light \"l\" " + light + " " + placement + " end light\n"
             "instance \"l_i\" \"l\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
             "material \"m\" " + material + " end material\n"
             "object \"plane\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
             "instance \"p\" \"plane\" material \"m\" end instance\n" + extra +
             "instgroup \"root\" \"cam_i\" \"l_i\" \"p\" " + members + " end instgroup\n"
             "render \"root\" \"cam_i\" \"opt\"\n");
  }
  const float* pixel(int x, int y) const { return &renderer.image().pixels[(size_t(y) * 32 + x) * 4]; }
  // The largest relative error of channel 0..2 against expected(x, y, distance to the light, cos).
  double worst(const std::function<void(double, double, double, double, double[3])>& expected) const {
    double worst = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        double wx = (x + 0.5 - 16) * 0.25, wy = (y + 0.5 - 16) * 0.25;
        double d = std::sqrt(wx * wx + wy * wy + 4), cosTheta = 2 / d;
        double e[3];
        expected(wx, wy, d, cosTheta, e);
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(pixel(x, y)[k] - e[k]) / std::max(e[k], 1e-3));
      }
    return worst;
  }
};

const char* kLambert = "\"mib_illum_lambert\" (\"ambience\" 0.2 0.2 0.2, \"ambient\" 0.5 1 0.25, "
                       "\"diffuse\" 0.5 1 0.25, \"lights\" [\"l_i\"])";
const double kAmbient[3] = {0.1, 0.2, 0.05}, kDiffuse[3] = {0.5, 1, 0.25}, kColor[3] = {0.8, 0.6, 0.4};

TEST(BaseShaders, LambertUnderAPointLightWithoutFalloff) {
  BaseScene s(kLambert, "\"mib_light_point\" (\"color\" 0.8 0.6 0.4)");
  ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
  EXPECT_LT(s.worst([](double, double, double, double c, double e[3]) {
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + kDiffuse[k] * kColor[k] * c;
            }),
            1e-4);
}

// Phong: the mirror direction of a ray straight down is straight up, so (R . L) = cos.
TEST(BaseShaders, PhongAddsTheHighlight) {
  BaseScene s("\"mib_illum_phong\" (\"ambience\" 0.2 0.2 0.2, \"ambient\" 0.5 1 0.25, \"diffuse\" 0.5 1 0.25, "
              "\"specular\" 0.3 0.3 0.3, \"exponent\" 20, \"lights\" [\"l_i\"])",
              "\"mib_light_point\" (\"color\" 0.8 0.6 0.4)");
  ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
  EXPECT_LT(s.worst([](double, double, double, double c, double e[3]) {
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + (kDiffuse[k] * c + 0.3 * std::pow(c, 20)) * kColor[k];
            }),
            1e-4);
}

// atten: full light up to `start`, none from `stop`, linear between.
TEST(BaseShaders, PointLightAttenuatesLinearlyBetweenStartAndStop) {
  BaseScene s(kLambert, "\"mib_light_point\" (\"color\" 0.8 0.6 0.4, \"atten\" on, \"start\" 1, \"stop\" 3)");
  ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
  EXPECT_LT(s.worst([](double, double, double d, double c, double e[3]) {
              double t = d >= 3 ? 0 : 1 - (d - 1) / 2;
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + kDiffuse[k] * kColor[k] * c * t;
            }),
            1e-4);
}

// shadow with factor 0.4: a 1 x 1 blocker halfway up leaves 0.4 of the light in its 2 x 2
// shadow (the blocker itself, with no material, shows nothing).
TEST(BaseShaders, PointLightShadowsKeepTheFactor) {
  BaseScene s(kLambert, "\"mib_light_point\" (\"color\" 0.8 0.6 0.4, \"shadow\" on, \"factor\" 0.4)",
              "object \"blocker\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
              "instance \"b\" \"blocker\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n",
              "\"b\"");
  ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
  double worst = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      double wx = (x + 0.5 - 16) * 0.25, wy = (y + 0.5 - 16) * 0.25;
      if (std::fabs(wx) < 0.5 && std::fabs(wy) < 0.5) continue;
      double c = 2 / std::sqrt(wx * wx + wy * wy + 4), light = std::fabs(wx) < 1 && std::fabs(wy) < 1 ? 0.4 : 1;
      for (int k = 0; k < 3; ++k) {
        double e = kAmbient[k] + kDiffuse[k] * kColor[k] * c * light;
        worst = std::max(worst, std::fabs(s.pixel(x, y)[k] - e) / e);
      }
    }
  EXPECT_LT(worst, 1e-4);
}

// Mode 2: every light but those listed; with the only light listed, ambient alone remains.
TEST(BaseShaders, ExclusiveModeSkipsTheListedLights) {
  BaseScene s("\"mib_illum_lambert\" (\"ambience\" 0.2 0.2 0.2, \"ambient\" 0.5 1 0.25, \"diffuse\" 0.5 1 0.25, "
              "\"mode\" 2, \"lights\" [\"l_i\"])",
              "\"mib_light_point\" (\"color\" 0.8 0.6 0.4)");
  ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
  EXPECT_LT(s.worst([](double, double, double, double, double e[3]) {
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k];
            }),
            1e-6);
}

// A spot light pointing down: full inside the `cone` cosine (20 degrees), fading linearly in
// the cosine to nothing at the light's `spread` (30 degrees).
TEST(BaseShaders, SpotLightFadesBetweenItsConeAndSpread) {
  const double cone = std::cos(20 * M_PI / 180), spread = std::cos(30 * M_PI / 180);
  BaseScene s(kLambert, "\"mib_light_spot\" (\"color\" 0.8 0.6 0.4, \"cone\" " + std::to_string(cone) + ")", "", "",
              "origin 0 0 0 direction 0 0 -1 spread " + std::to_string(spread));
  ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
  EXPECT_LT(s.worst([&](double, double, double, double c, double e[3]) {
              // Straight down, the cosine off the spot's axis is the cosine at the plane.
              double t = c >= cone ? 1 : c <= spread ? 0 : 1 - (cone - c) / (cone - spread);
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + kDiffuse[k] * kColor[k] * c * t;
            }),
            1e-4);
}

// An infinite light along (0, -1, -1): the same cosine, 1 / sqrt(2), everywhere.
TEST(BaseShaders, InfiniteLightIsTheSameEverywhere) {
  BaseScene s(kLambert, "\"mib_light_infinite\" (\"color\" 0.8 0.6 0.4, \"shadow\" on)", "", "", "direction 0 -1 -1");
  ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
  EXPECT_LT(s.worst([](double, double, double, double, double e[3]) {
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + kDiffuse[k] * kColor[k] / std::sqrt(2.0);
            }),
            1e-4);
}

// An 8 x 8 orthographic view down onto z = 0 of what `scene` adds, the base library read.
std::vector<float> renderDown(const std::string& scene, const std::string& camera = "") {
  SessionOptions o;
  o.libraryPaths = {kBaseDir};
  o.includePaths = {kBaseSource};
  SceneRun run(o);
  render::Renderer renderer(run.session->shaders());
  run.session->builder().setRenderHandler(&renderer);
  run.text("link \"base.so\"\n$include \"base.mi\"\n"
           "options \"opt\" samples 0 0 end options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 8 8 " + camera + " end camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
           "object \"up\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "object \"down\" group -4 -4 0 -4 4 0 4 4 0 4 -4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n" + scene);
  EXPECT_TRUE(run.errors().empty()) << run.errors().front();
  return renderer.image().pixels;
}

void expectColor(const std::vector<float>& im, float r, float g, float b, float a) {
  ASSERT_EQ(im.size(), 8u * 8 * 4);
  const float* p = &im[(4 * 8 + 4) * 4];
  EXPECT_NEAR(p[0], r, 1e-6);
  EXPECT_NEAR(p[1], g, 1e-6);
  EXPECT_NEAR(p[2], b, 1e-6);
  EXPECT_NEAR(p[3], a, 1e-6);
}

TEST(BaseShaders, TwosidedPicksBySide) {
  const std::string material = "material \"m\" \"mib_twosided\" (\"front\" 1 0 0 1, \"back\" 0 0 1 1) end material\n";
  expectColor(renderDown(material + "instance \"i\" \"up\" material \"m\" end instance\n"
                         "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n"),
              1, 0, 0, 1);
  expectColor(renderDown(material + "instance \"i\" \"down\" material \"m\" end instance\n"
                         "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n"),
              0, 0, 1, 1);
}

// A pane 1 above a green floor: transparency 0.25 lets a quarter of the floor through the red
// input; opacity 0.25 keeps a quarter of the input.
TEST(BaseShaders, TransparencyAndOpacityBlendWithWhatIsBehind) {
  auto pane = [](const std::string& shader) {
    return "material \"floor\" \"mib_twosided\" (\"front\" 0 1 0 1, \"back\" 0 1 0 1) end material\n"
           "material \"pane\" " + shader + " end material\n"
           "instance \"f\" \"up\" material \"floor\" end instance\n"
           "instance \"p\" \"up\" material \"pane\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"f\" \"p\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  };
  expectColor(renderDown(pane("\"mib_transparency\" (\"input\" 1 0 0 1, \"transp\" 0.25 0.25 0.25 0.25)")), 0.75f,
              0.25f, 0, 1);
  expectColor(renderDown(pane("\"mib_opacity\" (\"input\" 1 0 0 1, \"opacity\" 0.25 0.25 0.25 0.25)")), 0.25f, 0.75f,
              0, 1);
}

// Straight down onto a floor, the mirror direction is straight up, into the environment.
TEST(BaseShaders, ReflectBlendsTheReflectionIn) {
  const std::string sky = "environment \"mib_twosided\" (\"front\" 0 0 1 1, \"back\" 0 0 1 1)";
  for (const char* notrace : {"off", "on"})
    expectColor(renderDown("material \"m\" \"mib_reflect\" (\"input\" 1 0 0 1, \"reflect\" 0.5 0.5 0.5 0, \"notrace\" " +
                               std::string(notrace) + ") end material\n"
                               "instance \"i\" \"up\" material \"m\" end instance\n"
                               "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
                           sky),
                0.5f, 0, 0.5f, 1);
}

TEST(BaseShaders, ColorConversionsSpreadOneNumber) {
  auto convert = [](const std::string& shader) {
    return renderDown("material \"m\" \"" + shader + "\" (\"input\" 1 0.5 0.25 0.5, \"factor\" 2) end material\n"
                      "instance \"i\" \"up\" material \"m\" end instance\n"
                      "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  };
  const float intensity = 2 * (0.299f * 1 + 0.587f * 0.5f + 0.114f * 0.25f), average = 2 * 1.75f / 3;
  expectColor(convert("mib_color_alpha"), 1, 1, 1, 1);
  expectColor(convert("mib_color_average"), average, average, average, average);
  expectColor(convert("mib_color_intensity"), intensity, intensity, intensity, intensity);
}

// Every shader base.mi declares is exported by base.so with the declared version (the
// host's version handshake refuses a mismatch when it binds the shader).
TEST(BaseShaders, BaseMiAndTheLibraryAgree) {
  SessionOptions o;
  o.libraryPaths = {kBaseDir};
  o.includePaths = {kBaseSource};
  SceneRun run(o);
  run.text("link \"base.so\"\n$include \"base.mi\"\n");
  ASSERT_TRUE(run.errors().empty()) << run.errors().front();
  size_t declared = 0;
  for (const auto& [name, declaration] : run.db().declarations()) {
    ++declared;
    run.text("shader \"probe_" + name + "\" \"" + name + "\" ()\n", "probe.mi");
    mi::ShaderCall ref;
    ref.kind = mi::ShaderCall::Kind::Reference;
    ref.name = "probe_" + name;
    plugins::BoundList bound;
    EXPECT_TRUE(run.session->shaders().bind({ref}, bound)) << name;
  }
  EXPECT_TRUE(run.errors().empty()) << run.errors().front();
  EXPECT_GE(declared, 12u);
}

}  // namespace
}  // namespace sandray::test
