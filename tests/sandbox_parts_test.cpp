// The sandbox's parts that need no worker: which libraries are trusted, reading a library's
// exported names without loading it (malformed files included), the scene snapshot a
// worker reads (tags kept across deleted elements, object geometry left out), and the
// futex words that wake a sleeping peer only when it sleeps, the check of the values a
// worker hands back and the slot pages mapped ahead of a band; and one worker started
// directly, to fail its start within a test's time.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>

#include <cstring>
#include <fstream>
#include <limits>
#include <thread>

#include "plugins/elf_exports.h"
#include "plugins/library_registry.h"
#include "sandbox/band_values.h"
#include "sandbox/futex_word.h"
#include "sandbox/scene_snapshot.h"
#include "sandbox/worker_channel.h"
#include "sandbox/worker_pool.h"
#include "sandbox/worker_process.h"
#include "map_ahead_support.h"
#include "test_support.h"

namespace sandray::test {
namespace {

TEST(TrustPolicy, TrustedFoldersAndFilesRunInProcess) {
  plugins::TrustPolicy policy;
  policy.trustedDirectories = {"/opt/sandray/lib"};
  policy.trustedFiles = {"/studio/shaders/ok.so"};
  EXPECT_FALSE(policy.sandboxes("/opt/sandray/lib/base.so"));
  EXPECT_FALSE(policy.sandboxes("/opt/sandray/lib/vendor/x.so"));
  EXPECT_TRUE(policy.sandboxes("/opt/sandray/library.so"));  // a prefix of the name is not the folder
  EXPECT_FALSE(policy.sandboxes("/studio/shaders/ok.so"));
  EXPECT_TRUE(policy.sandboxes("/studio/shaders/vendor.so"));
  policy.mode = plugins::SandboxMode::Off;
  EXPECT_FALSE(policy.sandboxes("/studio/shaders/vendor.so"));
  policy.mode = plugins::SandboxMode::All;
  EXPECT_TRUE(policy.sandboxes("/opt/sandray/lib/base.so"));
}

// A -trust that names no file would leave the library it was meant for sandboxed without a
// word (a file name alone, say, where the library is linked from a -L folder): it is warned of.
TEST(TrustPolicy, ATrustedFileThatDoesNotExistIsWarnedOf) {
  SessionOptions options;
  options.trust.mode = plugins::SandboxMode::Untrusted;  // the command line's default
  options.trust.trustedFiles = {std::string(SANDRAY_TEST_SHADER_DIR) + "/test_shaders.so", "no_such_shaders.so"};
  SceneRun run(options);
  EXPECT_EQ(run.warnings(), (std::vector<std::string>{
                                "-trust no_such_shaders.so: no such library file, so it trusts nothing; give the path of "
                                "the library as `link` finds it (a relative path is taken from the working folder)"}));
  options.trust.mode = plugins::SandboxMode::All;  // trust means nothing then
  EXPECT_TRUE(SceneRun(options).warnings().empty());
}

TEST(ElfExports, ReadsTheShadersOfALibraryWithoutLoadingIt) {
  std::unordered_set<std::string> names;
  std::string problem;
  ASSERT_TRUE(plugins::readElfExports(std::string(SANDRAY_TEST_SHADER_DIR) + "/test_shaders.so", names, problem))
      << problem;
  EXPECT_TRUE(names.count("t_const"));
  EXPECT_TRUE(names.count("t_const_version"));
  EXPECT_FALSE(names.count("test_note"));  // hidden: not exported
  EXPECT_FALSE(names.count("mi_eval"));    // used, not defined
}

TEST(ElfExports, MalformedFilesAreRefusedWithAReason) {
  std::unordered_set<std::string> names;
  std::string problem;
  EXPECT_FALSE(plugins::parseElfExports(reinterpret_cast<const unsigned char*>("#!/bin/sh\n"), 10, names, problem));
  EXPECT_EQ(problem, "not an ELF file");
  // A real library, cut short and then with its section table pointing past the end.
  std::ifstream in(std::string(SANDRAY_TEST_SHADER_DIR) + "/test_shaders.so", std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 4096u);
  EXPECT_FALSE(plugins::parseElfExports(bytes.data(), 64, names, problem));
  EXPECT_EQ(problem, "its section table lies outside the file");
  std::vector<unsigned char> broken = bytes;
  broken[0x28] = 0xff;  // e_shoff, low byte and up
  broken[0x2e] = 0xff;
  EXPECT_FALSE(plugins::parseElfExports(broken.data(), broken.size(), names, problem));
  std::vector<unsigned char> executable = bytes;
  executable[0x10] = 2;  // ET_EXEC
  EXPECT_FALSE(plugins::parseElfExports(executable.data(), executable.size(), names, problem));
  EXPECT_EQ(problem, "not a shared object");
  // Every truncation of the file is refused or read, never read past.
  for (size_t n = 0; n < bytes.size(); n += 997) plugins::parseElfExports(bytes.data(), n, names, problem);
}

TEST(SceneSnapshot, ElementsKeepTheirTagsAndObjectsLoseTheirGeometry) {
  SessionOptions options;
  SceneRun host(options);
  host.session->parseText(
      "options \"a\" end options\n"
      "options \"b\" end options\n"
      "object \"box\" tag 7 group 0 0 0 1 0 0 0 1 0 v 0 v 1 v 2 p 0 1 2 end group end object\n"
      "delete \"b\"\n"
      "material \"m\" \"t_missing\" () end material\n",
      "scene.mi");
  const db::Database& db = host.session->database();
  std::string text = sandbox::writeSceneSnapshot(db, host.session->libraries(), {});
  EXPECT_EQ(text.find("0 1 0"), std::string::npos) << "object geometry is not in the snapshot:\n" << text;
  SceneRun worker(options);
  worker.session->parseText(text, "<sandbox snapshot>");
  for (const char* name : {"a", "box", "m"}) {
    ASSERT_TRUE(worker.session->database().find(name)) << name << "\n" << text;
    EXPECT_EQ(worker.session->database().find(name)->tag, db.find(name)->tag) << name;
  }
  EXPECT_FALSE(worker.session->database().find("b"));
  EXPECT_EQ(worker.session->database().maxTag(), db.maxTag());
}

// A worker's message about a line of its snapshot names where that line came from: an
// element's definition, a declaration's, or the `link` statement of a library.
TEST(SceneSnapshot, EveryLineLeadsBackToTheScene) {
  SessionOptions options;
  options.libraryPaths = {SANDRAY_TEST_SHADER_DIR};
  SceneRun host(options);
  host.session->parseText("link \"test_shaders.so\"\n"
                          "declare shader color \"d\" (color \"c\") version 1 end declare\n"
                          "options \"a\" end options\n",
                          "scene.mi");
  ASSERT_TRUE(host.errors().empty()) << host.errors().front();
  sandbox::SnapshotLines lines;
  const std::string text = sandbox::writeSceneSnapshot(host.session->database(), host.session->libraries(), {}, &lines);
  auto lineOf = [&](const std::string& what) {
    return uint32_t(1 + std::count(text.begin(), text.begin() + ptrdiff_t(text.find(what)), '\n'));
  };
  EXPECT_EQ(lines.at(lineOf("link ")).str(), "scene.mi:1:1") << text;
  EXPECT_EQ(lines.at(lineOf("declare shader")).str(), "scene.mi:2:1") << text;
  EXPECT_EQ(lines.at(lineOf("options \"a\"")).str(), "scene.mi:3:1") << text;
  EXPECT_EQ(lines.translate("<sandbox snapshot>:" + std::to_string(lineOf("link ")) + ":1"), "scene.mi:1:1");
}

// Two threads hand a turn back and forth, never spinning, so every wait that does not find
// the turn already passed sleeps in the kernel. A wake-up lost between a sleeper saying so
// and falling asleep would leave a wait to run into its (long) deadline and return false.
TEST(SleeperWord, NoWakeUpIsLostBetweenTwoSleepingThreads) {
  sandbox::SleeperWord ping{}, pong{};
  constexpr uint32_t kRounds = 5000;
  const auto patience = std::chrono::seconds(5);
  std::atomic<bool> lost{false};  // either side: the first lost wake-up ends both loops
  std::thread answerer([&] {
    for (uint32_t round = 1; round <= kRounds && !lost; ++round) {
      if (!sandbox::waitWhileEquals(ping, round - 1, patience, 0)) lost = true;
      sandbox::publish(pong, round);
    }
  });
  uint32_t rounds = 0;
  for (uint32_t round = 1; round <= kRounds && !lost; ++round, ++rounds) {
    sandbox::publish(ping, round);
    if (!sandbox::waitWhileEquals(pong, round - 1, patience, 0)) lost = true;
  }
  sandbox::publish(ping, kRounds + 1);  // an answerer still waiting goes on, and ends
  answerer.join();
  EXPECT_FALSE(lost.load()) << "a wait ran into its deadline after " << rounds << " rounds";
  EXPECT_EQ(ping.sleepers.load(), 0u);  // every sleeper said it woke
  EXPECT_EQ(pong.sleepers.load(), 0u);
}

TEST(SleeperWord, AnUnchangedWordTimesOutAndAChangedOneReturnsAtOnce) {
  sandbox::SleeperWord doorbell{};
  EXPECT_FALSE(sandbox::waitWhileEquals(doorbell, 0, std::chrono::milliseconds(5), 0));
  EXPECT_EQ(doorbell.sleepers.load(), 0u);
  sandbox::increment(doorbell);
  EXPECT_EQ(doorbell.value.load(), 1u);
  EXPECT_TRUE(sandbox::waitWhileEquals(doorbell, 0, std::chrono::hours(1), 0));
}

}  // namespace
}  // namespace sandray::test

// The host's check of what a worker wrote: NaN and both infinities, in colour or depth, never
// reach the image; every finite value (negative zero, the largest float, denormals) does, bit
// for bit; rows land `rowStride` apart.
TEST(BandValues, OnlyFiniteValuesReachTheImage) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const float big = std::numeric_limits<float>::max(), tiny = std::numeric_limits<float>::denorm_min();
  const int width = 3, rows = 2, stride = 5;
  // Pixels: fine, NaN in r, fine (extremes), -Inf in a, +Inf in b, fine; then their depths.
  const std::vector<float> slot = {0.5f, 0.25f, 1, 1,  nan, 0, 0, 1,  -0.0f, big, tiny, -big,
                                   1, 1, 1, -inf,      0, inf, 0, 0,  0.1f, 0.2f, 0.3f, 0.4f,
                                   2, nan, 3,          -inf, 4, inf};
  std::vector<float> rgba(size_t(4) * stride * rows, -7.0f), depth(size_t(stride) * rows, -7.0f);
  EXPECT_EQ(sandray::sandbox::copyCheckedBand(slot.data(), width, rows, rgba.data(), depth.data(), stride), 6u);
  auto bits = [](float f) {
    uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return b;
  };
  const std::vector<float> wantRgba = {0.5f, 0.25f, 1, 1, 0, 0, 0, 0, -0.0f, big, tiny, -big,
                                       0, 0, 0, 0,        0, 0, 0, 0, 0.1f, 0.2f, 0.3f, 0.4f};
  const std::vector<float> wantDepth = {2, 0, 3, 0, 4, 0};
  for (int r = 0; r < rows; ++r)
    for (int x = 0; x < width; ++x) {
      for (int k = 0; k < 4; ++k)
        EXPECT_EQ(bits(rgba[4 * (size_t(r) * stride + x) + k]), bits(wantRgba[4 * (size_t(r) * width + x) + k]))
            << r << " " << x << " " << k;
      EXPECT_EQ(bits(depth[size_t(r) * stride + x]), bits(wantDepth[size_t(r) * width + x])) << r << " " << x;
    }
  EXPECT_EQ(rgba[4 * width], -7.0f);  // beyond the band's width: untouched
  EXPECT_EQ(depth[width], -7.0f);
  // Without depth, only colours are read and counted.
  std::vector<float> alone(size_t(4) * stride * rows);
  EXPECT_EQ(sandray::sandbox::copyCheckedBand(slot.data(), width, rows, alone.data(), nullptr, stride), 3u);
}

// The pages of a job slot that a band writes are mapped before the first band, and no more:
// those of 64 rows of 1280 pixels, without and then with their depths. (mincore says which
// pages of the shared memory exist, which is what the host's call makes; the worker's maps
// the same pages into its own process.)
TEST(BandPages, ThePagesABandWritesAreMappedAheadAndNoOthers) {
  if (!sandray::test::kernelMapsPagesAhead()) GTEST_SKIP() << "this kernel has no MADV_POPULATE_WRITE (Linux 5.14)";
  std::ifstream shmemHugePages("/sys/kernel/mm/transparent_hugepage/shmem_enabled");
  std::string setting;
  std::getline(shmemHugePages, setting);
  if (setting.find("[never]") == std::string::npos && setting.find("[deny]") == std::string::npos && !setting.empty())
    GTEST_SKIP() << "shared memory may take huge pages here (" << setting << "): a page holds more than the band";
  const size_t bytes = sizeof(sandray::sandbox::JobSlot), page = size_t(sysconf(_SC_PAGESIZE));
  const int fd = memfd_create("job_slot", MFD_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(ftruncate(fd, off_t(bytes)), 0);
  void* block = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  ASSERT_NE(block, MAP_FAILED);
  auto* slot = new (block) sandray::sandbox::JobSlot;
  const size_t pixels = 64 * 1280;
  const auto start = reinterpret_cast<uintptr_t>(slot->pixels);
  // Whether the page holding byte `offset` of the slot's pixels is in memory.
  auto mapped = [&](size_t offset) {
    unsigned char in = 0;
    const uintptr_t at = (start + offset) / page * page;
    EXPECT_EQ(mincore(reinterpret_cast<void*>(at), page, &in), 0);
    return (in & 1) != 0;
  };
  const size_t colours = pixels * 4 * sizeof(float), withDepth = pixels * 5 * sizeof(float);
  EXPECT_FALSE(mapped(colours / 2));
  sandray::sandbox::mapBandPages(*slot, pixels, false);
  for (size_t offset = 0; offset < colours; offset += page) EXPECT_TRUE(mapped(offset)) << offset;
  EXPECT_TRUE(mapped(colours - 1));
  EXPECT_FALSE(mapped(colours + page));
  sandray::sandbox::mapBandPages(*slot, pixels, true);
  EXPECT_TRUE(mapped(withDepth - 1));
  EXPECT_FALSE(mapped(withDepth + page));
  munmap(block, bytes);
}

// A library whose constructors never return (a licence check waiting for a server, say) is
// named when the worker's start runs out of time. Here with a deadline of 4 s (an ASan build's
// worker reaches the library in well under that); a render's is a minute or more.
TEST(WorkerStart, ALibraryThatHangsAsItLoadsIsNamed) {
  using namespace sandray;
  setenv("SANDRAY_HOSTILE_TARGET", "/nonexistent/start.hang", 1);
  const std::string library = SANDRAY_HOSTILE_LIBRARY;
  sandbox::WorkerLaunch launch;
  launch.workerPath = sandbox::findWorkerExecutable();
  launch.snapshot = "link \"" + library + "\"\n";
  for (const std::string& folder : sandbox::systemReadableFolders()) launch.readableFolders += folder + "\n";
  launch.readableFolders += library.substr(0, library.rfind('/')) + "\n";
  launch.callOnly = true;
  launch.setupTimeout = std::chrono::milliseconds(4000);
  CollectingSink sink;
  Messages messages(sink);
  sandbox::WorkerProcess worker;
  sandbox::WorkerFailure failure;
  EXPECT_FALSE(worker.start(launch, messages, failure));
  unsetenv("SANDRAY_HOSTILE_TARGET");
  EXPECT_EQ(failure.outcome, sandbox::Outcome::SetupError);
  EXPECT_EQ(failure.library, library);
  EXPECT_EQ(failure.describe(), "setup_error (not ready) in the constructors of hostile_shaders.so, library " + library);
}
