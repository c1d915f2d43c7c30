// Geometry shaders and the translator API: the mib_geo_* primitives seen from above under a
// sun straight down on a white Lambert material, so that a pixel shows the z of the normal
// where the shape covers it and nothing elsewhere, against each shape's closed form; the
// instance shaders; a shader running again only after its instance changed; misuse of the
// API reported, never a crash; and shaders of sandboxed libraries run in a worker, whose
// crash is reported and whose answer is checked before the scene takes it.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "render/ray_visibility.h"
#include "render/renderer.h"
#include "sandbox/worker_pool.h"
#include "test_support.h"

namespace sandray::test {
namespace {

constexpr int kSize = 64;

enum class Shading { InProcess, Sandboxed };

struct TopView {
  SceneRun run;
  render::Renderer renderer{run.session->shaders()};
  sandbox::WorkerPool workers{run.session->shaders(), run.session->libraries(), sandbox::SandboxSettings{}};
  double aperture;

  static SessionOptions options(Shading shading) {
    SessionOptions o;
    o.libraryPaths = {SANDRAY_BASE_SHADER_DIR, SANDRAY_TEST_SHADER_DIR};
    o.includePaths = {SANDRAY_BASE_SHADER_SOURCE, SANDRAY_TEST_SHADER_SOURCE};
    if (shading == Shading::Sandboxed) o.trust.mode = plugins::SandboxMode::All;
    return o;
  }

  // `instances` defines instances "g..." (with material "white"); all of them are rendered.
  // Sandboxed: every library runs in workers, geometry shaders too.
  TopView(const std::string& instances, const std::string& members, double aperture = 3,
          Shading shading = Shading::InProcess, SandboxedCallHandler* handler = nullptr)
      : run(options(shading)), aperture(aperture) {
    run.session->builder().setRenderHandler(&renderer);
    if (shading == Shading::Sandboxed) {
      renderer.setSandbox(&workers);
      run.session->builder().setSandboxedCallHandler(handler ? handler : &workers);
    }
    run.text("link \"base.so\"\n$include \"base.mi\"\nlink \"test_shaders.so\"\n$include \"test_shaders.mi\"\n"
             "options \"opt\" samples 0 0 end options\n"
             "camera \"cam\" focal infinity aperture " + std::to_string(aperture) + " aspect 1 resolution " +
             std::to_string(kSize) + " " + std::to_string(kSize) + " end camera\n"
             "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
             "light \"sun\" \"mib_light_infinite\" (\"color\" 1 1 1) direction 0 0 -1 end light\n"
             "instance \"sun_i\" \"sun\" end instance\n"
             "material \"white\" \"mib_illum_lambert\" (\"diffuse\" 1 1 1, \"lights\" [\"sun_i\"]) end material\n" +
             instances + "instgroup \"root\" \"cam_i\" \"sun_i\" " + members + " end instgroup\n" +
             "render \"root\" \"cam_i\" \"opt\"\n");
  }
  const float* pixel(int x, int y) const { return &renderer.image().pixels[(size_t(y) * kSize + x) * 4]; }
  // Pixel centres in world x, y.
  double worldX(int x) const { return (x + 0.5 - kSize / 2.0) * aperture / kSize; }
  double worldY(int y) const { return (y + 0.5 - kSize / 2.0) * aperture / kSize; }

  // Checks every pixel against `expected`: the normal's z where the shape surely covers the
  // pixel centre, nothing where it surely does not, and no claim near the outline.
  void expect(const std::function<int(double, double, double*)>& expected, double tolerance) const {
    ASSERT_TRUE(run.errors().empty()) << run.errors().front();
    ASSERT_EQ(renderer.image().pixels.size(), size_t(kSize) * kSize * 4);
    int covered = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        double nz = 0;
        int inside = expected(worldX(x), worldY(y), &nz);  // 1 inside, 0 outside, -1 near the outline
        if (inside < 0) continue;
        const float* p = pixel(x, y);
        if (inside) {
          ++covered;
          EXPECT_NEAR(p[3], 1, 1e-6) << x << "," << y;
          EXPECT_NEAR(p[0], nz, tolerance) << x << "," << y;
        } else {
          EXPECT_EQ(p[3], 0.0f) << x << "," << y;
        }
      }
    EXPECT_GT(covered, 10);
  }
};

// -1 within `margin` of the outline at distance d (inside below `edge`).
int side(double d, double edge, double margin) { return std::fabs(d - edge) < margin ? -1 : d < edge ? 1 : 0; }

TEST(GeometryShaders, SquareAndCubeCoverTheUnitSquare) {
  for (const char* shader : {"mib_geo_square", "mib_geo_cube"}) {
    TopView v(std::string("instance \"g\" geometry \"") + shader + "\" () material \"white\" end instance\n", "\"g\"");
    v.expect([](double x, double y, double* nz) {
      *nz = 1;
      return side(std::max(std::fabs(x), std::fabs(y)), 0.5, 0.03);
    }, 1e-5);
  }
}

// The sphere's tessellation sits inside the unit sphere, its outline within 1 - cos(pi / 64)
// of the circle; the interpolated normal is close to the sphere's.
TEST(GeometryShaders, SphereShowsTheUnitDisc) {
  TopView v("instance \"g\" geometry \"mib_geo_sphere\" (\"u_subdiv\" 64, \"v_subdiv\" 32) material \"white\" end instance\n",
            "\"g\"");
  v.expect([](double x, double y, double* nz) {
    double r = std::hypot(x, y);
    *nz = std::sqrt(std::max(0.0, 1 - r * r));
    if (r > 0.9 && r < 1) return -1;  // steep: the facets' normals differ most
    return side(r, 1, 0.03);
  }, 0.01);
}

// The cone's side leans at 45 degrees: n.z = 1 / sqrt(2) over the whole disc; the capped
// cylinder's top is the unit disc at z = 0 facing up.
TEST(GeometryShaders, ConeAndCylinderSeenFromAbove) {
  TopView cone("instance \"g\" geometry \"mib_geo_cone\" (\"u_subdiv\" 64) material \"white\" end instance\n", "\"g\"");
  // Normals interpolated across a facet and made unit again gain up to 1 - cos(pi / 64) in z.
  cone.expect([](double x, double y, double* nz) {
    *nz = 1 / std::sqrt(2.0);
    return side(std::hypot(x, y), 1, 0.04);
  }, 2e-3);
  TopView cylinder("instance \"g\" geometry \"mib_geo_cylinder\" (\"u_subdiv\" 64, \"top_capped\" on) material \"white\" "
                   "end instance\n",
                   "\"g\"");
  cylinder.expect([](double x, double y, double* nz) {
    *nz = 1;
    return side(std::hypot(x, y), 1, 0.04);
  }, 1e-4);
}

// The default torus (tube 1 around a circle of 2): the ring 1 < r < 3, where the top of the
// tube has n.z = sqrt(1 - (r - 2)^2).
TEST(GeometryShaders, TorusShowsItsRing) {
  TopView v("instance \"g\" geometry \"mib_geo_torus\" (\"uSpans\" 96, \"vSpans\" 48) material \"white\" end instance\n",
            "\"g\"", 7);
  v.expect([](double x, double y, double* nz) {
    double r = std::hypot(x, y), t = r - 2;
    *nz = std::sqrt(std::max(0.0, 1 - t * t));
    if (std::fabs(t) > 0.85 && std::fabs(t) < 1) return -1;
    return side(std::fabs(t), 1, 0.05);
  }, 0.02);
}

// The sphere carries dP/du of its texture space 0 (u the longitude over a turn): seen from
// above, 2 pi (-y, x, 0) at (x, y), interpolated across the facets.
TEST(GeometryShaders, SphereCarriesItsSurfaceDerivatives) {
  TopView v("material \"d\" \"t_deriv_u\" () end material\n"
            "instance \"g\" geometry \"mib_geo_sphere\" (\"u_subdiv\" 64, \"v_subdiv\" 32) material \"d\" end instance\n",
            "\"g\"");
  ASSERT_TRUE(v.run.errors().empty()) << v.run.errors().front();
  const double twoPi = 2 * 3.14159265358979323846;
  int checked = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      double wx = v.worldX(x), wy = v.worldY(y);
      if (std::hypot(wx, wy) > 0.8) continue;
      EXPECT_NEAR(v.pixel(x, y)[0], -twoPi * wy, 0.05) << x << "," << y;
      EXPECT_NEAR(v.pixel(x, y)[1], twoPi * wx, 0.05) << x << "," << y;
      EXPECT_NEAR(v.pixel(x, y)[2], 0, 0.05) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

// mib_geo_instance places an existing object: a 1 x 1 square moved by (1, 0.5) (the matrix is
// world to object, as an instance transform), with the material it names.
TEST(GeometryShaders, InstanceShaderPlacesAnObject) {
  TopView v("object \"tile\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
            "material \"half\" \"mib_illum_lambert\" (\"diffuse\" 0.5 0.5 0.5, \"lights\" [\"sun_i\"]) end material\n"
            "instance \"g\" geometry \"mib_geo_instance\" (\"object\" \"tile\", \"matrix\" 1 0 0 0 0 1 0 0 0 0 1 0 -1 -0.5 0 1, "
            "\"material\" \"half\") end instance\n",
            "\"g\"");
  v.expect([](double x, double y, double* nz) {
    *nz = 0.5;
    return side(std::max(std::fabs(x - 1), std::fabs(y - 0.5)), 0.5, 0.03);
  }, 1e-5);
  // mib_geo_instance_mlist takes the first material of its list (and says so when there are more).
  TopView list("object \"tile\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
               "material \"half\" \"mib_illum_lambert\" (\"diffuse\" 0.5 0.5 0.5, \"lights\" [\"sun_i\"]) end material\n"
               "instance \"g\" geometry \"mib_geo_instance_mlist\" (\"object\" \"tile\", \"material\" [\"half\", \"white\"]) end instance\n",
               "\"g\"");
  list.expect([](double x, double y, double* nz) {
    *nz = 0.5;
    return side(std::max(std::fabs(x), std::fabs(y)), 0.5, 0.03);
  }, 1e-5);
  bool said = false;
  for (const std::string& w : list.run.warnings()) said = said || w.find("the first of 2 materials is used") != std::string::npos;
  EXPECT_TRUE(said);
  // mib_geo_add_uv_texsurf has nothing to add to a polygon object: it comes back as it is,
  // under the calling instance's transform and material.
  TopView same("object \"tile\" group -0.5 -0.5 0 0.5 -0.5 0 0.5 0.5 0 -0.5 0.5 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
               "instance \"g\" geometry \"mib_geo_add_uv_texsurf\" (\"object\" \"tile\") material \"white\" "
               "transform 1 0 0 0 0 1 0 0 0 0 1 0 0.5 0 0 1 end instance\n",
               "\"g\"");
  same.expect([](double x, double y, double* nz) {
    *nz = 1;
    return side(std::max(std::fabs(x + 0.5), std::fabs(y)), 0.5, 0.03);
  }, 1e-5);
}

// The shader's elements live under the instance's namespace; a second render reuses them, and
// a change to the instance runs the shader again after deleting what it made before.
TEST(GeometryShaders, RunAgainOnlyAfterTheInstanceChanges) {
  TopView v("instance \"g\" geometry \"mib_geo_sphere\" () material \"white\" end instance\n", "\"g\"");
  ASSERT_TRUE(v.run.errors().empty()) << v.run.errors().front();
  const db::StoredElement* g = v.run.db().find("g");
  ASSERT_NE(g, nullptr);
  const db::GeometryResult* made = v.run.db().geometryResult(g->tag);
  ASSERT_NE(made, nullptr);
  ASSERT_FALSE(made->names.empty());
  for (const std::string& name : made->names) EXPECT_EQ(name.rfind("g::geometry::", 0), 0u) << name;
  const std::string object = made->names.front();
  const db::Tag objectTag = v.run.db().find(object)->tag;
  v.run.text("render \"root\" \"cam_i\" \"opt\"\n", "again.mi");
  EXPECT_EQ(v.run.db().find(object)->tag, objectTag);  // not made again
  v.run.text("incremental instance \"g\" geometry \"mib_geo_cube\" () end instance\nrender \"root\" \"cam_i\" \"opt\"\n",
             "changed.mi");
  ASSERT_TRUE(v.run.errors().empty()) << v.run.errors().front();
  made = v.run.db().geometryResult(g->tag);
  ASSERT_NE(made, nullptr);
  size_t objects = 0;
  for (const std::string& name : made->names) {
    const db::StoredElement* e = v.run.db().find(name);
    ASSERT_NE(e, nullptr) << name;
    objects += e->element.kind == mi::ElementKind::Object;
  }
  EXPECT_EQ(objects, 1u);
  // The cube now: the corner pixel of the unit square is covered, which the sphere was not.
  EXPECT_EQ(v.pixel(kSize / 2 + 9, kSize / 2 + 9)[3], 1.0f);
}

// Every misuse is refused with a message naming the call; the valid triangle after them renders.
TEST(GeometryShaders, MisusedApiIsReportedNotFatal) {
  TopView v("instance \"g\" geometry \"t_geo_misuse\" () material \"white\" end instance\n"
            "instance \"n\" geometry \"t_geo_nothing\" () end instance\n",
            "\"g\" \"n\"");
  std::string all;
  for (const std::string& e : v.run.errors()) all += e + "\n";
  for (const char* expected : {"mi_api_object_group_begin outside an object", "mi_api_poly_index_add outside",
                               "mi_api_object_end without mi_api_object_begin", "mi_api_instance_end without mi_api_instance_begin",
                               "vector 7 does not exist", "vertex 5 does not exist", "needs at least 3 vertices",
                               "mi_geoshader_add_result: tag 99999"})
    EXPECT_NE(all.find(expected), std::string::npos) << expected << "\nin:\n" << all;
  bool nothing = false;
  for (const std::string& w : v.run.warnings()) nothing = nothing || w.find("\"n\": its geometry shader made nothing") != std::string::npos;
  EXPECT_TRUE(nothing);
  // The triangle (-1,-1) (1,-1) (0,1): its centroid is covered.
  ASSERT_EQ(v.renderer.image().pixels.size(), size_t(kSize) * kSize * 4);
  EXPECT_EQ(v.pixel(kSize / 2, kSize / 2 - 4)[3], 1.0f);
  // Outside a geometry shader the API refuses (t_geo_outside reports 1 for a null object).
  v.run.text("call \"t_geo_outside\" ()\n", "outside.mi");
  bool refused = false;
  for (const std::string& w : v.run.warnings()) refused = refused || w.find("works only inside a geometry shader") != std::string::npos;
  EXPECT_TRUE(refused);
}

// The flags a shader sets in its miObject become the object's: invisible to eye rays, in a
// worker as in-process; and its object says so to anyone who reads the scene.
TEST(GeometryShaders, TheFlagsTheyGiveAnObjectAreRendered) {
  for (Shading shading : {Shading::InProcess, Shading::Sandboxed}) {
    TopView v("instance \"g\" geometry \"t_geo_invisible\" () material \"white\" end instance\n", "\"g\"", 3, shading);
    ASSERT_TRUE(v.run.errors().empty()) << v.run.errors().front();
    ASSERT_EQ(v.renderer.image().pixels.size(), size_t(kSize) * kSize * 4);
    EXPECT_EQ(v.pixel(kSize / 2, kSize / 2 - 4)[3], 0.0f) << int(shading);  // the centroid: not seen
    const db::StoredElement* object = nullptr;
    v.run.db().forEach([&](const db::StoredElement& e) {
      if (e.element.kind == mi::ElementKind::Object && e.element.name.find("invisible") != std::string::npos) object = &e;
    });
    ASSERT_NE(object, nullptr);
    const render::RayVisibility flags = render::VisibilityFlags::of(object->element).resolve();
    EXPECT_EQ(flags.seenBy & render::kEyeRays, 0u);
    EXPECT_EQ(flags.seenBy & render::kShadowRays, render::kShadowRays);
    EXPECT_EQ(flags.sees & render::kShadowRays, 0u);
  }
}

TEST(GeometryShaders, SandboxedOnesRunInAWorkerAndGiveTheSameImage) {
  const std::string scene = "instance \"g\" geometry \"mib_geo_torus\" () material \"white\" end instance\n"
                            "instance \"h\" geometry \"mib_geo_cone\" () material \"white\"\n"
                            "  transform 2 0 0 0 0 2 0 0 0 0 2 0 -0.4 0.5 0 1 end instance\n";
  TopView here(scene, "\"g\" \"h\"");
  TopView worker(scene, "\"g\" \"h\"", 3, Shading::Sandboxed);
  ASSERT_TRUE(worker.run.errors().empty()) << worker.run.errors().front();
  EXPECT_TRUE(worker.workers.failures().empty());
  EXPECT_TRUE(worker.renderer.statistics().sandboxed);
  for (const char* instance : {"g", "h"}) {
    const db::GeometryResult* a = here.run.db().geometryResult(here.run.db().find(instance)->tag);
    const db::GeometryResult* b = worker.run.db().geometryResult(worker.run.db().find(instance)->tag);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->names, b->names);
    EXPECT_NE(b->group, db::Tag{});
  }
  EXPECT_EQ(here.renderer.image().pixels, worker.renderer.image().pixels);
}

// A worker's messages about the scene name where the user wrote it, not the snapshot the
// worker read: the misuses of t_geo_misuse at the instance's own file:line:column.
TEST(GeometryShaders, ASandboxedOnesMessagesNameTheSceneFileNotTheSnapshot) {
  TopView v("instance \"g\" geometry \"t_geo_misuse\" () material \"white\" end instance\n", "\"g\"", 3,
            Shading::Sandboxed);
  const std::string at = v.run.db().find("g")->element.location.str();
  ASSERT_FALSE(at.empty());
  std::string all;
  for (const std::string& e : v.run.errors()) all += e + "\n";
  EXPECT_NE(all.find(at + ": geometry shader: mi_api_object_group_begin outside an object"), std::string::npos)
      << at << "\nin:\n" << all;
  EXPECT_EQ(all.find("<sandbox snapshot>"), std::string::npos) << all;
}

TEST(GeometryShaders, ASandboxedOneThatCrashesFailsTheRenderWithAReportAndLeavesNothingBehind) {
  TopView v("instance \"g\" geometry \"t_geo_crash\" () material \"white\" end instance\n", "\"g\"", 3,
            Shading::Sandboxed);
  std::string all;
  for (const std::string& e : v.run.errors()) all += e + "\n";
  EXPECT_NE(all.find("instance \"g\": its geometry shader failed in the sandbox worker"), std::string::npos) << all;
  EXPECT_NE(all.find("t_geo_crash"), std::string::npos) << all;
  EXPECT_NE(all.find("SIGSEGV"), std::string::npos) << all;
  ASSERT_EQ(v.workers.failures().size(), 1u);
  EXPECT_EQ(v.run.db().find("g::geometry::half"), nullptr);
}

// Stands in for a compromised worker: sends back what it is given.
class ScriptedWorker final : public SandboxedCallHandler {
 public:
  explicit ScriptedWorker(std::string answer) : answer_(std::move(answer)) {}
  bool runCall(const db::Database&, const std::string&, const SourceLocation&, Messages&) override { return true; }
  bool runGeometry(const db::Database&, const std::string&, const SourceLocation&, Messages&,
                   std::string& elements) override {
    elements = answer_;
    return true;
  }

 private:
  std::string answer_;
};

TEST(GeometryShaders, WhatAWorkerSendsBackIsCheckedBeforeTheSceneTakesIt) {
  const std::string triangle = "    group\n        0 0 0 1 0 0 0 1 0\n        v 0 v 1 v 2\n        p 0 1 2\n    end group\n";
  struct Answer {
    std::string text, complaint;
  } answers[] = {
      {"object \"elsewhere\"\n" + triangle + "end object\n", "sent back \"elsewhere\", which is not an object"},
      {"light \"g::geometry::lamp\" \"mib_light_point\" () end light\n", "\"g::geometry::lamp\", which is not"},
      {"object \"white\"\n" + triangle + "end object\n", "sent back \"white\""},
      {"link \"evil.so\"\n", "sent back statements other than elements"},
      {"object \"g::geometry::o\"\n    group 1 2\n", "sent back text that does not parse"},
  };
  for (const Answer& a : answers) {
    ScriptedWorker worker(a.text);
    TopView v("instance \"g\" geometry \"t_geo_nothing\" () material \"white\" end instance\n", "\"g\"", 3,
              Shading::Sandboxed, &worker);
    std::string all;
    for (const std::string& e : v.run.errors()) all += e + "\n";
    EXPECT_NE(all.find(a.complaint), std::string::npos) << a.text << "\n" << all;
    EXPECT_NE(all.find("nothing it made is used"), std::string::npos) << all;
    EXPECT_EQ(v.run.db().find("elsewhere"), nullptr);
  }
  // A proper answer is taken, result group and all.
  ScriptedWorker honest("object \"g::geometry::tri\"\n" + triangle +
                        "end object\ninstance \"g::geometry::tri_i\" \"g::geometry::tri\" end instance\n"
                        "instgroup \"g::geometry::result\" \"g::geometry::tri_i\" end instgroup\n");
  TopView v("instance \"g\" geometry \"t_geo_nothing\" () material \"white\" end instance\n", "\"g\"", 3,
            Shading::Sandboxed, &honest);
  ASSERT_TRUE(v.run.errors().empty()) << v.run.errors().front();
  const db::GeometryResult* made = v.run.db().geometryResult(v.run.db().find("g")->tag);
  ASSERT_NE(made, nullptr);
  EXPECT_EQ(made->names.size(), 3u);
  EXPECT_EQ(made->group, v.run.db().find("g::geometry::result")->tag);
}

}  // namespace
}  // namespace sandray::test
