// The `ray`-style command line: single-dash long options, unambiguous prefixes.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli/command_line.h"

namespace sandray {
namespace {

bool parse(std::initializer_list<const char*> args, CommandLine& cl, std::string& problem) {
  std::vector<const char*> argv{"sandray"};
  argv.insert(argv.end(), args.begin(), args.end());
  return parseCommandLine(static_cast<int>(argv.size()), argv.data(), cl, problem);
}

TEST(CommandLine, LongOptionsWithOneDashAndPrefixes) {
  CommandLine cl;
  std::string problem;
  ASSERT_TRUE(parse({"-verb", "5", "-I", "/a", "-include_path", "/b", "-allow", "-echo", "out.mi", "-L", "/l1",
                     "-library", "/l2", "x.mi", "y.mi"}, cl, problem)) << problem;
  ASSERT_EQ(cl.libraryPaths, (std::vector<std::string>{"/l1", "/l2"}));
  EXPECT_EQ(cl.verbosity, 5);
  ASSERT_EQ(cl.includePaths.size(), 2u);
  EXPECT_EQ(cl.includePaths[1], "/b");
  EXPECT_TRUE(cl.allowSystem);
  EXPECT_EQ(cl.echoFile, "out.mi");
  ASSERT_EQ(cl.files.size(), 2u);
}

TEST(CommandLine, RenderOverrides) {
  CommandLine cl;
  std::string problem;
  ASSERT_TRUE(parse({"-res", "640", "480", "-samples", "-1", "2", "-trace_depth", "2", "2", "4", "-o", "x.exr",
                     "-file_type", "exr", "-threads", "2", "s.mi"},
                    cl, problem))
      << problem;
  EXPECT_EQ(cl.resolution, (std::vector<int>{640, 480}));
  EXPECT_EQ(cl.samples, (std::vector<int>{-1, 2}));
  EXPECT_EQ(cl.traceDepth, (std::vector<int>{2, 2, 4}));
  EXPECT_EQ(cl.outputPath, "x.exr");
  EXPECT_EQ(cl.threads, 2);
  ASSERT_EQ(cl.files.size(), 1u);
  // The numbers end where their count does: what follows is a scene file.
  CommandLine last;
  ASSERT_TRUE(parse({"-samples", "-1", "2", "a.mi", "-resolution", "8", "6", "b.mi"}, last, problem)) << problem;
  EXPECT_EQ(last.samples, (std::vector<int>{-1, 2}));
  EXPECT_EQ(last.resolution, (std::vector<int>{8, 6}));
  EXPECT_EQ(last.files, (std::vector<std::string>{"a.mi", "b.mi"}));
  CommandLine sampling;
  ASSERT_TRUE(parse({"a.mi", "-contrast", "0.05", "0.05", "0.1", "b.mi", "-filter", "gauss", "2", "c.mi", "d.mi"}, sampling,
                    problem))
      << problem;
  EXPECT_EQ(sampling.contrast, (std::vector<float>{0.05f, 0.05f, 0.1f}));
  EXPECT_EQ(sampling.filter, (std::vector<std::string>{"gauss", "2"}));
  EXPECT_EQ(sampling.files, (std::vector<std::string>{"a.mi", "b.mi", "c.mi", "d.mi"}));
  CommandLine badFilter, badContrast;
  EXPECT_FALSE(parse({"-filter", "sinc"}, badFilter, problem));
  EXPECT_EQ(problem, "-filter takes box, triangle, gauss, mitchell or lanczos, then an optional width and height above 0");
  EXPECT_FALSE(parse({"-contrast", "0.1", "0.1"}, badContrast, problem));
  EXPECT_EQ(problem, "-contrast takes three or four numbers of at least 0: r g b [a]");
  CommandLine windowed;
  ASSERT_TRUE(parse({"-window", "2", "3", "10", "12", "a.mi"}, windowed, problem)) << problem;
  EXPECT_EQ(windowed.window, (std::vector<int>{2, 3, 10, 12}));
  EXPECT_EQ(windowed.files, (std::vector<std::string>{"a.mi"}));
  for (std::initializer_list<const char*> bad : {std::initializer_list<const char*>{"-window", "5", "0", "5", "4"},
                                                 {"-window", "1", "2", "3"}, {"-window", "-1", "0", "4", "4"}}) {
    CommandLine badWindow;
    EXPECT_FALSE(parse(bad, badWindow, problem));
    EXPECT_EQ(problem, "-window takes xl yl xh yh: pixels from xl, yl (at least 0) up to but not including xh, yh");
  }
  CommandLine jittered;
  ASSERT_TRUE(parse({"-jit", "0.5", "a.mi"}, jittered, problem)) << problem;
  EXPECT_EQ(jittered.jitter, 0.5f);
  EXPECT_EQ(CommandLine().jitter, -1.0f);  // not given: the options' jitter
  for (const char* amount : {"2", "nan", "x"}) {
    CommandLine badJitter;
    EXPECT_FALSE(parse({"-jitter", amount}, badJitter, problem)) << amount;
  }
  CommandLine grown;
  ASSERT_TRUE(parse({"-contrast_growth", "4", "a.mi"}, grown, problem)) << problem;
  EXPECT_EQ(grown.contrastGrowth, 4.0f);
  EXPECT_EQ(CommandLine().contrastGrowth, 0.0f);  // not given: the options'
  for (const char* growth : {"0.999", "0", "nan", "inf", "x"}) {
    CommandLine badGrowth;
    EXPECT_FALSE(parse({"-contrast_growth", growth}, badGrowth, problem)) << growth;
  }
  CommandLine badGrowth;
  EXPECT_FALSE(parse({"-contrast_growth", "0.5"}, badGrowth, problem));
  EXPECT_EQ(problem, "-contrast_growth takes a number of at least 1 (1: mental ray's rule)");
  CommandLine badJitter;
  EXPECT_FALSE(parse({"-jitter", "1.5"}, badJitter, problem));
  EXPECT_EQ(problem, "-jitter takes a number from 0 (samples on the lattice) to 1");
  CommandLine bad;
  EXPECT_FALSE(parse({"-trace_depth", "1", "2"}, bad, problem));
  EXPECT_EQ(problem, "-trace_depth takes three depths: reflection, refraction and their sum");
}

TEST(CommandLine, TexturePathsSplitAtColonsInOrder) {
  CommandLine cl;
  std::string problem;
  ASSERT_TRUE(parse({"-texture_path", "/a:/b::/c", "-texture", "rel/d", "x.mi"}, cl, problem)) << problem;
  EXPECT_EQ(cl.texturePaths, (std::vector<std::string>{"/a", "/b", "/c", "rel/d"}));
  EXPECT_EQ(cl.files, (std::vector<std::string>{"x.mi"}));
  CommandLine missing;
  EXPECT_FALSE(parse({"-texture_path"}, missing, problem));
}

TEST(CommandLine, VerboseOnOffAndShortV) {
  CommandLine a, b, c;
  std::string problem;
  ASSERT_TRUE(parse({"-verbose", "on"}, a, problem));
  EXPECT_EQ(a.verbosity, 5);
  ASSERT_TRUE(parse({"-verbose", "off"}, b, problem));
  EXPECT_EQ(b.verbosity, 2);
  ASSERT_TRUE(parse({"-v", "6"}, c, problem)) << problem;
  EXPECT_EQ(c.verbosity, 6);
  CommandLine d;
  EXPECT_FALSE(parse({"-verbose", "9"}, d, problem));
  EXPECT_EQ(problem, "-verbose takes on, off or a level from 0 to 7, not '9'");
}

TEST(CommandLine, AmbiguousPrefixListsTheCandidates) {
  CommandLine cl;
  std::string problem;
  EXPECT_FALSE(parse({"-ver", "5"}, cl, problem));
  EXPECT_NE(problem.find("ambiguous"), std::string::npos) << problem;
  EXPECT_NE(problem.find("-verbose"), std::string::npos) << problem;
  EXPECT_NE(problem.find("-version"), std::string::npos) << problem;
}

TEST(CommandLine, SandboxOptions) {
  CommandLine cl;
  std::string problem;
  EXPECT_EQ(cl.sandbox, "untrusted");  // the default: libraries outside the trusted set are sandboxed
  ASSERT_TRUE(parse({"-sandbox", "all", "-trust", "/a.so", "-trust", "/b.so", "-sandbox_t", "2.5", "-sandbox_m", "512", "x.mi"},
                    cl, problem))
      << problem;
  EXPECT_EQ(cl.sandbox, "all");
  EXPECT_EQ(cl.trusted, (std::vector<std::string>{"/a.so", "/b.so"}));
  EXPECT_EQ(cl.sandboxTimeout, 2.5);
  EXPECT_EQ(cl.sandboxMemory, 512);
  CommandLine bad;
  EXPECT_FALSE(parse({"-sandbox", "some"}, bad, problem));
  EXPECT_NE(problem.find("-sandbox takes off, untrusted or all"), std::string::npos) << problem;
  EXPECT_FALSE(parse({"-sandbox_timeout", "-1"}, bad, problem));
  EXPECT_FALSE(parse({"-sandbox_memory", "10"}, bad, problem));
}

TEST(CommandLine, TaskSize) {
  CommandLine unset, rows, automatic;
  std::string problem;
  ASSERT_TRUE(parse({"x.mi"}, unset, problem)) << problem;
  EXPECT_EQ(unset.taskSize, -1);  // the options' task size
  ASSERT_TRUE(parse({"-task_size", "8", "x.mi"}, rows, problem)) << problem;
  EXPECT_EQ(rows.taskSize, 8);
  ASSERT_TRUE(parse({"-task_size", "0"}, automatic, problem)) << problem;
  EXPECT_EQ(automatic.taskSize, 0);
  for (const char* bad : {"-1", "70000", "many"}) {
    CommandLine cl;
    EXPECT_FALSE(parse({"-task_size", bad}, cl, problem)) << bad;
    EXPECT_NE(problem.find("task_size"), std::string::npos) << problem;
  }
}

TEST(CommandLine, UnknownOptionIsAnError) {
  CommandLine cl;
  std::string problem;
  EXPECT_FALSE(parse({"-frobnicate"}, cl, problem));
  EXPECT_NE(problem.find("frobnicate"), std::string::npos) << problem;
}

TEST(CommandLine, TheBinaryPrintsBothVersions) {
  std::FILE* p = popen(SANDRAY_BINARY " -version", "r");
  ASSERT_NE(p, nullptr);
  char buf[256] = {};
  ASSERT_NE(std::fgets(buf, sizeof buf, p), nullptr);
  EXPECT_EQ(pclose(p), 0);
  EXPECT_EQ(std::string(buf), "sandray 0.1.0 (mental ray 3.14.0.0 scene language)\n");
}

TEST(CommandLine, TheBinaryReadsStdinAndExitsNonZeroOnErrors) {
  EXPECT_EQ(std::system("echo 'camera \"c\" end camera' | " SANDRAY_BINARY " -v 0"), 0);
  int rc = std::system("echo 'camera \"c\" bogus end camera' | " SANDRAY_BINARY " -v 0");
  EXPECT_NE(rc, 0);
}

// What the binary printed and how it exited, run under an address-space limit on a scene.
struct LimitedRun {
  std::string out;
  int status = -1;
};

LimitedRun runUnderMemoryLimit(const std::string& scene, const std::string& options) {
  LimitedRun r;
  std::FILE* p = popen(("prlimit --as=1500000000 " SANDRAY_BINARY " " + options + " " + scene + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  r.status = pclose(p);
  return r;
}

// A scene of two renders, `first` and then an 8 x 8 image written to `image`.
std::string writeTwoRenders(const std::string& dir, const std::string& first, const std::string& image) {
  const std::string scene = dir + "/scene.mi";
  std::FILE* f = std::fopen(scene.c_str(), "w");
  if (!f) return scene;
  std::fprintf(f,
               "%s"
               "camera \"small\" output \"rgba\" \"exr\" \"%s\" resolution 8 8 end camera\n"
               "instance \"small_i\" \"small\" end instance\n"
               "instgroup \"small_root\" \"small_i\" end instgroup\n"
               "render \"small_root\" \"small_i\" \"o\"\n",
               first.c_str(), image.c_str());
  std::fclose(f);
  return scene;
}

std::string scratchFolder(const char* name) {
  const std::string dir = testing::TempDir() + name + std::to_string(getpid());
  std::system(("mkdir -p " + dir).c_str());
  return dir;
}

// Under an address-space limit, an image larger than memory is an error at its render
// statement, not an abort, and the next render of the session is written. (AddressSanitizer
// reserves terabytes of shadow memory and reports failed allocations itself: not there.)
TEST(CommandLine, AnImageLargerThanMemoryIsAnErrorAndTheSessionGoesOn) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer does not throw std::bad_alloc";
#endif
  const std::string dir = scratchFolder("sandray_oom_image_"), image = dir + "/small.exr";
  const std::string scene = writeTwoRenders(dir,
                                            "options \"o\" samples 0 0 end options\n"
                                            "camera \"big\" resolution 100000 100000 end camera\n"
                                            "instance \"big_i\" \"big\" end instance\n"
                                            "instgroup \"big_root\" \"big_i\" end instgroup\n"
                                            "render \"big_root\" \"big_i\" \"o\"\n",
                                            image);
  LimitedRun r = runUnderMemoryLimit(scene, "-v 2");
  ASSERT_TRUE(WIFEXITED(r.status)) << r.out;
  EXPECT_EQ(WEXITSTATUS(r.status), 1) << r.out;
  EXPECT_NE(r.out.find(scene + ":5:1: render: not enough memory for the 100000 x 100000 image (149.0 GiB of float pixels)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(access(image.c_str(), F_OK), 0) << r.out;
  std::system(("rm -rf " + dir).c_str());
}

// A geometry shader whose mi_api_* calls run out of memory gets a refusal, not an exception
// through its C frames: the render reports it, its geometry is dropped, the session goes on;
// in this process and in a sandbox worker (whose message names the scene file's line).
TEST(CommandLine, AGeometryShaderOutOfMemoryIsRefusedAndReported) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer does not throw std::bad_alloc";
#endif
  const std::string dir = scratchFolder("sandray_oom_geometry_"), image = dir + "/small.exr";
  const std::string scene = writeTwoRenders(dir,
                                            "link \"test_shaders.so\"\n"
                                            "$include \"" SANDRAY_TEST_SHADER_SOURCE "/test_shaders.mi\"\n"
                                            "options \"o\" samples 0 0 end options\n"
                                            "camera \"c\" resolution 8 8 end camera\n"
                                            "instance \"c_i\" \"c\" end instance\n"
                                            "instance \"g\" geometry \"t_geo_flood\" () end instance\n"
                                            "instgroup \"root\" \"c_i\" \"g\" end instgroup\n"
                                            "render \"root\" \"c_i\" \"o\"\n",
                                            image);
  for (const char* sandbox : {"off", "all"}) {
    std::remove(image.c_str());
    LimitedRun r = runUnderMemoryLimit(scene, std::string("-v 5 -sandbox ") + sandbox + " -L " SANDRAY_TEST_SHADER_DIR);
    ASSERT_TRUE(WIFEXITED(r.status)) << sandbox << r.out;
    EXPECT_EQ(WEXITSTATUS(r.status), 1) << sandbox << r.out;
    EXPECT_NE(r.out.find(scene + ":6:1: geometry shader: out of memory; what it made is dropped"), std::string::npos)
        << sandbox << r.out;
    EXPECT_NE(r.out.find("t_geo_flood: refused after"), std::string::npos) << sandbox << r.out;
    EXPECT_EQ(r.out.find("a call after the refusal succeeded"), std::string::npos) << sandbox << r.out;
    EXPECT_EQ(access(image.c_str(), F_OK), 0) << sandbox << r.out;
  }
  std::system(("rm -rf " + dir).c_str());
}

// OpenEXR and PNG images are written by a module of their own: a render to them works where
// OpenImageIO's module cannot be loaded (it costs 0.3 s and 130 MB), and an image that needs
// OpenImageIO (a TIFF) says why it was not written.
TEST(CommandLine, OpenExrAndPngAreWrittenWithoutOpenImageIO) {
  const std::string dir = scratchFolder("sandray_without_oiio_");
  const std::string exr = dir + "/small.exr", png = dir + "/small.png", tif = dir + "/small.tif";
  const std::string scene = dir + "/scene.mi";
  std::FILE* f = std::fopen(scene.c_str(), "w");
  ASSERT_TRUE(f);
  std::fprintf(f,
               "options \"o\" samples 0 0 end options\n"
               "camera \"c\" output \"rgba\" \"exr\" \"%s\" output \"rgba\" \"png\" \"%s\"\n"
               "    output \"rgba\" \"tif\" \"%s\" resolution 8 8 end camera\n"
               "instance \"c_i\" \"c\" end instance\n"
               "instgroup \"root\" \"c_i\" end instgroup\n"
               "render \"root\" \"c_i\" \"o\"\n",
               exr.c_str(), png.c_str(), tif.c_str());
  std::fclose(f);
  std::string out;
  std::FILE* p = popen(("SANDRAY_OIIO_MODULE=/nonexistent/sandray_oiio.so " SANDRAY_BINARY " -v 2 " + scene + " 2>&1").c_str(), "r");
  ASSERT_TRUE(p);
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  EXPECT_EQ(access(exr.c_str(), F_OK), 0) << out;
  EXPECT_EQ(access(png.c_str(), F_OK), 0) << out;
  EXPECT_NE(access(tif.c_str(), F_OK), 0) << out;
  EXPECT_NE(out.find("cannot write \"" + tif + "\": cannot load the image module /nonexistent/sandray_oiio.so: "),
            std::string::npos)
      << out;
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace sandray
