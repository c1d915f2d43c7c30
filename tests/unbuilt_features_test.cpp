// What a scene asks for that sandray does not render yet is named in a warning at the render
// statement, once per feature, at the first element that asks, and only when the render
// reaches that element (render/unbuilt_features.h).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "render/renderer.h"
#include "test_support.h"

namespace sandray::test {
namespace {

const std::string kDeclarations = std::string(SANDRAY_TEST_SHADER_SOURCE) + "/test_shaders.mi";

struct Rendered {
  std::vector<std::string> unbuilt;  // the warnings about unbuilt features
  std::vector<std::string> errors;
  bool imageRendered = false;
};

// Renders a 4x4 image of a quad with `material`, `options`, `camera` and `instance` statements
// added, and `extra` elements (whose instances `members` adds to the root group).
Rendered render(const std::string& options, const std::string& extra = "", const std::string& members = "",
                const std::string& material = "", const std::string& instance = "", const std::string& camera = "") {
  SessionOptions o;
  o.libraryPaths = {SANDRAY_TEST_SHADER_DIR};
  SceneRun run(o);
  render::Renderer renderer(run.session->shaders());
  run.session->builder().setRenderHandler(&renderer);
  run.text("link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n" +
           "options \"opt\" samples 0 0\n" + options + "\nend options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 4 4\n" + camera + "\nend camera\n"
           "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -5 1 end instance\n"
           "material \"m\" \"t_const\" (\"value\" 1 1 1 1)\n" + material + "\nend material\n"
           "object \"quad\" group -3 -2 0 3 -2 0 3 2 0 -3 2 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"q\" \"quad\" material \"m\"\n" + instance + "\nend instance\n" + extra +
           "instgroup \"root\" \"cam_i\" \"q\" " + members + " end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n",
           "scene.mi");
  Rendered r;
  for (const std::string& w : run.warnings())
    if (w.find("not built yet") != std::string::npos) r.unbuilt.push_back(w);
  r.errors = run.errors();
  r.imageRendered = renderer.image().width == 4 && renderer.image().pixels.size() == 64 &&
                    renderer.image().pixels[(4 * 2 + 2) * 4] == 1.0f;
  return r;
}

bool says(const Rendered& r, const std::string& text) {
  for (const std::string& w : r.unbuilt)
    if (w.find(text) != std::string::npos) return true;
  return false;
}
std::string all(const Rendered& r) {
  std::string s;
  for (const std::string& w : r.unbuilt) s += w + "\n";
  return s;
}

TEST(UnbuiltFeatures, AnOrdinaryScenesRenderSaysNothing) {
  Rendered r = render("");
  EXPECT_TRUE(r.errors.empty());
  EXPECT_TRUE(r.imageRendered);
  EXPECT_TRUE(r.unbuilt.empty()) << all(r);
}

TEST(UnbuiltFeatures, IndirectLightOptionsAreNamedWhereTheyAreWritten) {
  Rendered r = render("finalgather on\nglobillum on\ncaustic 3");
  EXPECT_TRUE(r.imageRendered);  // rendered without them
  ASSERT_EQ(r.unbuilt.size(), 3u) << all(r);
  EXPECT_TRUE(says(r, "scene.mi:4:1: render: final gathering: not built yet, the image has no indirect light from it "
                      "(options \"opt\")"))
      << all(r);
  EXPECT_TRUE(says(r, "scene.mi:5:1: render: global illumination")) << all(r);
  EXPECT_TRUE(says(r, "scene.mi:6:1: render: caustics")) << all(r);
}

TEST(UnbuiltFeatures, StringOptionsAndModesCountAsSwitchingOn) {
  EXPECT_TRUE(says(render("\"finalgather\" on"), "final gathering"));
  EXPECT_TRUE(says(render("finalgather fastlookup"), "final gathering"));
  EXPECT_TRUE(render("finalgather off\nglobillum off\ncaustic 0\n\"caustic\" off").unbuilt.empty());
  // The last statement of a name wins.
  EXPECT_TRUE(render("finalgather on\n\"finalgather\" off").unbuilt.empty());
}

TEST(UnbuiltFeatures, DiagnosticsStateShadersAndOldFrameBuffersInTheOptions) {
  Rendered r = render("diagnostic samples on\ndiagnostic grid object 1\nstate \"t_const\" ()\nframe buffer 0 \"rgba\"\n"
                      "irradiance particles on\ninheritance \"t_const\"");
  ASSERT_TRUE(r.errors.empty()) << r.errors.front();
  EXPECT_TRUE(r.imageRendered);
  EXPECT_TRUE(says(r, "render: diagnostic modes: not built yet, the image is rendered as usual (options \"opt\" and 1 more)"))
      << all(r);
  EXPECT_TRUE(says(r, "render: state shaders: not built yet, they do not run")) << all(r);
  EXPECT_TRUE(says(r, "irradiance particles")) << all(r);
  EXPECT_TRUE(says(r, "inheritance shaders")) << all(r);
  EXPECT_TRUE(render("diagnostic samples off\ndiagnostic grid off").unbuilt.empty());
}

TEST(UnbuiltFeatures, MotionBlurOnlyWhenTheShutterOpensOnSomethingThatMoves) {
  const std::string moving = "motion transform 1 0 0 0 0 1 0 0 0 0 1 0 0.5 0 0 1";
  Rendered open = render("shutter 0 1", "", "", "", moving);
  ASSERT_EQ(open.unbuilt.size(), 1u) << all(open);
  EXPECT_TRUE(says(open, "render: motion blur: not built yet")) << all(open);
  EXPECT_TRUE(says(open, "(instance \"q\")")) << all(open);
  EXPECT_TRUE(render("", "", "", "", moving).unbuilt.empty());                  // no shutter
  EXPECT_TRUE(render("shutter 0.5 0.5", "", "", "", moving).unbuilt.empty());   // closed
  EXPECT_TRUE(render("shutter 1\nmotion off", "", "", "", moving).unbuilt.empty());
  EXPECT_TRUE(render("shutter 1").unbuilt.empty());                             // nothing moves
  // Motion vectors of an object's vertices move it too.
  const std::string vectors =
      "object \"mv\" group 0 0 0 1 0 0 0 1 0 0.1 0 0 v 0 m 3 v 1 m 3 v 2 m 3 c 0 1 2 end group end object\n"
      "instance \"mv_i\" \"mv\" material \"m\" end instance\n";
  Rendered mv = render("shutter 1", vectors, "\"mv_i\"");
  EXPECT_TRUE(says(mv, "motion blur: not built yet")) << all(mv);
  EXPECT_TRUE(says(mv, "(object \"mv\")")) << all(mv);
}

TEST(UnbuiltFeatures, MaterialSlotsAreNamedUnlessTheOptionsSwitchThemOff) {
  const std::string slots = "displace \"t_const\" ()\ncontour \"t_const\" ()\nlightmap \"t_const\" ()";
  Rendered r = render("", "", "", slots);
  EXPECT_TRUE(r.imageRendered);
  ASSERT_EQ(r.unbuilt.size(), 3u) << all(r);
  EXPECT_TRUE(says(r, "render: displacement: not built yet, displaced surfaces are rendered undisplaced (material "
                      "\"m\")"))
      << all(r);
  EXPECT_TRUE(says(r, "contour rendering")) << all(r);
  EXPECT_TRUE(says(r, "light maps")) << all(r);
  Rendered off = render("displace off\nlightmap off", "", "", slots);
  ASSERT_EQ(off.unbuilt.size(), 1u) << all(off);
  EXPECT_TRUE(says(off, "contour rendering")) << all(off);
}

TEST(UnbuiltFeatures, LightsWithShadowMapsAndObjectShapes) {
  const std::string lights =
      "light \"sm\" \"t_const\" () origin 0 0 -3 shadowmap on end light\n"
      "instance \"sm_i\" \"sm\" end instance\n"
      "light \"ol\" \"t_const\" () origin 0 0 -3 user 2 2 end light\n"
      "instance \"ol_i\" \"ol\" end instance\n"
      "light \"vis\" \"t_const\" () origin 0 0 -3 rectangle 1 0 0 0 1 0 2 2 visible on end light\n"
      "instance \"vis_i\" \"vis\" end instance\n";
  Rendered r = render("", lights, "\"sm_i\" \"ol_i\" \"vis_i\"");
  ASSERT_EQ(r.unbuilt.size(), 3u) << all(r);
  EXPECT_TRUE(says(r, "render: visible area lights: not built yet, their shapes are not seen by eye rays (light \"vis\")"))
      << all(r);
  EXPECT_TRUE(says(r, "render: shadow maps: not built yet, these lights cast ray-traced shadows instead (light \"sm\")"))
      << all(r);
  EXPECT_TRUE(says(r, "user area lights: not built yet")) << all(r);
  EXPECT_TRUE(says(r, "(light \"ol\")")) << all(r);
  // Shadow maps switched off in the options, or no shadows at all: nothing to miss.
  EXPECT_EQ(render("shadowmap off", lights, "\"sm_i\"").unbuilt.size(), 0u);
  EXPECT_EQ(render("shadow off", lights, "\"sm_i\"").unbuilt.size(), 0u);
  // Lights the root group does not reach do not count.
  EXPECT_TRUE(render("", lights).unbuilt.empty());
}

TEST(UnbuiltFeatures, GeometryThatIsNotRenderedIsCountedOncePerObject) {
  const std::string surfaces =
      "object \"ff\" basis \"b\" bezier 1 group 0 0 0 1 0 0 0 1 0 1 1 0 v 0 v 1 v 2 v 3\n"
      "  surface \"s\" \"m\" 0 1 0 1 \"b\" 0 1 \"b\" 0 1 0 1 2 3 end group end object\n"
      "object \"ff2\" basis \"b\" bezier 1 group 0 0 0 1 0 0 0 1 0 1 1 0 v 0 v 1 v 2 v 3\n"
      "  surface \"s\" \"m\" 0 1 0 1 \"b\" 0 1 \"b\" 0 1 0 1 2 3 end group end object\n"
      "instance \"ff_a\" \"ff\" end instance\ninstance \"ff_b\" \"ff\" end instance\n"
      "instance \"ff2_i\" \"ff2\" end instance\n"
      "object \"sub\" subdivision surface \"s\" end subdivision surface end object\n"
      "instance \"sub_i\" \"sub\" end instance\n"
      "object \"hairy\" hair end hair end object\ninstance \"hairy_i\" \"hairy\" end instance\n"
      "object \"onDemand\" file \"elsewhere.mi\" end object\ninstance \"onDemand_i\" \"onDemand\" end instance\n";
  Rendered r = render("", surfaces, "\"ff_a\" \"ff_b\" \"ff2_i\" \"sub_i\" \"hairy_i\" \"onDemand_i\"");
  ASSERT_TRUE(r.errors.empty()) << r.errors.front();
  EXPECT_TRUE(r.imageRendered);
  ASSERT_EQ(r.unbuilt.size(), 4u) << all(r);
  // Two objects with surfaces, one instanced twice: "and 1 more".
  EXPECT_TRUE(says(r, "render: free-form surfaces: not built yet, they are not rendered (object \"ff\" and 1 more)"))
      << all(r);
  EXPECT_TRUE(says(r, "subdivision surfaces: not built yet")) << all(r);
  EXPECT_TRUE(says(r, "render: hair: not built yet, it is not rendered (object \"hairy\")")) << all(r);
  EXPECT_TRUE(says(r, "objects read from files on demand")) << all(r);
  // Declared but not in the root group: nothing to say.
  EXPECT_TRUE(render("", surfaces).unbuilt.empty()) << all(render("", surfaces));
}

TEST(UnbuiltFeatures, CameraFrameBuffersPassesAndFields) {
  Rendered r = render("field even", "", "", "", "",
                      "framebuffer \"fb\" datatype \"rgba\" filename \"fb.exr\"\npass \"p\"\nlookat 0 0 0 0 1 0");
  ASSERT_EQ(r.unbuilt.size(), 4u) << all(r);
  EXPECT_TRUE(says(r, "the camera's lookat: not built yet")) << all(r);
  EXPECT_TRUE(says(r, "render: user frame buffers and frame buffers other than the primary one and depth: not built "
                      "yet, they are neither rendered nor written (camera \"cam\")"))
      << all(r);
  // The primary buffer and a depth buffer are rendered, and a buffer with no file is missed
  // by no one: nothing to say about them.
  EXPECT_TRUE(render("", "", "", "", "",
                     "framebuffer \"main\" datatype \"rgba\" primary on\nframebuffer \"d\" datatype \"z\"\n"
                     "framebuffer \"u\" datatype \"rgba\" user on")
                  .unbuilt.empty());
  EXPECT_TRUE(says(r, "render passes")) << all(r);
  EXPECT_TRUE(says(r, "render: field rendering: not built yet, whole frames are rendered (options \"opt\")")) << all(r);
  EXPECT_TRUE(render("field off").unbuilt.empty());
}

}  // namespace
}  // namespace sandray::test
