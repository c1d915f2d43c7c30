// The base shader library against closed forms: mib_light_point (no falloff, linear
// attenuation, shadow factor), mib_light_spot (cone) and mib_light_infinite lighting
// mib_illum_lambert and mib_illum_phong on a plane, and base.mi against the compiled base.so.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "render/renderer.h"
#include "shader.h"
#include "test_support.h"
#include "texture_file.h"

namespace sandray::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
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

// What the highlights see at plane point (wx, wy): the viewer straight up, the light 2 above
// the origin, the half vector between them.
struct Geometry {
  double l[3], h[3];
  Geometry(double wx, double wy) {
    double d = std::sqrt(wx * wx + wy * wy + 4);
    l[0] = -wx / d, l[1] = -wy / d, l[2] = 2 / d;
    double hn = std::sqrt(l[0] * l[0] + l[1] * l[1] + (l[2] + 1) * (l[2] + 1));
    h[0] = l[0] / hn, h[1] = l[1] / hn, h[2] = (l[2] + 1) / hn;
  }
};

// Unpolarised Fresnel reflectance entering index eta at incidence cosine c.
double fresnel(double c, double eta) {
  double st = std::sqrt(1 - c * c) / eta, ct = std::sqrt(1 - st * st);
  double s = (c - eta * ct) / (c + eta * ct), p = (eta * c - ct) / (eta * c + ct);
  return 0.5 * (s * s + p * p);
}

// Cook and Torrance at the plane: F D G / (pi n.v) with Foley's Beckmann D (n.v = 1 here).
double cookTorrance(const Geometry& g, double m, double eta) {
  double nh = g.h[2], vh = g.h[2], nl = g.l[2];
  double tan2 = (1 - nh * nh) / (nh * nh);
  double d = std::exp(-tan2 / (m * m)) / (4 * m * m * std::pow(nh, 4));
  double shadowing = std::min({1.0, 2 * nh / vh, 2 * nh * nl / vh});
  return fresnel(vh, eta) * d * shadowing / kPi;
}

const char* kPointLight = "\"mib_light_point\" (\"color\" 0.8 0.6 0.4)";

TEST(BaseShaders, BlinnAndCookTorranceAddTheMicrofacetHighlight) {
  BaseScene blinn("\"mib_illum_blinn\" (\"ambience\" 0.2 0.2 0.2, \"ambient\" 0.5 1 0.25, \"diffuse\" 0.5 1 0.25, "
                  "\"specular\" 0.3 0.3 0.3, \"roughness\" 0.3, \"ior\" 1.6, \"lights\" [\"l_i\"])",
                  kPointLight);
  ASSERT_TRUE(blinn.run.errors().empty()) << blinn.run.errors().front();
  EXPECT_LT(blinn.worst([](double wx, double wy, double, double c, double e[3]) {
              double s = cookTorrance(Geometry(wx, wy), 0.3, 1.6);
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + (kDiffuse[k] * c + 0.3 * s) * kColor[k];
            }),
            1e-4);
  BaseScene cooktorr("\"mib_illum_cooktorr\" (\"ambience\" 0.2 0.2 0.2, \"ambient\" 0.5 1 0.25, \"diffuse\" 0.5 1 "
                     "0.25, \"specular\" 0.3 0.3 0.3, \"roughness\" 0.2, \"ior\" 1.2 1.6 3, \"lights\" [\"l_i\"])",
                     kPointLight);
  ASSERT_TRUE(cooktorr.run.errors().empty()) << cooktorr.run.errors().front();
  EXPECT_LT(cooktorr.worst([](double wx, double wy, double, double c, double e[3]) {
              const double eta[3] = {1.2, 1.6, 3};
              for (int k = 0; k < 3; ++k)
                e[k] = kAmbient[k] + (kDiffuse[k] * c + 0.3 * cookTorrance(Geometry(wx, wy), 0.2, eta[k])) * kColor[k];
            }),
            1e-4);
}

// Ward's normalised lobe times the cosine: exp(-((h.u / au)^2 + (h.v / av)^2) / (h.n)^2) /
// (4 pi au av sqrt(n.v n.l)), a = 1 / shiny; along x and y both for explicit tangents and for
// the surface's own directions (a plane without derivatives: the camera's x axis).
TEST(BaseShaders, WardLobesAlongTheirTangents) {
  auto expected = [](double su, double sv) {
    return [su, sv](double wx, double wy, double, double c, double e[3]) {
      Geometry g(wx, wy);
      double au = 1 / su, av = 1 / sv;
      double x = g.h[0] / au, y = g.h[1] / av;
      double w = std::exp(-(x * x + y * y) / (g.h[2] * g.h[2])) / (4 * kPi * au * av * std::sqrt(c)) * c;
      for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + (kDiffuse[k] * c + 0.3 * w) * kColor[k];
    };
  };
  const std::string start = "\"ambience\" 0.2 0.2 0.2, \"ambient\" 0.5 1 0.25, \"diffuse\" 0.5 1 0.25, "
                            "\"glossy\" 0.3 0.3 0.3, ";
  BaseScene isotropic("\"mib_illum_ward\" (" + start + "\"shiny_u\" 4, \"shiny_v\" 4, \"lights\" [\"l_i\"])", kPointLight);
  ASSERT_TRUE(isotropic.run.errors().empty()) << isotropic.run.errors().front();
  EXPECT_LT(isotropic.worst(expected(4, 4)), 1e-4);
  BaseScene along("\"mib_illum_ward\" (" + start +
                      "\"shiny_u\" 2, \"shiny_v\" 6, \"u\" 1 0 0, \"v\" 0 1 0, \"lights\" [\"l_i\"])",
                  kPointLight);
  ASSERT_TRUE(along.run.errors().empty()) << along.run.errors().front();
  EXPECT_LT(along.worst(expected(2, 6)), 1e-4);
  BaseScene deriv("\"mib_illum_ward_deriv\" (" + start + "\"shiny_u\" 2, \"shiny_v\" 6, \"lights\" [\"l_i\"])",
                  kPointLight);
  ASSERT_TRUE(deriv.run.errors().empty()) << deriv.run.errors().front();
  EXPECT_LT(deriv.worst(expected(2, 6)), 1e-4);
}

// Kajiya and Kay on a plane whose hairs run along x (the camera's x axis: no derivatives):
// the hair normal is the plane's, the highlight (1 - (t . h)^2)^(exponent / 2).
TEST(BaseShaders, HairHighlightAcrossItsTangent) {
  BaseScene s("\"mib_illum_hair\" (\"ambience\" 0.2 0.2 0.2, \"ambient\" 0.5 1 0.25, \"diffuse\" 0.5 1 0.25, "
              "\"specular\" 0.3 0.3 0.3, \"exponent\" 12, \"lights\" [\"l_i\"])",
              kPointLight);
  ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
  EXPECT_LT(s.worst([](double wx, double wy, double, double c, double e[3]) {
              Geometry g(wx, wy);
              double spec = std::pow(1 - g.h[0] * g.h[0], 6);
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + (kDiffuse[k] * c + 0.3 * spec) * kColor[k];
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

// A blocker 1 above the plane with mib_shadow_transparency as its shadow shader: under its
// 2 x 2 shadow the light keeps, per channel, t c (t = transp 2 alpha < 1) or (t - 1) + (2 - t) c,
// for the lights the mode filters; the other lights pass unchanged.
TEST(BaseShaders, ShadowTransparencyFiltersTheListedLights) {
  struct Case { const char* mode; bool filtered; };
  for (const Case& c : {Case{"0", true}, Case{"2", false}, Case{"3", true}}) {
    BaseScene s(kLambert, "\"mib_light_point\" (\"color\" 0.8 0.6 0.4, \"shadow\" on)",
                "material \"b_m\" \"mib_twosided\" () shadow \"mib_shadow_transparency\" (\"color\" 0.5 1 0.2 0.5, "
                "\"transp\" 0.6 1.5 0.3, \"mode\" " + std::string(c.mode) + ", \"light\" [\"l_i\"]) end material\n"
                "object \"blocker\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                "instance \"b\" \"blocker\" material \"b_m\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n",
                "\"b\"");
    ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
    const double color[3] = {0.5, 1, 0.2}, transp[3] = {0.6, 1.5, 0.3};
    double worst = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        double wx = (x + 0.5 - 16) * 0.25, wy = (y + 0.5 - 16) * 0.25;
        if (std::fabs(wx) < 0.5 && std::fabs(wy) < 0.5) continue;  // the blocker itself
        bool shadowed = std::fabs(wx) < 1 && std::fabs(wy) < 1;
        double cosTheta = 2 / std::sqrt(wx * wx + wy * wy + 4);
        for (int k = 0; k < 3; ++k) {
          double t = transp[k] * 2 * 0.5, f = t < 1 ? t * color[k] : (t - 1) + (2 - t) * color[k];
          double e = kAmbient[k] + kDiffuse[k] * kColor[k] * cosTheta * (shadowed && c.filtered ? f : 1);
          worst = std::max(worst, std::fabs(s.pixel(x, y)[k] - e) / e);
        }
      }
    EXPECT_LT(worst, 1e-4) << "mode " << c.mode;
  }
}

// mib_light_photometric 2 above the plane with the cosine profile (1000 cd cos(g) tabulated
// every 10 degrees, relative to its largest) and `exponent 2`: at a point at angle g from the
// nadir, lambert gives diffuse x colour x profile(g) x cos(g) / d^2, profile(g) the table's
// linear interpolation; a missing profile file is reported and lights nothing.
TEST(BaseShaders, PhotometricLightFollowsItsProfile) {
  auto scene = [](const std::string& file) {
    return std::make_unique<BaseScene>(kLambert, "\"mib_light_photometric\" (\"color\" 0.8 0.6 0.4, \"profile\" \"lp\")",
                                       "lightprofile \"lp\" format ies file \"" + file + "\" end lightprofile\n", "",
                                       "origin 0 0 0 exponent 2");
  };
  auto lit = scene(std::string(SANDRAY_TEST_CASES) + "/../light_profiles/cosine.ies");
  ASSERT_TRUE(lit->run.errors().empty()) << lit->run.errors().front();
  const double table[10] = {1, 0.984808, 0.939693, 0.866025, 0.766044, 0.642788, 0.5, 0.342020, 0.173648, 0};
  EXPECT_LT(lit->worst([&](double, double, double d, double c, double e[3]) {
              double g = std::acos(c) * 180 / kPi, at = g / 10;
              int i = std::min(8, int(at));
              double profileValue = table[i] + (table[i + 1] - table[i]) * (at - i);
              for (int k = 0; k < 3; ++k) e[k] = kAmbient[k] + kDiffuse[k] * kColor[k] * profileValue * c / (d * d);
            }),
            1e-4);
  auto missing = scene("/nonexistent/profile.ies");
  bool said = false;
  for (const std::string& e : missing->run.errors()) said = said || e.find("cannot read its file \"/nonexistent/profile.ies\"") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_NEAR(missing->pixel(16, 16)[0], kAmbient[0], 1e-6);  // the light gives nothing
}

// An 8 x 8 orthographic view down onto z = 0 of what `scene` adds, the base library read
// (and the test shaders on the paths, for scenes that link them).
std::vector<float> renderDown(const std::string& scene, const std::string& camera = "",
                              const std::vector<std::string>& texturePaths = {}) {
  SessionOptions o;
  o.libraryPaths = {kBaseDir, SANDRAY_TEST_SHADER_DIR};
  o.includePaths = {kBaseSource, SANDRAY_TEST_SHADER_SOURCE};
  SceneRun run(o);
  render::Renderer renderer(run.session->shaders());
  renderer.setTexturePaths(texturePaths);
  run.session->builder().setRenderHandler(&renderer);
  run.text("link \"base.so\"\n$include \"base.mi\"\n"
           "options \"opt\" samples 0 0 end options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 8 8 " + camera + " end camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
           "object \"up\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "object \"down\" group -4 -4 0 -4 4 0 4 4 0 4 -4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           // texture space 0 from -0.5 to 1.5 across the view: pixel x has u = (x + 0.5) / 4 - 0.5
           "object \"uv\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0  -0.5 -0.5 0 1.5 -0.5 0 1.5 1.5 0 -0.5 1.5 0\n"
           "  v 0 t 4 v 1 t 5 v 2 t 6 v 3 t 7 c 0 1 2 3 end group end object\n" + scene);
  EXPECT_TRUE(run.errors().empty()) << run.errors().front();
  return {renderer.image().pixels.begin(), renderer.image().pixels.end()};
}

const float* at(const std::vector<float>& im, int x, int y) { return &im[(size_t(y) * 8 + x) * 4]; }

void expectColor(const std::vector<float>& im, float r, float g, float b, float a, double tolerance = 1e-6) {
  ASSERT_EQ(im.size(), 8u * 8 * 4);
  const float* p = &im[(4 * 8 + 4) * 4];
  EXPECT_NEAR(p[0], r, tolerance);
  EXPECT_NEAR(p[1], g, tolerance);
  EXPECT_NEAR(p[2], b, tolerance);
  EXPECT_NEAR(p[3], a, tolerance);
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

// A pane with `shader` 1 above a green floor.
std::string pane(const std::string& shader) {
  return "material \"floor\" \"mib_twosided\" (\"front\" 0 1 0 1, \"back\" 0 1 0 1) end material\n"
         "material \"pane\" " + shader + " end material\n"
         "instance \"f\" \"up\" material \"floor\" end instance\n"
         "instance \"p\" \"up\" material \"pane\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
         "instgroup \"root\" \"cam_i\" \"f\" \"p\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
}

// A pane 1 above a green floor: transparency 0.25 lets a quarter of the floor through the red
// input; opacity 0.25 keeps a quarter of the input.
TEST(BaseShaders, TransparencyAndOpacityBlendWithWhatIsBehind) {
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

// A material's own environment is what rays leaving it meet where nothing is; other
// materials' rays still meet the camera's.
TEST(BaseShaders, MaterialEnvironmentOverridesTheCameras) {
  const std::string sky = "environment \"mib_twosided\" (\"front\" 0 0 1 1, \"back\" 0 0 1 1)";
  expectColor(renderDown("material \"m\" \"mib_reflect\" (\"input\" 0 0 0 1, \"reflect\" 1 1 1 1)\n"
                         "  environment \"mib_twosided\" (\"front\" 1 0 0 1, \"back\" 1 0 0 1)\nend material\n"
                         "instance \"i\" \"up\" material \"m\" end instance\n"
                         "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
                         sky),
              1, 0, 0, 1);
  expectColor(renderDown("material \"m\" \"mib_reflect\" (\"input\" 0 0 0 1, \"reflect\" 1 1 1 1) end material\n"
                         "instance \"i\" \"up\" material \"m\" end instance\n"
                         "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
                         sky),
              0, 0, 1, 1);
}

// Straight down through a pane a refracted ray goes on unbent whatever the index: half the
// green floor under half the red input; mib_continue shows the floor as it is.
TEST(BaseShaders, RefractAndContinueSeeWhatIsBehind) {
  expectColor(renderDown(pane("\"mib_refract\" (\"input\" 1 0 0 1, \"refract\" 0.5 0.5 0.5 0.5, \"ior\" 1.33)")), 0.5f,
              0.5f, 0, 1);
  expectColor(renderDown(pane("\"mib_continue\" ()")), 0, 1, 0, 1);
}

// mib_dielectric straight down through a pane 2 above a green floor: the ray goes on unbent,
// and inside the material (the 2 units down to the floor) keeps absorb^2 per channel; refract
// 0.8 of that over 0.2 of the red input (the tolerance allows for the ray's start just off the
// pane). With the pane flipped the ray leaves the material: nothing absorbed.
TEST(BaseShaders, DielectricAbsorbsAlongThePathInside) {
  auto scene = [](const std::string& side) {
    return "material \"floor\" \"mib_twosided\" (\"front\" 0 1 0 1, \"back\" 0 1 0 1) end material\n"
           "material \"glass\" \"mib_dielectric\" (\"input\" 1 0 0 1, \"absorb\" 0.5 0.8 0.5 0.9, \"refract\" 0.8, "
           "\"ior\" 1.5) end material\n"
           "instance \"f\" \"up\" material \"floor\" end instance\n"
           "instance \"p\" \"" + side + "\" material \"glass\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"f\" \"p\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  };
  expectColor(renderDown(scene("up")), 0.2f, 0.8f * 0.64f, 0, 0.8f * 0.81f + 0.2f, 1e-4);
  expectColor(renderDown(scene("down")), 0.2f, 0.8f, 0, 1);
}

// Two transparent panes of one material, "show" = 2 x the index ratio (capped at 2): the
// upper surface is entered (1.5), the lower one left (1 / 1.5): 0.5 x 2 + 0.25 x 4 / 3 over a
// black floor.
TEST(BaseShaders, RefractionIndexKnowsWhetherTheRayEntersOrLeaves) {
  expectColor(renderDown("shader \"ri\" \"mib_refraction_index\" (\"mtl_ior\" 1.5)\n"
                         "shader \"show\" \"mib_color_interpolate\" (\"input\" = \"ri.ior\", \"num\" 2, \"color_0\" 0 0 0 0, "
                         "\"color_1\" 2 2 2 2)\n"
                         "material \"glass\" \"mib_transparency\" (\"input\" = \"show\", \"transp\" 0.5 0.5 0.5 0.5) end material\n"
                         "material \"floor\" \"mib_twosided\" (\"front\" 0 0 0 0) end material\n"
                         "instance \"f\" \"up\" material \"floor\" end instance\n"
                         "instance \"a\" \"up\" material \"glass\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
                         "instance \"b\" \"down\" material \"glass\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
                         "instgroup \"root\" \"cam_i\" \"f\" \"a\" \"b\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n"),
              1 + 0.25f * 4 / 3, 1 + 0.25f * 4 / 3, 1 + 0.25f * 4 / 3, 1 + 0.25f * 4 / 3);
}

// mib_volume as the camera's volume, black fog opaque at 20: a floor 10 away keeps half its
// colour, the sky is fog; with `lightrays` the light is dimmed by its distance too.
TEST(BaseShaders, VolumeFogsByDistance) {
  std::vector<float> eye = renderDown("material \"m\" \"mib_twosided\" (\"front\" 1 1 1 1) end material\n"
                                      "instance \"i\" \"up\" material \"m\" transform 2 0 0 0 0 2 0 0 0 0 1 0 0 0 0 1 end instance\n"
                                      "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
                                      "volume \"mib_volume\" (\"color\" 0 0 0, \"max\" 20)");
  expectColor(eye, 0.5f, 0.5f, 0.5f, 1);
  EXPECT_FLOAT_EQ(at(eye, 0, 0)[0], 0.0f);  // beyond the floor (half the view): the fog itself
  EXPECT_FLOAT_EQ(at(eye, 0, 0)[3], 1.0f);
  std::vector<float> lit = renderDown("light \"l\" \"mib_light_point\" (\"color\" 1 1 1) origin 0 0 2 end light\n"
                                      "instance \"l_i\" \"l\" end instance\n"
                                      "material \"m\" \"mib_illum_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"l_i\"]) end material\n"
                                      "instance \"i\" \"up\" material \"m\" end instance\n"
                                      "instgroup \"root\" \"cam_i\" \"l_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
                                      "volume \"mib_volume\" (\"color\" 0 0 0, \"max\" 20, \"lightrays\" on)");
  const double d = std::sqrt(0.5 * 0.5 * 2 + 4), expected = (2 / d) * (1 - d / 20) * 0.5;
  EXPECT_NEAR(at(lit, 4, 4)[0], expected, 1e-5);
}

// Ambient occlusion beside an endless wall: whatever the distance, the wall hides exactly
// the half of any mirror-symmetric set of directions that leans towards it (0.5 in the
// limit; 256 low-discrepancy samples get within 0.03). Out of reach (max_distance below the
// distance to the wall) nothing is hidden.
TEST(BaseShaders, AmbientOcclusionBesideAWall) {
  auto render = [](const std::string& reach) {
    return renderDown("object \"wall\" group 0 -100 0 0 100 0 0 100 100 0 -100 100 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                      "material \"m\" \"mib_amb_occlusion\" (\"samples\" 256, \"spread\" 1, \"max_distance\" " + reach + ") end material\n"
                      "instance \"f\" \"up\" material \"m\" end instance\n"
                      "instance \"w\" \"wall\" end instance\n"
                      "instgroup \"root\" \"cam_i\" \"f\" \"w\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  };
  std::vector<float> near = render("0");
  for (int x : {0, 2, 5, 7}) EXPECT_NEAR(at(near, x, 4)[0], 0.5f, 0.03f) << x;
  std::vector<float> limited = render("0.2");
  for (int x : {0, 2, 5, 7}) EXPECT_FLOAT_EQ(at(limited, x, 4)[0], 1.0f) << x;
}

// A ceiling 1 above the floor that eye rays see through (mib_transparency) but probes meet:
// a probe at cos c (cosine-distributed, density 2c) meets it at 1 / c and counts
// (1 / (c M))^falloff open within M = 2, fully open beyond; the open share is
// c0^2 + 2 c0 (1 - c0) = 0.75 for falloff 1 and c0^2 + 2 c0^2 ln(1 / c0) for falloff 2, c0 = 1 / M.
TEST(BaseShaders, AmbientOcclusionFallsOffWithDistance) {
  auto render = [](const std::string& falloff) {
    return renderDown("material \"m\" \"mib_amb_occlusion\" (\"samples\" 256, \"spread\" 1, \"max_distance\" 2, "
                      "\"falloff\" " + falloff + ") end material\n"
                      "material \"clear\" \"mib_transparency\" (\"input\" 0 0 0 0, \"transp\" 1 1 1 1) end material\n"
                      "instance \"f\" \"up\" material \"m\" end instance\n"
                      "instance \"c\" \"down\" material \"clear\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 1 end instance\n"
                      "instgroup \"root\" \"cam_i\" \"f\" \"c\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  };
  const double c0 = 0.5;
  expectColor(render("1"), 0.75f, 0.75f, 0.75f, 0.75f, 0.02);
  const float two = float(c0 * c0 + 2 * c0 * c0 * std::log(1 / c0));
  expectColor(render("2"), two, two, two, two, 0.02);
}

// Beside the wall x = 0 with max_distance 0, the open rays are the cosine-distributed ones
// away from it, whose directions sum to S (+-2 / (3 pi), 0, 1 / 3) for S samples: the bent normal
// normalize((0, 0, 1) + S (2 / (3 pi), 0, 1 / 3)) as 0.5 n + 0.5 (mode 2, world space); mode 1
// takes the environment (uniform 0.8 here) along the open half: 0.5 x 0.8 x bright.
TEST(BaseShaders, AmbientOcclusionBentNormalAndEnvironmentModes) {
  auto render = [](const std::string& mode) {
    return renderDown("object \"wall\" group 0 -100 0 0 100 0 0 100 100 0 -100 100 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
                      "material \"m\" \"mib_amb_occlusion\" (\"samples\" 256, \"spread\" 1, \"bright\" 1 0.5 1 1, "
                      "\"output_mode\" " + mode + ", \"occlusion_in_alpha\" on) end material\n"
                      "instance \"f\" \"up\" material \"m\" end instance\n"
                      "instance \"w\" \"wall\" end instance\n"
                      "instgroup \"root\" \"cam_i\" \"f\" \"w\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
                      "environment \"mib_twosided\" (\"front\" 0.8 0.8 0.8 1, \"back\" 0.8 0.8 0.8 1)");
  };
  std::vector<float> bent = render("2");
  const double sx = 256 * 2 / (3 * kPi), sz = 1 + 256.0 / 3, len = std::hypot(sx, sz);
  for (int x : {2, 5}) {
    const double side = x < 4 ? -1 : 1;  // the open half is away from the wall at x = 0
    EXPECT_NEAR(at(bent, x, 4)[0], 0.5 + 0.5 * side * sx / len, 0.02) << x;
    EXPECT_NEAR(at(bent, x, 4)[1], 0.5, 0.02) << x;
    EXPECT_NEAR(at(bent, x, 4)[2], 0.5 + 0.5 * sz / len, 0.02) << x;
    EXPECT_NEAR(at(bent, x, 4)[3], 0.5, 0.03) << x;  // the open share
  }
  std::vector<float> env = render("1");
  for (int x : {2, 5}) {
    EXPECT_NEAR(at(env, x, 4)[0], 0.5 * 0.8, 0.02) << x;
    EXPECT_NEAR(at(env, x, 4)[1], 0.5 * 0.8 * 0.5, 0.02) << x;
  }
}

// Labels: the wall is tagged 5. Including only label 5 keeps it occluding (half open),
// including only 7 or excluding 5 passes it (all open), and id_nonself 5 lets a floor that
// is labelled 5 as well ignore it.
TEST(BaseShaders, AmbientOcclusionLabelFilters) {
  auto open = [](const std::string& ids, const char* floorTag) {
    std::vector<float> im = renderDown(
        "object \"wall\" tag 5 group 0 -100 0 0 100 0 0 100 100 0 -100 100 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
        "object \"floor\" tag " + std::string(floorTag) + " group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
        "material \"m\" \"mib_amb_occlusion\" (\"samples\" 256, \"spread\" 1, " + ids + ") end material\n"
        "instance \"f\" \"floor\" material \"m\" end instance\n"
        "instance \"w\" \"wall\" end instance\n"
        "instgroup \"root\" \"cam_i\" \"f\" \"w\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
    return im.size() == 8u * 8 * 4 ? at(im, 5, 4)[0] : -1.0f;
  };
  EXPECT_NEAR(open("\"id_inclexcl\" 5", "1"), 0.5, 0.03);
  EXPECT_NEAR(open("\"id_inclexcl\" 7", "1"), 1, 1e-6);
  EXPECT_NEAR(open("\"id_inclexcl\" -5", "1"), 1, 1e-6);
  EXPECT_NEAR(open("\"id_nonself\" 5", "1"), 0.5, 0.03);
  EXPECT_NEAR(open("\"id_nonself\" 5", "5"), 1, 1e-6);
}

// mib_lens_clamp on a floor of (0.25, 0.5, 0.75): per component from [0.3, 0.7] onto [0, 1];
// with `luminance`, the colour scaled so its luminance maps the same way, or the floor colour
// below the floor.
TEST(BaseShaders, LensClampMapsOntoTheUnitInterval) {
  const std::string floor = "material \"m\" \"mib_twosided\" (\"front\" 0.25 0.5 0.75 1) end material\n"
                            "instance \"i\" \"up\" material \"m\" end instance\n"
                            "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  expectColor(renderDown(floor, "lens \"mib_lens_clamp\" (\"floor\" 0.3, \"ceiling\" 0.7)"), 0, 0.5f, 1, 1);
  const float l = 0.299f * 0.25f + 0.587f * 0.5f + 0.114f * 0.75f, k = (l - 0.3f) / 0.4f / l;
  expectColor(renderDown(floor, "lens \"mib_lens_clamp\" (\"floor\" 0.3, \"ceiling\" 0.7, \"luminance\" on)"), 0.25f * k,
              0.5f * k, 0.75f * k, 1);
  expectColor(renderDown(floor, "lens \"mib_lens_clamp\" (\"floor\" 0.5, \"ceiling\" 0.7, \"luminance\" on, "
                                "\"floor_color\" 1 0 1 1)"),
              1, 0, 1, 1);
}

// mib_lens_stencil over a stencil image of constant value: 0.6 in [0.2, 1] casts the ray and
// keeps half of it over the floor colour; 0.6 below a floor of 0.7 gives the floor colour.
TEST(BaseShaders, LensStencilBlendsByTheStencil) {
  std::string error;
  const std::string file = writeTexture("stencil", std::vector<float>(16, 0.6f), error);
  ASSERT_FALSE(file.empty()) << error;
  const std::string scene = "scalar texture \"st\" \"" + file + "\"\n"
                            "material \"m\" \"mib_twosided\" (\"front\" 1 1 1 1) end material\n"
                            "instance \"i\" \"up\" material \"m\" end instance\n"
                            "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  const float w = (0.6f - 0.2f) / 0.8f;
  expectColor(renderDown(scene, "lens \"mib_lens_stencil\" (\"floor\" 0.2, \"ceiling\" 1, \"floor_color\" 0 0 1 1, \"stencil\" \"st\")"),
              w, w, w + (1 - w), 1);
  expectColor(renderDown(scene, "lens \"mib_lens_stencil\" (\"floor\" 0.7, \"ceiling\" 1, \"floor_color\" 0 0 1 1, \"stencil\" \"st\")"),
              0, 0, 1, 1);
  std::remove(file.c_str());
}

// mib_color_mix's modes, layer after layer over the base, by the manual's formulas.
TEST(BaseShaders, ColorMixCompositesItsLayers) {
  auto mix = [](const std::string& layers) {
    return renderDown("material \"m\" \"mib_color_mix\" (" + layers + ") end material\n"
                      "instance \"i\" \"up\" material \"m\" end instance\n"
                      "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  };
  // mix 0.25 of red over blue, then add half of (0, 1, 0, 0)
  expectColor(mix("\"num\" 2, \"color_base\" 0 0 1 1, \"mode_0\" 1, \"weight_0\" 0.25, \"color_0\" 1 0 0 1, "
                  "\"mode_1\" 2, \"weight_1\" 0.5, \"color_1\" 0 1 0 0"),
              0.25f, 0.5f, 0.75f, 1);
  // blend: A (1 - B.a w) + B w with B = (0.5, 0.5, 0, 0.5), w = 0.8; then a bounded add
  const float keep = 1 - 0.5f * 0.8f;
  expectColor(mix("\"num\" 2, \"color_base\" 1 0 0 1, \"mode_0\" 0, \"weight_0\" 0.8, \"color_0\" 0.5 0.5 0 0.5, "
                  "\"mode_1\" 3, \"weight_1\" 1, \"color_1\" 1 0 0 0"),
              std::min(1.0f, keep + 0.4f + 1), 0.4f, 0, keep + 0.4f);
  // multiply, then take the alpha of the last layer
  expectColor(mix("\"num\" 2, \"color_base\" 0.5 1 1 1, \"mode_0\" 4, \"weight_0\" 0.5, \"color_0\" 1 0.5 0 1, "
                  "\"mode_1\" 6, \"color_1\" 0 0 0 0.3"),
              0.25f, 0.25f, 0, 0.3f);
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

const char* kChecker = "\"xsize\" 0.5, \"ysize\" 0.5, \"zsize\" 0.5, "
                       "\"color000\" 0 0 0 1, \"color001\" 0 0 1 1, \"color010\" 0 1 0 1, \"color011\" 0 1 1 1, "
                       "\"color100\" 1 0 0 1, \"color101\" 1 0 1 1, \"color110\" 1 1 0 1, \"color111\" 1 1 1 1";

// Texture space 0 through mib_texture_vector into the checkerboard: which eighth of the unit
// cube (x, y, z below or above their sizes) picks the colour; the pattern repeats.
TEST(BaseShaders, CheckerboardOfTextureSpaceZero) {
  std::vector<float> im = renderDown("shader \"coords\" \"mib_texture_vector\" (\"select\" 0)\n"
                                     "material \"m\" \"mib_texture_checkerboard\" (\"coord\" = \"coords\", " +
                                     std::string(kChecker) + ") end material\n"
                                     "instance \"i\" \"uv\" material \"m\" end instance\n"
                                     "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      float u = (x + 0.5f) / 4 - 0.5f, v = (y + 0.5f) / 4 - 0.5f;
      bool ux = u - std::floor(u) >= 0.5f, vy = v - std::floor(v) >= 0.5f;
      EXPECT_FLOAT_EQ(at(im, x, y)[0], ux ? 1.0f : 0.0f) << x << "," << y;
      EXPECT_FLOAT_EQ(at(im, x, y)[1], vy ? 1.0f : 0.0f) << x << "," << y;
      EXPECT_FLOAT_EQ(at(im, x, y)[2], 0.0f);
    }
}

// The point in world or object space, projected to xy: the instance shifts object space by
// 0.25 in x, which moves pixel centres (at k + 0.5) across the checker's 0.6 boundary.
TEST(BaseShaders, TextureVectorPicksTheSpace) {
  auto render = [](int space, int select = -1, const char* object = "up") {
    return renderDown("shader \"coords\" \"mib_texture_vector\" (\"select\" " + std::to_string(select) +
                      ", \"selspace\" " + std::to_string(space) + ", \"project\" 2)\n"
                      "material \"m\" \"mib_texture_checkerboard\" (\"coord\" = \"coords\", \"xsize\" 0.6, \"ysize\" 0.6, "
                      "\"zsize\" 0.6, \"color000\" 0 0 0 1, \"color100\" 1 0 0 1) end material\n"
                      "instance \"i\" \"" + std::string(object) + "\" material \"m\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0.25 0 0 1 end instance\n"
                      "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  };
  EXPECT_FLOAT_EQ(at(render(2), 4, 4)[0], 0.0f);  // world x 0.5: below 0.6
  EXPECT_FLOAT_EQ(at(render(1), 4, 4)[0], 1.0f);  // object x 0.75: above
  // A texture space the hit does not have (the uv object has one) falls back to the point.
  EXPECT_FLOAT_EQ(at(render(1, 5, "uv"), 4, 4)[0], 1.0f);
}

// mib_texture_remap into the checkerboard: repeat 2 with alternate in x, torus in y, as the
// manual describes it (repeat only inside [0, 1), every other copy mirrored; torus wraps).
TEST(BaseShaders, TextureRemapRepeatsMirrorsAndWraps) {
  std::vector<float> im = renderDown("shader \"coords\" \"mib_texture_vector\" (\"select\" 0)\n"
                                     "shader \"remapped\" \"mib_texture_remap\" (\"input\" = \"coords\", \"repeat\" 2 2 0, "
                                     "\"alt_x\" on, \"torus_y\" on)\n"
                                     "material \"m\" \"mib_texture_checkerboard\" (\"coord\" = \"remapped\", \"xsize\" 0.3, "
                                     "\"ysize\" 0.3, \"zsize\" 0.5, \"color000\" 0 0 0 1, \"color010\" 0 1 0 1, "
                                     "\"color100\" 1 0 0 1, \"color110\" 1 1 0 1) end material\n"
                                     "instance \"i\" \"uv\" material \"m\" end instance\n"
                                     "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      double u = (x + 0.5) / 4 - 0.5, v = (y + 0.5) / 4 - 0.5;
      if (u >= 0 && u < 1) {
        double copy = std::floor(2 * u);
        u = 2 * u - copy;
        if (int(copy) % 2 == 1) u = 1 - u;
      }
      if (v >= 0 && v < 1) v = 2 * v - std::floor(2 * v);
      v -= std::floor(v);                      // torus
      double checkerU = u - std::floor(u);     // the checkerboard's own repetition
      EXPECT_FLOAT_EQ(at(im, x, y)[0], checkerU >= 0.3 ? 1.0f : 0.0f) << x << "," << y;
      EXPECT_FLOAT_EQ(at(im, x, y)[1], v >= 0.3 ? 1.0f : 0.0f) << x << "," << y;
    }
}

TEST(BaseShaders, PolkadotsAndPolkaspheres) {
  for (const char* shader : {"mib_texture_polkadot", "mib_texture_polkasphere"}) {
    std::vector<float> im = renderDown("shader \"coords\" \"mib_texture_vector\" (\"select\" 0)\n"
                                       "material \"m\" \"" + std::string(shader) + "\" (\"coord\" = \"coords\", \"radius\" 0.3, "
                                       "\"fgcolor\" 1 1 1 1, \"bgcolor\" 0 0 0 1) end material\n"
                                       "instance \"i\" \"uv\" material \"m\" end instance\n"
                                       "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        float u = (x + 0.5f) / 4 - 0.5f, v = (y + 0.5f) / 4 - 0.5f;
        float du = u - std::floor(u) - 0.5f, dv = v - std::floor(v) - 0.5f;
        // texture space 0 has z = 0, half a cell below the sphere's centre
        float dz = std::string(shader) == "mib_texture_polkasphere" ? -0.5f : 0.0f;
        bool inside = du * du + dv * dv + dz * dz < 0.09f;
        EXPECT_FLOAT_EQ(at(im, x, y)[0], inside ? 1.0f : 0.0f) << shader << " " << x << "," << y;
      }
  }
}

// A texture named relatively is found along the texture path (-texture_path), in its order,
// before the working folder: the same image as from its absolute name.
TEST(BaseShaders, RelativeTextureNamesAreFoundAlongTheTexturePath) {
  const std::vector<float> texels = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1};
  std::string error;
  const std::string file = writeTexture("texture_path", texels, error);
  ASSERT_FALSE(file.empty()) << error;
  const std::string folder = file.substr(0, file.rfind('/')), name = file.substr(file.rfind('/') + 1);
  auto scene = [](const std::string& texture) {
    return "color texture \"t\" \"" + texture + "\"\n"
           "shader \"coords\" \"mib_texture_vector\" (\"select\" 0)\n"
           "material \"m\" \"mib_texture_lookup\" (\"tex\" \"t\", \"coord\" = \"coords\") end material\n"
           "instance \"i\" \"uv\" material \"m\" end instance\n"
           "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  };
  const std::vector<float> absolute = renderDown(scene(file));
  EXPECT_GT(at(absolute, 2, 2)[3], 0.5f);  // the texture is seen
  EXPECT_EQ(renderDown(scene(name), "", {"/nonexistent", folder}), absolute);
  std::remove(file.c_str());
}

// An image at texture space 0: the texels of a 2 x 2 image inside [0, 1), nothing outside;
// mib_texture_lookup2 repeats it `factor` times.
TEST(BaseShaders, TextureLookupsReadTheImageInsideTheUnitSquare) {
  const std::vector<float> texels = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1};  // bottom red green, top blue white
  std::string error;
  const std::string file = writeTexture("base_texture", texels, error);
  ASSERT_FALSE(file.empty()) << error;
  std::vector<float> im = renderDown("color texture \"t\" \"" + file + "\"\n"
                                     "shader \"coords\" \"mib_texture_vector\" (\"select\" 0)\n"
                                     "material \"m\" \"mib_texture_lookup\" (\"tex\" \"t\", \"coord\" = \"coords\") end material\n"
                                     "instance \"i\" \"uv\" material \"m\" end instance\n"
                                     "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  // Bilinear between texel centres (0.25, 0.75), repeating: the lookup's closed form.
  auto bilinear = [&](float u, float v, int k) {
    auto axis = [](float t, int& i0, int& i1, float& w1) {
      float x = t * 2 - 0.5f, f = std::floor(x);
      w1 = x - f;
      i0 = ((int(f) % 2) + 2) % 2;
      i1 = (i0 + 1) % 2;
    };
    int u0, u1, v0, v1;
    float wu, wv;
    axis(u, u0, u1, wu);
    axis(v, v0, v1, wv);
    auto texel = [&](int i, int j) { return texels[size_t(j * 2 + i) * 4 + k]; };
    return (1 - wu) * (1 - wv) * texel(u0, v0) + wu * (1 - wv) * texel(u1, v0) + (1 - wu) * wv * texel(u0, v1) +
           wu * wv * texel(u1, v1);
  };
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      float u = (x + 0.5f) / 4 - 0.5f, v = (y + 0.5f) / 4 - 0.5f;
      bool inside = u >= 0 && u < 1 && v >= 0 && v < 1;
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(at(im, x, y)[k], inside ? bilinear(u, v, k) : 0.0f, 1e-5) << x << "," << y << " " << k;
    }
  // mib_texture_filter_lookup filters as every lookup does: the same image.
  std::vector<float> filtered = renderDown("color texture \"t\" \"" + file + "\"\n"
                                           "shader \"coords\" \"mib_texture_vector\" (\"select\" 0)\n"
                                           "material \"m\" \"mib_texture_filter_lookup\" (\"tex\" \"t\", \"coord\" = \"coords\") end material\n"
                                           "instance \"i\" \"uv\" material \"m\" end instance\n"
                                           "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  EXPECT_EQ(filtered, im);
  std::vector<float> twice = renderDown("color texture \"t\" \"" + file + "\"\n"
                                        "material \"m\" \"mib_texture_lookup2\" (\"tex\" \"t\", \"factor\" 2) end material\n"
                                        "instance \"i\" \"uv\" material \"m\" end instance\n"
                                        "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      float u = 2 * ((x + 0.5f) / 4 - 0.5f), v = 2 * ((y + 0.5f) / 4 - 0.5f);
      EXPECT_NEAR(at(twice, x, y)[0], bilinear(u - std::floor(u), v - std::floor(v), 0), 1e-5) << x << "," << y;
    }
  std::remove(file.c_str());
}

// The colour a material made of texture shader `shader` shows at the view's centre.
std::vector<float> textureColor(const std::string& shader) {
  std::vector<float> im = renderDown("shader \"t\" " + shader + "\n"
                                     "material \"m\" \"mib_twosided\" (\"front\" = \"t\") end material\n"
                                     "instance \"i\" \"up\" material \"m\" end instance\n"
                                     "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  const float* p = at(im, 4, 4);
  return {p[0], p[1], p[2], p[3]};
}

// Linear Rec. 709 back to CIE xyY.
void toChromaticity(const std::vector<float>& c, double* x, double* y, double* luminance) {
  double X = 0.4124564 * c[0] + 0.3575761 * c[1] + 0.1804375 * c[2];
  double Y = 0.2126729 * c[0] + 0.7151522 * c[1] + 0.0721750 * c[2];
  double Z = 0.0193339 * c[0] + 0.1191920 * c[1] + 0.9503041 * c[2];
  *x = X / (X + Y + Z), *y = Y / (X + Y + Z), *luminance = Y;
}

// The CIE's published chromaticities of D50, D65 and D75, and of Planck's radiator (the
// Planckian locus) at 3000, 5000, 6500 and 10000 K; luminance = intensity. The blackbody's
// tolerance allows for the analytic fit to the observer it integrates against.
TEST(BaseShaders, TemperaturesGiveTheirPublishedChromaticities) {
  struct Point { double kelvin, x, y; };
  for (const Point& d : {Point{5003, 0.3457, 0.3585}, Point{6504, 0.3127, 0.3290}, Point{7504, 0.2990, 0.3149}}) {
    double x, y, luminance;
    toChromaticity(textureColor("\"mib_cie_d\" (\"temperature\" " + std::to_string(d.kelvin) + ", \"intensity\" 2)"), &x,
                   &y, &luminance);
    EXPECT_NEAR(x, d.x, 5e-4) << d.kelvin;
    EXPECT_NEAR(y, d.y, 5e-4) << d.kelvin;
    EXPECT_NEAR(luminance, 2, 1e-4) << d.kelvin;
  }
  for (const Point& b : {Point{3000, 0.4369, 0.4041}, Point{5000, 0.3451, 0.3516}, Point{6500, 0.3135, 0.3236},
                         Point{10000, 0.2807, 0.2884}}) {
    double x, y, luminance;
    toChromaticity(textureColor("\"mib_blackbody\" (\"temperature\" " + std::to_string(b.kelvin) + ")"), &x, &y,
                   &luminance);
    EXPECT_NEAR(x, b.x, 2e-3) << b.kelvin;
    EXPECT_NEAR(y, b.y, 2e-3) << b.kelvin;
    EXPECT_NEAR(luminance, 1, 1e-4) << b.kelvin;
  }
}

// Texture space 0's u of pixel x (v of pixel y) on the "uv" object of renderDown.
double pixelU(int x) { return (x + 0.5) / 4 - 0.5; }

// The mean of |2 noise(2^k p) - 1| over three octaves weighted 2^-k, p = (u, v, 0) / 0.5,
// squared: strength 1, power 2, written here from the shader API's noise.
TEST(BaseShaders, TurbulenceSumsOctavesOfNoise) {
  std::vector<float> im = renderDown(
      "shader \"space0\" \"mib_texture_vector\" (\"select\" 0)\n"
      "shader \"turbulence\" \"mib_texture_turbulence\" (\"coord\" = \"space0\", \"spacing\" 0.5, \"power\" 2, "
      "\"iteration\" 3)\n"
      "shader \"grey\" \"mib_color_interpolate\" (\"input\" = \"turbulence\", \"num\" 2, \"color_0\" 0 0 0 0, "
      "\"color_1\" 1 1 1 1)\n"
      "material \"m\" \"mib_twosided\" (\"front\" = \"grey\") end material\n"
      "instance \"i\" \"uv\" material \"m\" end instance\n"
      "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_EQ(im.size(), 8u * 8 * 4);
  double spread = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      double sum = 0, weights = 0, weight = 1, scale = 1;
      for (int k = 0; k < 3; ++k, weight /= 2, scale *= 2) {
        miVector p{float(pixelU(x) / 0.5 * scale), float(pixelU(y) / 0.5 * scale), 0};
        sum += weight * std::fabs(2 * mi_noise_3d(&p) - 1);
        weights += weight;
      }
      double expected = std::pow(sum / weights, 2);
      EXPECT_NEAR(at(im, x, y)[0], expected, 1e-5) << x << "," << y;
      spread = std::max(spread, double(std::fabs(at(im, x, y)[0] - at(im, 0, 0)[0])));
    }
  EXPECT_GT(spread, 0.01);  // not a constant
}

// A wave 0.1 + 0.3 cos(2 pi u) as the height under a sun straight above a diffuse plane: the
// normal (0, 0, 1) + factor (u_basis dh_u + v_basis dh_v), dh = h(c) - h(c + step), lights
// the plane by its z over its length. mib_passthrough_bump_map does it ahead of the material
// in a shader list with mib_bump_basis's triangle basis (4, 0, 0), (0, 4, 0); mib_bump_map2
// along the object's own bump vectors (1, 0, 0), (0, 1, 0) with its fixed step 0.001.
TEST(BaseShaders, BumpMapsTiltTheNormalAgainstTheTextureGradient) {
  const std::string common =
      "shader \"at\" \"mib_texture_vector\" (\"select\" -11)\n"
      "color texture \"waves\" \"mib_texture_wave\" (\"coord\" = \"at\", \"amplitude_x\" 0.3, \"offset\" 0.1)\n"
      "shader \"space0\" \"mib_texture_vector\" (\"select\" 0)\n"
      "shader \"basis\" \"mib_bump_basis\" (\"project\" 0, \"ntex\" 0)\n"
      "shader \"lit\" \"mib_illum_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"sun_i\"])\n"
      "light \"sun\" \"mib_light_infinite\" (\"color\" 1 1 1) direction 0 0 -1 end light\n"
      "instance \"sun_i\" \"sun\" end instance\n"
      "object \"bumped\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0  -0.5 -0.5 0 1.5 -0.5 0 1.5 1.5 0 -0.5 1.5 0  1 0 0 0 1 0\n"
      "  v 0 t 4 8 9 v 1 t 5 8 9 v 2 t 6 8 9 v 3 t 7 8 9 c 0 1 2 3 end group end object\n";
  auto height = [](double u) { return 0.1 + 0.3 * std::cos(2 * kPi * u); };
  auto lit = [&](int x, double basis, double step, double factor) {
    double u = pixelU(x), tilt = factor * basis * (height(u) - height(u + step));
    return 1 / std::sqrt(1 + tilt * tilt);
  };
  std::vector<float> passthrough = renderDown(
      common +
      "material \"m\" \"mib_passthrough_bump_map\" (\"u\" = \"basis.u\", \"v\" = \"basis.v\", \"coord\" = \"space0\", "
      "\"step\" 0.01 0.01 0, \"factor\" 10, \"tex\" \"waves\") \"mib_illum_lambert\" (\"diffuse\" 1 1 1, \"lights\" "
      "[\"sun_i\"]) end material\n"
      "instance \"i\" \"uv\" material \"m\" end instance\n"
      "instgroup \"root\" \"cam_i\" \"sun_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  std::vector<float> map2 = renderDown(
      common + "material \"m\" \"mib_bump_map2\" (\"factor\" 200, \"tex\" \"waves\", \"color\" = \"lit\") end material\n"
               "instance \"i\" \"bumped\" material \"m\" end instance\n"
               "instgroup \"root\" \"cam_i\" \"sun_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  // mib_bump_map bends the normal when it is evaluated: here as the u tangent of a Ward
  // material with no glossy part, which then lights the bent normal.
  std::vector<float> map = renderDown(
      common +
      "shader \"bump\" \"mib_bump_map\" (\"u\" = \"basis.u\", \"v\" = \"basis.v\", \"coord\" = \"space0\", "
      "\"step\" 0.01 0.01 0, \"factor\" 10, \"tex\" \"waves\")\n"
      "material \"m\" \"mib_illum_ward\" (\"diffuse\" 1 1 1, \"shiny_u\" 5, \"shiny_v\" 10, \"u\" = \"bump\", "
      "\"v\" 0 1 0, \"lights\" [\"sun_i\"]) end material\n"
      "instance \"i\" \"uv\" material \"m\" end instance\n"
      "instgroup \"root\" \"cam_i\" \"sun_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_EQ(passthrough.size(), 8u * 8 * 4);
  ASSERT_EQ(map2.size(), 8u * 8 * 4);
  ASSERT_EQ(map.size(), 8u * 8 * 4);
  double darkest = 1;
  for (int x = 0; x < 8; ++x) {
    EXPECT_NEAR(at(passthrough, x, 3)[0], lit(x, 4, 0.01, 10), 1e-4) << x;
    EXPECT_NEAR(at(map, x, 3)[0], lit(x, 4, 0.01, 10), 1e-4) << x;
    // bump_map2 reads the texture at frac(u): the wave is periodic, the same height.
    EXPECT_NEAR(at(map2, x, 3)[0], lit(x, 1, 0.001, 200), 1e-4) << x;
    darkest = std::min({darkest, double(at(passthrough, x, 3)[0]), double(at(map2, x, 3)[0])});
  }
  EXPECT_LT(darkest, 0.95);  // the bumps show
}

// An empty view whose environment is `shader` over the shader texture "coords" (t_coord: the
// lookup coordinate as a colour), and what it shows at pixel (x, y).
std::vector<float> environment(const std::string& shader) {
  return renderDown("link \"test_shaders.so\"\n$include \"test_shaders.mi\"\n"
                    "color texture \"coords\" \"t_coord\" ()\n"
                    "color texture \"blue\" \"mib_twosided\" (\"front\" 0 0 1 1, \"back\" 0 0 1 1)\n"
                    "instgroup \"root\" \"cam_i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
                    "environment " + shader);
}

void expectCoordinate(const std::vector<float>& im, int x, int y, double u, double v, const std::string& what) {
  ASSERT_EQ(im.size(), 8u * 8 * 4) << what;
  EXPECT_NEAR(at(im, x, y)[0], u, 1e-5) << what;
  EXPECT_NEAR(at(im, x, y)[1], v, 1e-5) << what;
}

// Longitude about +Y from +Z (a quarter turn to -X), latitude from the south pole; rotate / pi
// of a turn added; a zero dir takes the eye rays' own (0, 0, -1).
TEST(BaseShaders, SphericalLookupMapsLongitudeAndLatitude) {
  struct Case { const char* dir; double rotate, u, v; };
  for (const Case& c : {Case{"0 0 1", 0, 0, 0.5}, Case{"-1 0 0", 0, 0.25, 0.5}, Case{"1 0 0", 0, 0.75, 0.5},
                        Case{"0 0 -1", 0, 0.5, 0.5}, Case{"0 1 1", 0, 0, 0.75}, Case{"-1 0 0", 0.5, 0.25 + 0.5 / kPi, 0.5},
                        Case{"0 0 0", 0, 0.5, 0.5}}) {
    std::vector<float> im = environment("\"mib_lookup_spherical\" (\"dir\" " + std::string(c.dir) +
                                        ", \"rotate\" " + std::to_string(c.rotate) + ", \"tex\" \"coords\")");
    expectCoordinate(im, 3, 5, c.u, c.v, c.dir);
  }
}

// The box of `size` around the origin, left through the face its ray meets first: +x at
// (1 - (y + 1) / 2, (z + 1) / 2), +z at ((x + 1) / 2, (y + 1) / 2), -y at (1 - (x + 1) / 2,
// (z + 1) / 2) (coordinates over the half sizes); cube1 puts face k at (k + u) / 6.
TEST(BaseShaders, CubeLookupsFindTheFaceTheRayLeavesBy) {
  struct Case { const char* point; const char* dir; const char* size; int face; double u, v; };
  for (const Case& c : {Case{"0 0 0", "1 0 0", "2 2 2", 1, 0.5, 0.5}, Case{"0 0 0", "0.5 0.25 1", "2 2 2", 3, 0.75, 0.625},
                        Case{"0.2 0 0", "0 -1 0", "4 2 2", 4, 0.45, 0.5}, Case{"0 0 0", "-1 0.5 0.25", "0 0 0", 0, 0.75, 0.625}}) {
    const std::string where = "\"point\" " + std::string(c.point) + ", \"dir\" " + c.dir + ", \"size\" " + c.size;
    std::vector<float> strip = environment("\"mib_lookup_cube1\" (" + where + ", \"tex\" \"coords\")");
    expectCoordinate(strip, 2, 2, (c.face + c.u) / 6, c.v, c.dir);
  }
  // cube6: the face's own texture; only +x carries the coordinates here, -z is blue.
  const std::string faces = "\"tex_mx\" \"blue\", \"tex_px\" \"coords\", \"tex_my\" \"blue\", \"tex_py\" \"blue\", "
                            "\"tex_mz\" \"blue\", \"tex_pz\" \"blue\"";
  expectCoordinate(environment("\"mib_lookup_cube6\" (\"dir\" 1 0.5 -0.5, \"size\" 2 2 2, " + faces + ")"), 2, 2,
                   1 - (0.5 + 1) / 2, (-0.5 + 1) / 2, "+x");
  expectColor(environment("\"mib_lookup_cube6\" (\"dir\" 0 0 -1, \"size\" 2 2 2, " + faces + ")"), 0, 0, 1, 1);
}

// The pixel centre over the resolution (times 0.9999), zoomed twice, panned by -0.5: the left
// quarter falls outside (transparent black) unless torus_u wraps it.
TEST(BaseShaders, BackgroundLookupFollowsTheRaster) {
  for (bool torus : {false, true}) {
    std::vector<float> im = environment("\"mib_lookup_background\" (\"zoom\" 2 2 0, \"pan\" -0.5 0 0, \"torus_u\" " +
                                        std::string(torus ? "on" : "off") + ", \"tex\" \"coords\")");
    ASSERT_EQ(im.size(), 8u * 8 * 4);
    for (int x = 0; x < 8; ++x) {
      double u = -0.5 + 2 * (x + 0.5) / 8 * 0.9999, v = 2 * (0.5 / 8) * 0.9999;
      if (torus) u -= std::floor(u);
      bool inside = u >= 0 && u < 1;
      EXPECT_NEAR(at(im, x, 0)[0], inside ? u : 0, 1e-5) << x;
      EXPECT_NEAR(at(im, x, 0)[1], inside ? v : 0, 1e-5) << x;
      EXPECT_NEAR(at(im, x, 0)[3], inside ? 1 : 0, 1e-6) << x;
    }
  }
}

// xform (row vectors) takes world (x, y, z) to (x / 20, z / 20, y / 4): the eye rays, straight
// down from z = 10, cross the unit cylinder and leave it at x = wx / 20, y = -sqrt(1 - x^2),
// z = wy / 4: u = atan2(y, x) / 2 pi (from +x, counterclockwise), v = (z + 1) / 2.
TEST(BaseShaders, CylindricalLookupOfTheCanonicalCylinder) {
  std::vector<float> im = environment(
      "\"mib_lookup_cylindrical\" (\"xform\" 0.05 0 0 0  0 0 0.25 0  0 0.05 0 0  0 0 0 1, \"tex\" \"coords\")");
  ASSERT_EQ(im.size(), 8u * 8 * 4);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      double wx = x - 3.5, wy = y - 3.5, cx = wx / 20, cy = -std::sqrt(1 - cx * cx);
      double angle = std::atan2(cy, cx) + 2 * kPi;
      expectCoordinate(im, x, y, angle / (2 * kPi), (wy / 4 + 1) / 2, std::to_string(x) + "," + std::to_string(y));
    }
  // A cut from pi to 1.5 pi keeps the left half (x < 0) only, stretched over u.
  std::vector<float> cut = environment("\"mib_lookup_cylindrical\" (\"xform\" 0.05 0 0 0  0 0 0.25 0  0 0.05 0 0  "
                                       "0 0 0 1, \"begin\" 3.14159265, \"end\" 4.71238898, \"tex\" \"coords\")");
  double cx = -3.5 / 20, angle = std::atan2(-std::sqrt(1 - cx * cx), cx) + 2 * kPi;
  expectCoordinate(cut, 0, 4, (angle - kPi) / (0.5 * kPi), (0.5 / 4 + 1) / 2, "cut");
  EXPECT_EQ(at(cut, 7, 4)[3], 0.0f);
}

// Without final gathering mib_fg_occlusion gives its parameter; mib_bent_normal_env looks up
// the environment shader along the bent normal the colour encodes, 2 c - 1 = (-1, 0, 0): the
// spherical map's (0.25, 0.5), times occlusion 0.5 and strength 2.
TEST(BaseShaders, FinalGatherOcclusionAndBentNormalEnvironment) {
  std::vector<float> fg = textureColor("\"mib_fg_occlusion\" (\"result_when_fg_is_off\" 0.3 0.6 0.9 1)");
  EXPECT_NEAR(fg[0], 0.3, 1e-6);
  EXPECT_NEAR(fg[1], 0.6, 1e-6);
  EXPECT_NEAR(fg[2], 0.9, 1e-6);
  std::vector<float> im = renderDown("link \"test_shaders.so\"\n$include \"test_shaders.mi\"\n"
                                     "color texture \"coords\" \"t_coord\" ()\n"
                                     "shader \"sky\" \"mib_lookup_spherical\" (\"tex\" \"coords\")\n"
                                     "material \"m\" \"mib_bent_normal_env\" (\"bent_normals\" 0 0.5 0.5 1, \"occlusion\" 0.5 0.5 0.5 1, "
                                     "\"strength\" 2, \"environment\" \"sky\") end material\n"
                                     "instance \"i\" \"up\" material \"m\" end instance\n"
                                     "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  expectColor(im, 0.25f, 0.5f, 0, 1, 1e-5);
}

// mib_lightmap_sample: the cosine-weighted light of the front (flip 0), none from the back of
// the plane (flip 1), the two added (flip 2). The photon and light-map writing shaders are
// callable and say that sandray does not run their passes.
TEST(BaseShaders, LightmapSampleAndThePhotonShaders) {
  for (const char* flip : {"0", "1", "2"}) {
    BaseScene s(std::string("\"mib_lightmap_sample\" (\"flip\" ") + flip + ", \"lights\" [\"l_i\"])", kPointLight);
    ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
    const bool lit = std::string(flip) != "1";
    EXPECT_LT(s.worst([lit](double, double, double, double c, double e[3]) {
                for (int k = 0; k < 3; ++k) e[k] = lit ? kColor[k] * c : 0;
              }),
              1e-4)
        << flip;
  }
  for (const char* shader : {"mib_photon_basic", "mib_lightmap_write"}) {
    BaseScene s(std::string("\"") + shader + "\" ()", kPointLight);
    ASSERT_TRUE(s.run.errors().empty()) << s.run.errors().front();
    bool said = false;
    for (const std::string& w : s.run.warnings()) said = said || w.find(std::string(shader) + ": sandray") != std::string::npos;
    EXPECT_TRUE(said) << shader;
    EXPECT_EQ(s.pixel(16, 16)[3], 0.0f) << shader;
  }
}

// mib_ray_marcher as the camera's volume over t_point (the point as a colour, alpha 0) on
// eye rays from z = 10 down to the floor: the mean of the point along the ray is its
// midpoint, exact for a linear integrand at any sample count and subdivision; laid over the
// floor's green.
TEST(BaseShaders, RayMarcherAveragesAlongTheRay) {
  for (const char* settings : {"\"num\" 2", "\"num\" 7, \"subdiv\" 3, \"contrast\" 0.01 0.01 0.01 0.01",
                               "\"distance\" 0.5"}) {
    std::vector<float> im = renderDown("link \"test_shaders.so\"\n$include \"test_shaders.mi\"\n"
                                       "shader \"where\" \"t_point\" ()\n"
                                       "material \"m\" \"mib_twosided\" (\"front\" 0 1 0 1) end material\n"
                                       "instance \"i\" \"up\" material \"m\" end instance\n"
                                       "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
                                       std::string("volume \"mib_ray_marcher\" (\"shader\" \"where\", ") + settings + ")");
    ASSERT_EQ(im.size(), 8u * 8 * 4);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        double wx = x - 3.5, wy = y - 3.5;
        EXPECT_NEAR(at(im, x, y)[0], wx, 1e-4) << settings;
        EXPECT_NEAR(at(im, x, y)[1], wy + 1, 1e-4) << settings;
        EXPECT_NEAR(at(im, x, y)[2], 5, 1e-3) << settings;
        EXPECT_NEAR(at(im, x, y)[3], 1, 1e-6) << settings;
      }
  }
}

// Glossy reflection straight down under a blue sky: every jittered ray sees the sky, so the
// result is the base material + base weight (normal incidence) x sky x environment_color.
TEST(BaseShaders, GlossyReflectionAddsWhatItsRaysSee) {
  for (const char* spread : {"0", "0.2"}) {
    std::vector<float> im = renderDown(
        "shader \"red\" \"mib_twosided\" (\"front\" 1 0 0 1, \"back\" 1 0 0 1)\n"
        "material \"m\" \"mib_glossy_reflection\" (\"base_material\" \"red\", \"reflection_color\" 0.5 0.5 0.5 0.5, "
        "\"environment_color\" 0.5 0.5 0.5 0.5, \"reflection_base_weight\" 0.5, \"reflection_edge_weight\" 1, "
        "\"samples\" 8, \"u_spread\" " + std::string(spread) + ", \"v_spread\" " + spread + ") end material\n"
        "instance \"i\" \"up\" material \"m\" end instance\n"
        "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n",
        "environment \"mib_twosided\" (\"front\" 0 0 1 1, \"back\" 0 0 1 1)");
    expectColor(im, 1, 0, 0.25f, 1.25f, 1e-5);
  }
}

// Glossy refraction straight down through a pane 2 above a green floor: the rays go on
// unbent; within max_distance 4 they keep (1 - 2 / 4)^2 of the floor and show the deep
// material (blue) for the rest; beyond max_distance 1 only the deep material; the back side
// shows the back material.
TEST(BaseShaders, GlossyRefractionFadesIntoTheDeepMaterial) {
  auto scene = [](const std::string& settings, const char* side) {
    return "shader \"blue\" \"mib_twosided\" (\"front\" 0 0 1 1, \"back\" 0 0 1 1)\n"
           "shader \"yellow\" \"mib_twosided\" (\"front\" 1 1 0 1, \"back\" 1 1 0 1)\n"
           "material \"floor\" \"mib_twosided\" (\"front\" 0 1 0 1, \"back\" 0 1 0 1) end material\n"
           "material \"glass\" \"mib_glossy_refraction\" (\"deep_material\" \"blue\", \"back_material\" \"yellow\", "
           "\"ior\" 1.3, \"samples\" 4, \"u_spread\" 0, \"v_spread\" 0, " + settings + ") end material\n"
           "instance \"f\" \"up\" material \"floor\" end instance\n"
           "instance \"p\" \"" + std::string(side) + "\" material \"glass\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -2 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"f\" \"p\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n";
  };
  expectColor(renderDown(scene("\"max_distance\" 0", "up")), 0, 1, 0, 1, 1e-5);
  expectColor(renderDown(scene("\"max_distance\" 4, \"falloff\" 2", "up")), 0, 0.25f, 0.75f, 1, 1e-4);
  expectColor(renderDown(scene("\"max_distance\" 1", "up")), 0, 0, 1, 1, 1e-5);
  expectColor(renderDown(scene("\"max_distance\" 0", "down")), 1, 1, 0, 1, 1e-5);
}

// select -10: the raster position over the resolution, whatever the surface.
TEST(BaseShaders, TextureVectorOfTheBackground) {
  std::vector<float> im = renderDown("link \"test_shaders.so\"\n$include \"test_shaders.mi\"\n"
                                     "shader \"screen\" \"mib_texture_vector\" (\"select\" -10)\n"
                                     "color texture \"coords\" \"t_coord\" ()\n"
                                     "material \"m\" \"mib_texture_lookup\" (\"tex\" \"coords\", \"coord\" = \"screen\") end material\n"
                                     "instance \"i\" \"up\" material \"m\" end instance\n"
                                     "instgroup \"root\" \"cam_i\" \"i\" end instgroup\nrender \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_EQ(im.size(), 8u * 8 * 4);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_NEAR(at(im, x, y)[0], (x + 0.5) / 8, 1e-5);
      EXPECT_NEAR(at(im, x, y)[1], (y + 0.5) / 8, 1e-5);
    }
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
  EXPECT_GE(declared, 67u);
  // Every declaration with parameters has its struct checked against sandray-decl2h's
  // reading of base.mi when the library compiles (declared_layout.h).
  std::string sources;
  for (const auto& entry : std::filesystem::directory_iterator(kBaseSource))
    if (entry.path().extension() == ".c") {
      std::ifstream in(entry.path());
      sources += std::string(std::istreambuf_iterator<char>(in), {});
    }
  for (const auto& [name, declaration] : run.db().declarations()) {
    if (declaration->params.empty()) continue;
    EXPECT_NE(sources.find("BASE_PARAMS_MATCH(" + name + ","), std::string::npos) << name << " has no layout check";
  }
}

}  // namespace
}  // namespace sandray::test
