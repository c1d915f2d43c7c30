// Object and instance flags decide which rays see an object and which rays from it see
// others (render/ray_visibility.h), checked against closed forms on one scene: a floor at
// z = 0 under a point light at (0, 0, 8), a green card at z = 2 over the floor's middle
// ([-1, 1]^2), a red card at z = 10 behind the orthographic camera (only reflections see it).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/ray_visibility.h"
#include "render/renderer.h"
#include "test_support.h"

namespace sandray::test {
namespace {

const std::string kDeclarations = std::string(SANDRAY_TEST_SHADER_SOURCE) + "/test_shaders.mi";

struct Pixel {
  float r, g, b, a;
};

struct FlagScene {
  std::string floorMaterial = "lambert";  // or "mirror"
  std::string floorFlags, cardFlags, cardObjectFlags;
  std::string cardInGroup;  // flags of a group instance around the card instance; empty: no group
};

// Renders the scene; pixel (x, y) of the 16 x 16 image covers [-4 + x/2, -3.5 + x/2] in x.
struct Rendered {
  std::vector<float> pixels;
  std::vector<std::string> errors;
  Pixel at(int x, int y) const {
    const float* p = &pixels[(size_t(y) * 16 + x) * 4];
    return Pixel{p[0], p[1], p[2], p[3]};
  }
};

Rendered render(const FlagScene& s) {
  SessionOptions o;
  o.libraryPaths = {SANDRAY_TEST_SHADER_DIR};
  SceneRun run(o);
  render::Renderer renderer(run.session->shaders());
  run.session->builder().setRenderHandler(&renderer);
  const std::string cardInstance = "instance \"card_i\" \"card\" " + s.cardFlags + " end instance\n";
  run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n" +
           "options \"opt\" samples 0 0 trace depth 2 2 4 end options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 16 16 end camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
           "light \"lamp\" \"t_point_light\" (\"color\" 1 1 1, \"shadow\" on) origin 0 0 8 end light\n"
           "instance \"lamp_i\" \"lamp\" end instance\n"
           "material \"lambert\" \"t_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"lamp_i\"]) end material\n"
           "material \"mirror\" \"t_mirror\" (\"base\" 0 0 0 1, \"k\" 1) end material\n"
           "material \"green\" \"t_const\" (\"value\" 0 1 0 1) end material\n"
           "material \"red\" \"t_const\" (\"value\" 1 0 0 1) end material\n"
           "object \"floor\" group -4 -4 0 4 -4 0 4 4 0 -4 4 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "object \"card\" " + s.cardObjectFlags +
           " group -1 -1 2 1 -1 2 1 1 2 -1 1 2 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "object \"sky\" group -5 -5 10 5 -5 10 5 5 10 -5 5 10 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"floor_i\" \"floor\" material \"" + s.floorMaterial + "\" " + s.floorFlags + " end instance\n" +
           "instance \"sky_i\" \"sky\" material \"red\" end instance\n" +
           (s.cardInGroup.empty() ? "" : "instgroup \"g\" \"card_i\" end instgroup\n") +
           "material \"card_m\" \"t_const\" (\"value\" 0 1 0 1) end material\n" + cardInstance +
           (s.cardInGroup.empty() ? "" : "instance \"g_i\" \"g\" " + s.cardInGroup + " end instance\n") +
           "instgroup \"root\" \"cam_i\" \"lamp_i\" \"floor_i\" \"sky_i\" " +
           (s.cardInGroup.empty() ? "\"card_i\"" : "\"g_i\"") + " end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n");
  Rendered r;
  r.errors = run.errors();
  r.pixels.assign(renderer.image().pixels.begin(), renderer.image().pixels.end());
  if (r.pixels.size() != 16 * 16 * 4) r.pixels.assign(16 * 16 * 4, -1.0f);
  return r;
}

// The card's material comes with its instance in every scene but the object-flag ones.
FlagScene card(const std::string& flags) {
  FlagScene s;
  s.cardFlags = "material \"green\" " + flags;
  return s;
}

// Lambert's cosine under the light at (0, 0, 8) for pixel (x, y)'s centre on the floor.
float lit(int x, int y) {
  const float px = -4 + 0.5f * (x + 0.5f), py = -4 + 0.5f * (y + 0.5f);
  return 8 / std::sqrt(px * px + py * py + 64);
}

constexpr int kMiddle = 8, kCorner = 1;  // a pixel under the card and one far from it

TEST(RayVisibility, ByDefaultEveryRaySeesEverything) {
  Rendered r = render(card(""));
  ASSERT_TRUE(r.errors.empty()) << r.errors.front();
  EXPECT_FLOAT_EQ(r.at(kMiddle, kMiddle).g, 1.0f);  // the card, in front of the floor
  EXPECT_NEAR(r.at(kCorner, kCorner).r, lit(kCorner, kCorner), 1e-5);
}

TEST(RayVisibility, AnInvisibleCardStillCastsItsShadow) {
  Rendered r = render(card("visible off"));
  EXPECT_FLOAT_EQ(r.at(kMiddle, kMiddle).r, 0.0f);  // the floor, in the card's shadow
  EXPECT_FLOAT_EQ(r.at(kMiddle, kMiddle).a, 1.0f);
  EXPECT_NEAR(r.at(kCorner, kCorner).r, lit(kCorner, kCorner), 1e-5);
  for (const char* noShadow : {"visible off shadow off", "visible off shadow 2", "visible off shadow 0"}) {
    Rendered lit_ = render(card(noShadow));
    EXPECT_NEAR(lit_.at(kMiddle, kMiddle).r, lit(kMiddle, kMiddle), 1e-5) << noShadow;
  }
  // `shadow 1`: casts, does not receive: the card's shadow is back.
  EXPECT_FLOAT_EQ(render(card("visible off shadow 1")).at(kMiddle, kMiddle).r, 0.0f);
}

TEST(RayVisibility, AFloorThatReceivesNoShadowsIsLitUnderTheCard) {
  FlagScene s = card("visible off");
  s.floorFlags = "shadow 1";
  EXPECT_NEAR(render(s).at(kMiddle, kMiddle).r, lit(kMiddle, kMiddle), 1e-5);
}

TEST(RayVisibility, ReflectionsSeeWhatCastsIntoThem) {
  FlagScene s = card("visible off");
  s.floorMaterial = "mirror";
  Rendered r = render(s);
  EXPECT_FLOAT_EQ(r.at(kMiddle, kMiddle).g, 1.0f);  // the invisible card, in the mirror
  EXPECT_FLOAT_EQ(r.at(kCorner, kCorner).r, 1.0f);  // the red card behind the camera
  // Not cast into reflections (mode 2), or not traced at all: the mirror shows what is behind it.
  for (const char* hidden : {"visible off reflection 2", "visible off trace off", "visible off reflection off"}) {
    s.cardFlags = std::string("material \"green\" ") + hidden;
    Rendered h = render(s);
    EXPECT_FLOAT_EQ(h.at(kMiddle, kMiddle).r, 1.0f) << hidden;
    EXPECT_FLOAT_EQ(h.at(kMiddle, kMiddle).g, 0.0f) << hidden;
  }
  // `trace off reflection 1`: the mode of its own wins over `trace`.
  s.cardFlags = "material \"green\" visible off trace off reflection 1";
  EXPECT_FLOAT_EQ(render(s).at(kMiddle, kMiddle).g, 1.0f);
  // `trace off` on the mirror hides it from others' secondary rays, not them from its own.
  s.cardFlags = "material \"green\" visible off";
  s.floorFlags = "trace off";
  EXPECT_FLOAT_EQ(render(s).at(kMiddle, kMiddle).g, 1.0f);
  // A mirror that does not receive reflections (mode 1) shows none: its base colour, black.
  s.cardFlags = "material \"green\" visible off";
  s.floorFlags = "reflection 1";
  Rendered none = render(s);
  EXPECT_FLOAT_EQ(none.at(kMiddle, kMiddle).g, 0.0f);
  EXPECT_FLOAT_EQ(none.at(kCorner, kCorner).r, 0.0f);
}

TEST(RayVisibility, InstanceFlagsWinOverTheObjectsAndTheNearestInstanceOverGroups) {
  FlagScene s;
  s.cardObjectFlags = "visible off";
  s.cardFlags = "material \"green\"";
  EXPECT_FLOAT_EQ(render(s).at(kMiddle, kMiddle).g, 0.0f);  // the object's own flag
  s.cardFlags = "material \"green\" visible on";
  EXPECT_FLOAT_EQ(render(s).at(kMiddle, kMiddle).g, 1.0f);  // the instance's wins
  // A group instance's flag reaches the card unless the card's instance has its own ...
  FlagScene g = card("");
  g.cardInGroup = "visible off";
  EXPECT_FLOAT_EQ(render(g).at(kMiddle, kMiddle).g, 0.0f);
  g = card("visible on");
  g.cardInGroup = "visible off";
  EXPECT_FLOAT_EQ(render(g).at(kMiddle, kMiddle).g, 1.0f);
  // ... and `override` makes the group instance's win over it.
  g.cardInGroup = "visible off override";
  EXPECT_FLOAT_EQ(render(g).at(kMiddle, kMiddle).g, 0.0f);
}

TEST(RayVisibility, FlagsResolveToMasks) {
  using render::VisibilityFlags;
  VisibilityFlags none;
  EXPECT_EQ(none.resolve().seenBy, 31u);
  EXPECT_EQ(none.resolve().sees, 30u);
  VisibilityFlags f;
  f.visible = 0;
  f.shadow = 2;
  f.reflection = 1;
  const render::RayVisibility v = f.resolve();
  EXPECT_EQ(v.seenBy, render::kReflectionRays | render::kRefractionRays | render::kTransparencyRays);
  EXPECT_EQ(v.sees, render::kShadowRays | render::kRefractionRays | render::kTransparencyRays);
  EXPECT_EQ(v.maskFor(render::kReflectionRays), 0u);
  EXPECT_EQ(v.maskFor(render::kShadowRays), render::kShadowRays);
}

}  // namespace
}  // namespace sandray::test
