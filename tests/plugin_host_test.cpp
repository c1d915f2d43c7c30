// The plugin host end to end: link, declarations, version handshake, calls,
// shader graphs, phenomena, lifecycle, messages, with a real shader library
// (tests/shaders/test_shaders.c) loaded through dlopen.
#include <dlfcn.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <thread>

#include "plugins/element_views.h"
#include "shader.h"
#include "test_support.h"

namespace sandray::test {
namespace {

const std::string kShaderDir = SANDRAY_TEST_SHADER_DIR;
const std::string kDeclarations = std::string(SANDRAY_TEST_SHADER_SOURCE) + "/test_shaders.mi";

std::string preamble() { return "link \"test_shaders.so\"\n$include \"" + kDeclarations + "\"\n"; }

SessionOptions withLibraryPath() {
  SessionOptions o;
  o.libraryPaths = {kShaderDir};
  o.verbosity = 5;
  return o;
}

// Keeps test_shaders.so loaded beyond a session (its log lives in the library).
class PinnedLibrary {
 public:
  PinnedLibrary() : handle_(dlopen((kShaderDir + "/test_shaders.so").c_str(), RTLD_NOW | RTLD_LOCAL)) {}
  ~PinnedLibrary() {
    if (handle_) dlclose(handle_);
  }
  std::string log() const {
    auto f = reinterpret_cast<const char* (*)()>(handle_ ? dlsym(handle_, "test_log") : nullptr);
    return f ? f() : std::string("(no library)");
  }
  void clear() const {
    auto f = reinterpret_cast<void (*)()>(handle_ ? dlsym(handle_, "test_log_clear") : nullptr);
    if (f) f();
  }

 private:
  void* handle_;
};

// Binds the named shader `name` and runs it on a zeroed state; returns the color result.
miColor runNamed(SceneRun& r, const std::string& name, bool* ok = nullptr) {
  mi::ShaderCall ref;
  ref.kind = mi::ShaderCall::Kind::Reference;
  ref.name = name;
  plugins::BoundList bound;
  miColor result{0, 0, 0, 0};
  miState state;
  std::memset(&state, 0, sizeof state);
  bool bound_ok = r.session->shaders().bind({ref}, bound);
  if (ok) *ok = bound_ok;
  if (bound_ok) r.session->shaders().run(bound, &result, &state);
  return result;
}

TEST(PluginHost, CallRunsAShaderWithANullFilledStateAndTheNamedCamera) {
  PinnedLibrary lib;
  lib.clear();
  SceneRun r(withLibraryPath());
  r.text(preamble() +
         "camera \"cam\" resolution 640 480 end camera\ninstance \"cam_i\" \"cam\" end instance\n"
         "options \"opt\" trace depth 3 2 5 end options\n"
         "call \"t_setup\" (\"message\" \"hello\", \"code\" 5), \"cam_i\" \"opt\"\n");
  EXPECT_TRUE(r.errors().empty()) << r.errors().front();
  EXPECT_NE(lib.log().find("setup hello 5 camera 640 options 3 type 0;"), std::string::npos) << lib.log();
  bool tagged = false;
  for (const Diagnostic& d : r.sink.all) tagged = tagged || d.text == "t_setup: setup says hello";
  EXPECT_TRUE(tagged);
}

TEST(PluginHost, LinkReportsEveryFolderItTried) {
  SceneRun r;
  r.text("link \"test_shaders.so\"\n", "/nowhere/x.mi");
  ASSERT_EQ(r.errors().size(), 1u);
  EXPECT_EQ(r.errors()[0], "/nowhere/x.mi:1:1: link \"test_shaders.so\": library not found (tried "
                           "/nowhere/test_shaders.so, /usr/local/lib/sandray/test_shaders.so)");
}

TEST(PluginHost, LinkReportsWhyDlopenFailed) {
  std::string dir = "/tmp/sandray_broken_lib_" + std::to_string(::getpid());
  std::string cmd = "mkdir -p " + dir + " && head -c 4096 /dev/zero | tr '\\0' x > " + dir + "/broken.so";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  SceneRun r;
  r.text("link \"" + dir + "/broken.so\"\n");
  ASSERT_EQ(r.errors().size(), 1u);
  EXPECT_NE(r.errors()[0].find("link \"" + dir + "/broken.so\": cannot load " + dir + "/broken.so: "), std::string::npos)
      << r.errors()[0];
  EXPECT_NE(r.errors()[0].find("invalid ELF header"), std::string::npos) << r.errors()[0];
  std::system(("rm -rf " + dir).c_str());
}

TEST(PluginHost, LinkFindsLibrariesThroughTheEnvironmentAndTheFilesFolder) {
  setenv("SANDRAY_LIBRARY_PATH", ("/nonexistent:" + kShaderDir).c_str(), 1);
  SceneRun a;
  a.text("link \"test_shaders.so\"\n");
  unsetenv("SANDRAY_LIBRARY_PATH");
  EXPECT_TRUE(a.errors().empty());
  SceneRun b;
  b.text("link \"test_shaders.so\"\n", kShaderDir + "/scene.mi");
  EXPECT_TRUE(b.errors().empty());
}

TEST(PluginHost, SymbolsAreResolvedOnFirstUseOnly) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"c\" \"t_const\" (\"value\" 1 2 3)\n");
  EXPECT_EQ(r.session->libraries().symbolLookups(), 0u);  // 13 declarations, nothing used yet
  miColor c = runNamed(r, "c");
  EXPECT_FLOAT_EQ(c.g, 2.0f);
  EXPECT_LE(r.session->libraries().symbolLookups(), 4u);  // t_const, _version, _init, _exit
}

TEST(PluginHost, VersionHandshake) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"n\" \"t_newer\" ()\nshader \"u\" \"t_unversioned\" ()\nshader \"m\" \"t_missing\" ()\n");
  bool ok = true;
  runNamed(r, "n", &ok);
  EXPECT_FALSE(ok);
  EXPECT_NE(r.errors().back().find("t_newer\": " + kShaderDir + "/test_shaders.so reports version 2, but the "
                                   "declaration says version 1; the shader is not used"),
            std::string::npos)
      << r.errors().back();
  miColor u = runNamed(r, "u", &ok);
  EXPECT_TRUE(ok);
  EXPECT_FLOAT_EQ(u.r, 7.0f);
  EXPECT_NE(r.warnings().back().find("has no t_unversioned_version function"), std::string::npos);
  runNamed(r, "m", &ok);
  EXPECT_FALSE(ok);
  EXPECT_NE(r.errors().back().find("shader \"t_missing\" is declared, but none of the 1 linked libraries exports"),
            std::string::npos);
}

TEST(PluginHost, ConnectionsEvaluateOncePerShadingPoint) {
  SceneRun r(withLibraryPath());
  r.text(preamble() +
         "shader \"c1\" \"t_const\" (\"value\" 1 2 3)\n"
         "shader \"sum\" \"t_add\" (\"a\" = \"c1\", \"b\" 0.5 0.5 0.5)\n"
         "shader \"cnt\" \"t_count\" ()\n"
         "shader \"twice\" \"t_add\" (\"a\" = \"cnt\", \"b\" = \"cnt\")\n");
  miColor s = runNamed(r, "sum");
  EXPECT_FLOAT_EQ(s.r, 1.5f);
  EXPECT_FLOAT_EQ(s.b, 3.5f);
  miColor first = runNamed(r, "twice");
  miColor second = runNamed(r, "twice");
  EXPECT_FLOAT_EQ(first.r, 2.0f);   // cnt ran once for both connections: 1 + 1
  EXPECT_FLOAT_EQ(second.r, 4.0f);  // a new shading point: 2 + 2
}

TEST(PluginHost, ChangedNamedShadersAreBoundAnew) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"c\" \"t_const\" (\"value\" 1 1 1)\n");
  EXPECT_FLOAT_EQ(runNamed(r, "c").r, 1.0f);
  r.text("incremental shader \"c\" \"t_const\" (\"value\" 5 5 5)\n", "u.mi");
  EXPECT_FLOAT_EQ(runNamed(r, "c").r, 5.0f);
}

TEST(PluginHost, DeletedAndChangedSourcesAreBoundAnew) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"c\" \"t_const\" (\"value\" 1 1 1)\nshader \"use\" \"t_add\" (\"a\" = \"c\")\n");
  EXPECT_FLOAT_EQ(runNamed(r, "use").r, 1.0f);
  r.text("incremental shader \"c\" \"t_const\" (\"value\" 2 2 2)\n", "u.mi");
  EXPECT_FLOAT_EQ(runNamed(r, "use").r, 2.0f);  // "use" did not change, its source did
  r.text("delete \"c\"\nshader \"c\" \"t_const\" (\"value\" 3 3 3)\n", "v.mi");
  EXPECT_FLOAT_EQ(runNamed(r, "c").r, 3.0f);
}

TEST(PluginHost, RedeclaringABoundShaderKeepsEarlierBindingsValid) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"c\" \"t_const\" (\"value\" 1 1 1)\n");
  EXPECT_FLOAT_EQ(runNamed(r, "c").r, 1.0f);
  r.text("declare shader color \"t_const\" (color \"value\") version 1 end declare\n"
         "shader \"d\" \"t_const\" (\"value\" 4 4 4)\n", "w.mi");
  EXPECT_FLOAT_EQ(runNamed(r, "d").r, 4.0f);
  EXPECT_FLOAT_EQ(runNamed(r, "c").r, 1.0f);  // bound to the old declaration, still alive
}

TEST(PluginHost, StructConnectionsMustHaveTheSameMembers) {
  SceneRun r(withLibraryPath());
  r.text(preamble() +
         "declare shader color \"t_count\" (struct \"s\" { color \"a\", color \"b\" }) version 1 end declare\n"
         "shader \"p\" \"t_pair\" (\"in\" 1 1 1)\nshader \"x\" \"t_count\" (\"s\" = \"p\")\n");
  bool ok = true;
  runNamed(r, "x", &ok);
  EXPECT_FALSE(ok);
  EXPECT_NE(r.errors().back().find("connected to \"p\", which returns a struct of other members"), std::string::npos)
      << r.errors().back();
}

TEST(PluginHost, SharedNodesInPhenomenaAreBoundOnce) {
  // Each body shader connects both inputs to the next: without sharing, binding is 2^40 work.
  SceneRun r(withLibraryPath());
  std::string body;
  for (int i = 0; i < 40; ++i)
    body += "  shader \"n" + std::to_string(i) + "\" \"t_add\" (\"a\" = \"n" + std::to_string(i + 1) +
            "\", \"b\" = \"n" + std::to_string(i + 1) + "\")\n";
  body += "  shader \"n40\" \"t_const\" (\"value\" = interface \"base\")\n";
  r.text(preamble() + "declare phenomenon color \"deep\" (color \"base\")\n" + body + "  root = \"n0\"\nend declare\n" +
         "shader \"use\" \"deep\" (\"base\" 1 0 0)\n");
  ASSERT_TRUE(r.errors().empty()) << r.errors().front();
  miColor c = runNamed(r, "use");
  EXPECT_FLOAT_EQ(c.r, 1099511627776.0f);  // 2^40: every level doubles, each node evaluated once per point
}

TEST(PluginHost, StructResultMembersAndTypeChecks) {
  SceneRun r(withLibraryPath());
  r.text(preamble() +
         "shader \"pair\" \"t_pair\" (\"in\" 1 2 3)\n"
         "shader \"member\" \"t_const\" (\"value\" = \"pair.c\")\n"
         "shader \"wrong\" \"t_const\" (\"value\" = \"pair.s\")\n"
         "shader \"nomember\" \"t_const\" (\"value\" = \"pair.q\")\n");
  miColor m = runNamed(r, "member");
  EXPECT_FLOAT_EQ(m.r, 1.0f);
  EXPECT_FLOAT_EQ(m.b, 3.0f);
  bool ok = true;
  runNamed(r, "wrong", &ok);
  EXPECT_FALSE(ok);
  EXPECT_NE(r.errors().back().find("parameter of type color is connected to \"pair.s\", which returns a scalar"),
            std::string::npos)
      << r.errors().back();
  runNamed(r, "nomember", &ok);
  EXPECT_FALSE(ok);
  EXPECT_NE(r.errors().back().find("shader \"pair\" has no result member 'q'"), std::string::npos);
}

TEST(PluginHost, CyclesAreRejectedNamingTheCycle) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"x\" \"t_add\" (\"a\" = \"y\")\nshader \"y\" \"t_add\" (\"a\" = \"z\")\n"
                      "shader \"z\" \"t_add\" (\"b\" = \"x\")\n");
  bool ok = true;
  runNamed(r, "x", &ok);
  EXPECT_FALSE(ok);
  EXPECT_NE(r.errors().front().find("shader graph cycle: \"x\" -> \"y\" -> \"z\" -> \"x\""), std::string::npos)
      << r.errors().front();
}

TEST(PluginHost, ShaderListsRunInOrderOnOneResult) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "material \"m\" \"t_const\" (\"value\" 1 1 1) \"t_scale\" (\"factor\" 3) \"t_scale\" () end material\n");
  const db::StoredElement* m = r.db().find("m");
  plugins::BoundList bound;
  ASSERT_TRUE(r.session->shaders().bind(m->element.shaders, bound));
  miColor result{0, 0, 0, 0};
  miState state;
  std::memset(&state, 0, sizeof state);
  r.session->shaders().run(bound, &result, &state);
  EXPECT_FLOAT_EQ(result.r, 6.0f);  // 1, times 3, times the default 2
}

TEST(PluginHost, IsSetTellsSceneValuesFromDefaults) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"k\" \"t_const\" (\"value\" 1 1 1)\nshader \"s\" \"t_isset\" (\"a\" 1 0 0, \"b\" = \"k\")\n");
  miColor c = runNamed(r, "s");
  EXPECT_FLOAT_EQ(c.r, 1.0f);  // a value
  EXPECT_FLOAT_EQ(c.g, 1.0f);  // a connection
  EXPECT_FLOAT_EQ(c.b, 0.0f);  // the declaration's default
  EXPECT_FLOAT_EQ(c.a, 0.5f);
}

TEST(PluginHost, ArraysReachTheShader) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"s\" \"t_sum\" (\"values\" [1, 2, 3.5])\n");
  EXPECT_FLOAT_EQ(runNamed(r, "s").r, 6.5f);
}

TEST(PluginHost, InitAndExitRunOnceInReverseOrderWithUserPointers) {
  PinnedLibrary lib;
  lib.clear();
  {
    SceneRun r(withLibraryPath());
    r.text(preamble() + "shader \"one\" \"t_life\" (\"id\" 1)\nshader \"two\" \"t_life\" (\"id\" 2)\n");
    runNamed(r, "one");
    runNamed(r, "two");
    runNamed(r, "one");
  }
  EXPECT_EQ(lib.log(),
            "init;init 1;call 1 user 10;init 2;call 2 user 20;call 1 user 10;exit 2 user 20;exit 1 user 10;exit;");
}

TEST(PluginHost, CallStatementsDoNotRunInit) {
  PinnedLibrary lib;
  lib.clear();
  {
    SceneRun r(withLibraryPath());
    r.text(preamble() + "call \"t_life\" (\"id\" 9)\n");
  }
  EXPECT_EQ(lib.log(), "call 9 user -1;");
}

TEST(PluginHost, PhenomenaEvaluateTheirRootAndInterface) {
  SceneRun r(withLibraryPath());
  r.text(preamble() +
         "declare phenomenon color \"ph\" (color \"base\", color \"extra\")\n"
         "  shader \"inner\" \"t_add\" (\"a\" = interface \"base\", \"b\" = interface \"extra\")\n"
         "  root = \"inner\"\n"
         "end declare\n"
         "shader \"c1\" \"t_const\" (\"value\" 1 1 1)\n"
         "shader \"use\" \"ph\" (\"base\" 0.25 0.5 0.75, \"extra\" = \"c1\")\n");
  EXPECT_TRUE(r.errors().empty()) << r.errors().front();
  miColor c = runNamed(r, "use");
  EXPECT_FLOAT_EQ(c.r, 1.25f);
  EXPECT_FLOAT_EQ(c.b, 1.75f);
}

TEST(PluginHost, InterfaceBindingsReachStructMembers) {
  SceneRun r(withLibraryPath());
  r.text(preamble() +
         "declare phenomenon color \"ps\" (struct \"s\" { scalar \"k\", color \"tint\" })\n"
         "  shader \"inner\" \"t_const\" (\"value\" = interface \"s.tint\")\n"
         "  root = \"inner\"\n"
         "end declare\n"
         "shader \"use\" \"ps\" (\"s\" { \"k\" 1, \"tint\" 0.5 0.25 0.125 })\n"
         "declare phenomenon color \"bad\" (struct \"s\" { scalar \"k\" })\n"
         "  shader \"inner\" \"t_const\" (\"value\" = interface \"s.nope\")\n"
         "  root = \"inner\"\n"
         "end declare\n"
         "shader \"usebad\" \"bad\" ()\n");
  miColor c = runNamed(r, "use");
  EXPECT_FLOAT_EQ(c.g, 0.25f);
  EXPECT_FLOAT_EQ(c.b, 0.125f);
  bool ok = true;
  runNamed(r, "usebad", &ok);
  EXPECT_FALSE(ok);
  EXPECT_NE(r.errors().back().find("interface parameter 's' has no struct member 'nope'"), std::string::npos);
}

TEST(PluginHost, TooDeepGraphsAreAnError) {
  SceneRun r(withLibraryPath());
  std::string chain = preamble() + "shader \"s0\" \"t_const\" (\"value\" 1 1 1)\n";
  for (int i = 1; i <= 80; ++i)
    chain += "shader \"s" + std::to_string(i) + "\" \"t_add\" (\"a\" = \"s" + std::to_string(i - 1) + "\")\n";
  r.text(chain);
  bool ok = true;
  runNamed(r, "s80", &ok);
  EXPECT_FALSE(ok);
  EXPECT_NE(r.errors().front().find("shader graph deeper than 64 levels"), std::string::npos) << r.errors().front();
  miColor shallow = runNamed(r, "s30", &ok);  // 30 levels are fine
  EXPECT_TRUE(ok);
  EXPECT_FLOAT_EQ(shallow.r, 1.0f);
}

TEST(PluginHost, CppInterfaceGivesStringOptionsAndIteratesLights) {
  SceneRun r(withLibraryPath());
  r.text(preamble() +
         "options \"opt\" \"test quality\" 0.75 end options\n"
         "camera \"cam\" end camera\ninstance \"cam_i\" \"cam\" end instance\n"
         "light \"l\" end light\ninstance \"l1\" \"l\" end instance\ninstance \"l2\" \"l\" end instance\n"
         "shader \"it\" \"t_iface\" (\"lights\" [\"l1\", \"l2\"])\n");
  mi::ShaderCall ref;
  ref.kind = mi::ShaderCall::Kind::Reference;
  ref.name = "it";
  plugins::BoundList bound;
  ASSERT_TRUE(r.session->shaders().bind({ref}, bound));
  miState state;
  std::memset(&state, 0, sizeof state);
  state.options = static_cast<miOptions*>(r.session->shaders().views().options(r.db().find("opt")->tag));
  miColor c{0, 0, 0, 0};
  r.session->shaders().run(bound, &c, &state);
  EXPECT_FLOAT_EQ(c.r, 2.0f);   // both lights iterated
  EXPECT_FLOAT_EQ(c.g, 0.75f);  // the string option
  EXPECT_FLOAT_EQ(c.b, 0.0f);   // no samples until the renderer provides mi_sample_light
}

// What shaders see in state->options and in the miLight view of a light element.
TEST(PluginHost, OptionsAndLightViewsCarryTheStatements) {
  SceneRun r(withLibraryPath());
  r.text(preamble() +
         "options \"plain\" end options\n"
         "options \"opt\" samples -1 2 contrast 0.2 0.3 0.4 0.5 premultiply off dither on desaturate on colorclip raw\n"
         "  shadow segments face front jitter 0.5 end options\n"
         "light \"spot\" origin 1 2 3 direction 0 0 -2 spread 0.8 energy 1 2 3 exponent 1.5 rectangle 1 0 0 0 1 0 4 5 end light\n");
  auto& views = r.session->shaders().views();
  const auto* plain = static_cast<const miOptions*>(views.options(r.db().find("plain")->tag));
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->min_samples, -2);
  EXPECT_EQ(plain->max_samples, 0);
  EXPECT_FALSE(plain->nopremult);
  EXPECT_FALSE(plain->dither);
  EXPECT_FALSE(plain->desaturate);
  EXPECT_EQ(plain->colorclip, 0);
  EXPECT_EQ(plain->shadow, 1);
  const auto* o = static_cast<const miOptions*>(views.options(r.db().find("opt")->tag));
  ASSERT_TRUE(o);
  EXPECT_EQ(o->min_samples, -1);
  EXPECT_EQ(o->max_samples, 2);
  EXPECT_FLOAT_EQ(o->contrast.a, 0.5f);
  EXPECT_TRUE(o->nopremult);
  EXPECT_TRUE(o->dither);
  EXPECT_TRUE(o->desaturate);
  EXPECT_EQ(o->colorclip, 2);
  EXPECT_EQ(o->shadow, 's');
  EXPECT_EQ(o->face, 'f');
  EXPECT_FLOAT_EQ(o->jitter, 0.5f);
  const auto* l = static_cast<const miLight*>(views.light(r.db().find("spot")->tag));
  ASSERT_TRUE(l);
  EXPECT_EQ(l->type, miLIGHT_SPOT);
  EXPECT_EQ(l->area, miLIGHT_RECTANGLE);
  EXPECT_FLOAT_EQ(l->origin.z, 3.0f);
  EXPECT_FLOAT_EQ(l->direction.z, -1.0f);  // normalized
  EXPECT_FLOAT_EQ(l->spread, 0.8f);
  EXPECT_FLOAT_EQ(l->energy.g, 2.0f);
  EXPECT_FLOAT_EQ(l->exponent, 1.5f);
  EXPECT_FLOAT_EQ(l->primitive.rectangle.edge_v.y, 1.0f);
  EXPECT_EQ(l->samples_u, 4);
  EXPECT_EQ(l->samples_v, 5);
}

// Threads keep the views they read of late: a view must still follow its element's changes.
TEST(PluginHost, AViewFollowsItsElementAcrossChangesAndThreads) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "object \"o\" end object\n"
                      "instance \"i\" \"o\" transform 1 0 0 0  0 1 0 0  0 0 1 0  2 0 0 1 end instance\n");
  auto& views = r.session->shaders().views();
  const db::Tag tag = r.db().find("i")->tag;
  int type = 0;
  const auto* first = static_cast<const miInstance*>(views.access(tag, &type));
  ASSERT_TRUE(first);
  EXPECT_EQ(type, miSCENE_INSTANCE);
  EXPECT_FLOAT_EQ(first->tf.global_to_local[12], 2.0f);
  EXPECT_EQ(views.access(tag, nullptr), first);  // the same view while the element stays
  const void* seen[2] = {nullptr, nullptr};
  std::thread a([&] { seen[0] = views.access(tag, nullptr); }), b([&] { seen[1] = views.access(tag, nullptr); });
  a.join();
  b.join();
  EXPECT_EQ(seen[0], first);
  EXPECT_EQ(seen[1], first);
  r.text("instance \"i\" \"o\" transform 1 0 0 0  0 1 0 0  0 0 1 0  5 0 0 1 end instance\n");
  const auto* changed = static_cast<const miInstance*>(views.access(tag, &type));
  ASSERT_TRUE(changed);
  EXPECT_FLOAT_EQ(changed->tf.global_to_local[12], 5.0f);
  // Another session's views of the same tag are its own, whatever this thread read before.
  SceneRun other(withLibraryPath());
  other.text(preamble() + "object \"o\" end object\n"
                          "instance \"i\" \"o\" transform 1 0 0 0  0 1 0 0  0 0 1 0  7 0 0 1 end instance\n");
  ASSERT_EQ(other.db().find("i")->tag, tag);
  const auto* theirs = static_cast<const miInstance*>(other.session->shaders().views().access(tag, nullptr));
  ASSERT_TRUE(theirs);
  EXPECT_FLOAT_EQ(theirs->tf.global_to_local[12], 7.0f);
  EXPECT_FLOAT_EQ(static_cast<const miInstance*>(views.access(tag, nullptr))->tf.global_to_local[12], 5.0f);
  // Two sets of views over one database give their own views (either may be gone before the other).
  plugins::ElementViews one(r.db()), two(r.db());
  const void* ofOne = one.access(tag, nullptr);
  const void* ofTwo = two.access(tag, nullptr);
  EXPECT_NE(ofOne, ofTwo);
  EXPECT_FLOAT_EQ(static_cast<const miInstance*>(ofTwo)->tf.global_to_local[12], 5.0f);
}

TEST(PluginHost, RenderTimeServicesOutsideARenderSaySo) {
  SceneRun r(withLibraryPath());
  r.text(preamble() + "shader \"t\" \"t_tracer\" ()\n");
  runNamed(r, "t");
  runNamed(r, "t");
  size_t said = 0;
  for (const std::string& w : r.warnings())
    if (w.find("mi_trace_reflection is available only while rendering (not during parsing or `call`)") != std::string::npos)
      ++said;
  EXPECT_EQ(said, 1u);
}

TEST(PluginHostDeathTest, ACrashInInitNamesTheShaderAndLibrary) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        SceneRun r(withLibraryPath());
        r.text(preamble() + "shader \"c\" \"t_crash_init\" ()\n");
        runNamed(r, "c");
      },
      "sandray fatal: shader code crashed in t_crash_init_init \\(library .*test_shaders.so\\)");
}

}  // namespace
}  // namespace sandray::test
