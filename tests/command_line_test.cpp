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
  CommandLine bad;
  EXPECT_FALSE(parse({"-trace_depth", "1", "2"}, bad, problem));
  EXPECT_EQ(problem, "-trace_depth takes three depths: reflection, refraction and their sum");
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

// Run under an address-space limit, an image larger than memory is an error at its render
// statement, not an abort, and the next render of the session is written. (AddressSanitizer
// reserves terabytes of shadow memory and reports failed allocations itself: not there.)
TEST(CommandLine, AnImageLargerThanMemoryIsAnErrorAndTheSessionGoesOn) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer does not throw std::bad_alloc";
#endif
  const std::string dir = testing::TempDir() + "sandray_oom_" + std::to_string(getpid());
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const std::string scene = dir + "/scene.mi", image = dir + "/small.exr";
  std::FILE* f = std::fopen(scene.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fprintf(f,
               "options \"o\" samples 0 0 end options\n"
               "camera \"big\" resolution 100000 100000 end camera\n"
               "instance \"big_i\" \"big\" end instance\n"
               "instgroup \"big_root\" \"big_i\" end instgroup\n"
               "render \"big_root\" \"big_i\" \"o\"\n"
               "camera \"small\" output \"rgba\" \"exr\" \"%s\" resolution 8 8 end camera\n"
               "instance \"small_i\" \"small\" end instance\n"
               "instgroup \"small_root\" \"small_i\" end instgroup\n"
               "render \"small_root\" \"small_i\" \"o\"\n",
               image.c_str());
  std::fclose(f);
  std::FILE* p = popen(("prlimit --as=4000000000 " SANDRAY_BINARY " -v 2 " + scene + " 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  EXPECT_NE(out.find(scene + ":5:1: render: not enough memory for the 100000 x 100000 image (149.0 GiB of float pixels)"),
            std::string::npos)
      << out;
  EXPECT_EQ(access(image.c_str(), F_OK), 0) << out;
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace sandray
