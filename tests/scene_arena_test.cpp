// The render scene's shared memory: another process maps it read-only and finds the same
// instances and vertices at its own addresses.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include "render/renderer.h"
#include "render/scene_arena.h"
#include "render/stale_segments.h"
#include "test_support.h"

namespace sandray::test {
namespace {

// A process that has exited and been reaped: its pid is free (until the kernel reuses it).
pid_t deadPid() {
  pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  return child;
}

bool segmentExists(const std::string& name) {
  int fd = shm_open(("/" + name).c_str(), O_RDONLY, 0);
  if (fd >= 0) close(fd);
  return fd >= 0;
}

void makeSegment(const std::string& name) {
  int fd = shm_open(("/" + name).c_str(), O_CREAT | O_RDWR, 0600);
  ASSERT_GE(fd, 0) << name;
  close(fd);
}

TEST(SceneArena, SegmentsOfKilledProcessesAreRemovedAndLiveOnesKept) {
  const std::string dead = "sandray-scene-" + std::to_string(deadPid()) + "-0";
  const std::string live = "sandray-scene-" + std::to_string(getpid()) + "-977";
  const std::string odd = "sandray-scene-notapid";
  for (const std::string& name : {dead, live, odd}) makeSegment(name);
  EXPECT_GE(render::removeStaleSegments("sandray-scene-"), 1u);
  EXPECT_FALSE(segmentExists(dead));
  EXPECT_TRUE(segmentExists(live));
  EXPECT_TRUE(segmentExists(odd));
  for (const std::string& name : {live, odd}) shm_unlink(("/" + name).c_str());
}

TEST(SceneArena, ArraysAreAllocatedReleasedAndCounted) {
  render::SceneArena arena(1 << 20);
  size_t before = arena.freeBytes();
  render::ArenaArray<float> a;
  ASSERT_TRUE(arena.allocate(a, 1000));
  EXPECT_EQ(a.size(), 1000u);
  EXPECT_FLOAT_EQ(a[999], 0.0f);  // value-initialized
  EXPECT_LT(arena.freeBytes(), before - 4000);
  arena.release(a);
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(arena.freeBytes(), before);
  render::ArenaArray<double> huge;
  EXPECT_FALSE(arena.allocate(huge, 1 << 20));  // 8 MiB does not fit in 1 MiB
  EXPECT_TRUE(huge.empty());
  EXPECT_EQ(render::SceneArena::openReadOnly("sandray-no-such-segment", 64), nullptr);
}

// A forked child stands in for a sandboxed worker: it maps the segment by name with the root
// handle and checks the quad's instance and corner vertices.
TEST(SceneArena, AnotherProcessReadsTheSameScene) {
  SessionOptions options;
  options.libraryPaths = {SANDRAY_TEST_SHADER_DIR};
  SceneRun run(options);
  render::Renderer renderer(run.session->shaders());
  run.session->builder().setRenderHandler(&renderer);
  run.text("link \"test_shaders.so\"\n$include \"" + std::string(SANDRAY_TEST_SHADER_SOURCE) + "/test_shaders.mi\"\n"
           "options \"opt\" samples 0 0 end options\n"
           "camera \"cam\" focal infinity aperture 8 aspect 1 resolution 4 4 end camera\n"
           "instance \"cam_i\" \"cam\" end instance\n"
           "light \"l\" \"t_point_light\" (\"color\" 1 1 1) origin 1 2 3 end light\n"
           "instance \"l_i\" \"l\" end instance\n"
           "object \"quad\" group -3 -2 0 3 -2 0 3 2 0 -3 2 0 v 0 v 1 v 2 v 3 c 0 1 2 3 end group end object\n"
           "instance \"q\" \"quad\" transform 1 0 0 0 0 1 0 0 0 0 1 0 1 0 0 1 end instance\n"
           "instgroup \"root\" \"cam_i\" \"l_i\" \"q\" end instgroup\n"
           "render \"root\" \"cam_i\" \"opt\"\n");
  ASSERT_TRUE(run.errors().empty()) << run.errors().front();
  const render::SceneArena& arena = renderer.scene()->arena();
  const std::string name = arena.name();
  const uint64_t handle = arena.rootHandle();
  pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Exit codes tell the parent which check failed.
    std::unique_ptr<render::SceneArena> mapped = render::SceneArena::openReadOnly(name, handle);
    if (!mapped) ::_exit(2);
    const auto* tables = static_cast<const render::SceneTables*>(mapped->root());
    if (!tables || tables->instances.size() != 1 || tables->lights.size() != 1) ::_exit(3);
    const render::SceneInstance& si = tables->instances[0];
    if (si.worldToLocal[12] != 1.0f || !si.mesh || si.mesh->triangles() != 2) ::_exit(4);
    const float corners[4][3] = {{-3, -2, 0}, {3, -2, 0}, {3, 2, 0}, {-3, 2, 0}};
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k)
        if (si.mesh->positions[size_t(v) * 4 + k] != corners[v][k]) ::_exit(5);
    if (tables->lights[0].origin.z != 3.0f) ::_exit(6);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace sandray::test
