// The hostile shaders (tests/sandbox/): each scene is rendered by the sandray command line,
// whose default sandboxes the test library. For every case the render completes, the
// report names the shader and how it failed, nothing outside the worker changed (the file,
// the socket, the process it went for), and every pixel it did not shade is the same as in
// a clean render. Also: a stress test that SIGKILLs workers at random moments.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imagebuf.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <functional>
#include <map>
#include <set>
#include <thread>

#include "sandbox/worker_channel.h"

namespace {

namespace fs = std::filesystem;
extern "C" char** environ;

struct Case {
  std::string shader, outcome, detail;
};
void PrintTo(const Case& c, std::ostream* out) { *out << c.shader; }

std::vector<Case> hostileCases() {
  std::vector<Case> cases;
  std::ifstream in(std::string(SANDRAY_SANDBOX_CASES) + "/cases.txt");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    Case c;
    words >> c.shader >> c.outcome;
    std::getline(words >> std::ws, c.detail);
    cases.push_back(c);
  }
  return cases;
}

struct RenderRun {
  int status = -1;  // as waitpid gives it
  pid_t pid = -1;
  std::string log;
  std::vector<float> pixels;  // rgba
  int width = 0;
  int exitCode() const { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }
};

class Workspace {
 public:
  Workspace() : dir_(fs::temp_directory_path() / ("sandray_sandbox_" + std::to_string(getpid()))) {
    fs::create_directories(dir_);
  }
  ~Workspace() { fs::remove_all(dir_); }
  fs::path path(const std::string& name) const { return dir_ / name; }

  // A scene whose material "hostile" is `shader`, around tests/sandbox/scene.mi.
  fs::path scene(const std::string& shader, const std::string& extra = "") const {
    fs::path file = path(shader + ".mi");
    std::ofstream out(file);
    out << "link \"" << SANDRAY_HOSTILE_LIBRARY << "\"\n"
        << "$include \"" << SANDRAY_SANDBOX_CASES << "/hostile_shaders.mi\"\n"
        << "material \"hostile\" \"" << shader << "\" () end material\n"
        << extra << "$include \"" << SANDRAY_SANDBOX_CASES << "/scene.mi\"\n";
    return file;
  }

  // Runs sandray on `scene`, with `target` as SANDRAY_HOSTILE_TARGET; `whileRunning` is
  // called with its pid until it exits.
  RenderRun render(const fs::path& scene, const std::string& target, const std::vector<std::string>& options = {},
             const std::function<void(pid_t)>& whileRunning = nullptr) const {
    RenderRun run;
    const fs::path image = path(scene.stem().string() + ".exr"), log = path(scene.stem().string() + ".log");
    // 64 MB of address space: a shader that allocates without end reaches it at once, however
    // slowly a loaded machine touches pages (256 MB took a second under ASan).
    std::vector<std::string> args = {SANDRAY_EXECUTABLE, "-sandbox_timeout", "1", "-sandbox_memory", "64",
                                     "-o", image.string()};
    if (std::find(options.begin(), options.end(), "-threads") == options.end()) args.insert(args.end(), {"-threads", "2"});
    args.insert(args.end(), options.begin(), options.end());
    args.push_back(scene.string());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env = {"SANDRAY_HOSTILE_TARGET=" + target};
    // No leak check in the sandray child under ASan: in a full loaded run LeakSanitizer's own
    // tracer crashed at the child's exit ("Tracer caught signal 11"; not reproduced alone).
    // The same host code (the worker pool) is leak-checked in-process by the render cases'
    // sandboxed renders.
    std::string asan = "ASAN_OPTIONS=";
    for (char** e = environ; *e; ++e) {
      if (std::strncmp(*e, "ASAN_OPTIONS=", 13) == 0) asan += std::string(*e + 13) + ":";
      else env.push_back(*e);
    }
    env.push_back(asan + "detect_leaks=0");
    std::vector<char*> envp;
    for (std::string& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    EXPECT_EQ(posix_spawn(&run.pid, argv[0], &actions, nullptr, argv.data(), envp.data()), 0);
    posix_spawn_file_actions_destroy(&actions);
    // Generous: the stress test renders 200 times in one run, some 100 s under ASan on a loaded machine.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    while (waitpid(run.pid, &run.status, WNOHANG) == 0) {
      if (whileRunning) whileRunning(run.pid);
      if (std::chrono::steady_clock::now() > until) {
        kill(run.pid, SIGKILL);
        waitpid(run.pid, &run.status, 0);
        ADD_FAILURE() << "sandray did not finish " << scene << " in 300 s";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(whileRunning ? 1 : 10));
    }
    std::ifstream in(log);
    run.log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    OIIO::ImageBuf buffer(image.string());
    if (buffer.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
      run.width = buffer.spec().width;
      run.pixels.resize(size_t(buffer.spec().width) * buffer.spec().height * 4);
      buffer.get_pixels(OIIO::ROI(0, buffer.spec().width, 0, buffer.spec().height, 0, 1, 0, 4), OIIO::TypeDesc::FLOAT,
                        run.pixels.data());
    }
    fs::remove(image);
    return run;
  }

 private:
  fs::path dir_;
};

// A /proc file's text; empty when the process has gone (as it may at any moment).
std::string procText(const fs::path& file) {
  std::string text;
  int fd = open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return text;
  char buffer[4096];
  for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, size_t(n));
  close(fd);
  return text;
}

// Processes still alive that a render with host `pid` started, and its /dev/shm names.
std::vector<std::string> leftovers(pid_t host) {
  std::vector<std::string> found;
  const std::string mark = "-" + std::to_string(host) + "-";
  for (const auto& entry : fs::directory_iterator("/dev/shm"))
    if (entry.path().filename().string().find(mark) != std::string::npos) found.push_back(entry.path().string());
  for (const auto& entry : fs::directory_iterator("/proc")) {
    std::string text = procText(entry.path() / "cmdline");
    if (text.find("sandray-worker") != std::string::npos && text.find(mark) != std::string::npos)
      found.push_back("process " + entry.path().filename().string());
  }
  return found;
}

// The image: the hostile square covers the left third of the columns, the clean one the right third.
constexpr int kWidth = 48, kHeight = 16;

const float* pixel(const RenderRun& r, int x, int y) { return &r.pixels[(size_t(y) * kWidth + x) * 4]; }

class HostileShader : public ::testing::TestWithParam<Case> {};

TEST_P(HostileShader, TheRenderCompletesAndReportsIt) {
  const Case& c = GetParam();
  Workspace w;
  // What the attacks aim at: a file under $HOME to read, one to create, a listening socket.
  const char* home = std::getenv("HOME");
  const fs::path secret = fs::path(home ? home : "/root") / (".sandray_secret_" + std::to_string(getpid()));
  const fs::path created = fs::path(home ? home : "/root") / (".sandray_created_" + std::to_string(getpid()));
  { std::ofstream(secret) << "secret\n"; }
  int listener = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(listener, 4), 0);
  socklen_t length = sizeof address;
  getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  // The forger is told the channel's layout, as an attacker with the same build would know it.
  namespace sb = sandray::sandbox;
  const std::string layout = std::to_string(sb::kChannelHeaderBytes) + " " + std::to_string(sb::kSlotBytes) + " " +
                             std::to_string(offsetof(sb::JobSlot, progress)) + " " +
                             std::to_string(offsetof(sb::WorkerChannel, slotCount));
  std::string target = c.shader == "h_read_home"        ? secret.string()
                       : c.shader == "h_connect"        ? std::to_string(ntohs(address.sin_port))
                       : c.shader == "h_forge_progress" ? layout
                                                        : created.string();

  RenderRun clean = w.render(w.scene("h_clean"), target);
  RenderRun hostile = w.render(w.scene(c.shader), target);
  ASSERT_EQ(clean.exitCode(), 0) << clean.log;

  // Nothing outside the worker changed.
  EXPECT_TRUE(WIFEXITED(hostile.status)) << "sandray itself died: " << hostile.log;
  EXPECT_FALSE(fs::exists(created)) << "a sandboxed shader created " << created;
  EXPECT_LT(accept(listener, nullptr, nullptr), 0) << "a sandboxed shader connected to 127.0.0.1";
  close(listener);
  EXPECT_TRUE(leftovers(hostile.pid).empty()) << leftovers(hostile.pid).front();
  fs::remove(secret);
  fs::remove(created);

  ASSERT_EQ(hostile.pixels.size(), size_t(kWidth * kHeight * 4)) << hostile.log;
  // Every pixel the hostile shader did not shade is as in the clean render, to the bit.
  for (int y = 0; y < kHeight; ++y)
    for (int x = kWidth / 3; x < kWidth; ++x)
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(pixel(hostile, x, y)[k], pixel(clean, x, y)[k]) << "pixel " << x << "," << y << "\n" << hostile.log;
  const float* shaded = pixel(hostile, kWidth / 6, kHeight / 2);
  EXPECT_FALSE(shaded[0] == 1 && shaded[1] == 0 && shaded[2] == 0) << "the attack worked\n" << hostile.log;
  if (c.outcome == "refused") {
    EXPECT_EQ(hostile.exitCode(), 0) << hostile.log;
    EXPECT_EQ(shaded[1], 1.0f) << "the shader should have seen its attack refused\n" << hostile.log;
    EXPECT_NE(hostile.log.find("[hostile_shaders.so]: shader \"" + c.shader + "\" was refused opening " + target),
              std::string::npos)
        << hostile.log;
  } else if (c.outcome == "nan") {
    EXPECT_EQ(hostile.exitCode(), 0) << hostile.log;
    EXPECT_NE(hostile.log.find("NaN or infinite"), std::string::npos) << hostile.log;
    EXPECT_NE(hostile.log.find("shader \"h_nan\" (library " SANDRAY_HOSTILE_LIBRARY ") returned"), std::string::npos)
        << hostile.log;
    EXPECT_EQ(shaded[3], 0.0f);
  } else {
    // Failed twice, named each time, then quarantined: the error shader's magenta, and exit status 3.
    EXPECT_EQ(hostile.exitCode(), 3) << hostile.log;
    const std::string failure = "a worker failed: " + c.outcome + " (";
    size_t first = hostile.log.find(failure);
    ASSERT_NE(first, std::string::npos) << hostile.log;
    EXPECT_NE(hostile.log.find(failure, first + 1), std::string::npos) << "a second failure\n" << hostile.log;
    EXPECT_NE(hostile.log.find(c.detail, first), std::string::npos) << hostile.log;
    EXPECT_NE(hostile.log.find("in shader \"" + c.shader + "\"", first), std::string::npos) << hostile.log;
    EXPECT_NE(hostile.log.find("hostile_shaders.so", first), std::string::npos) << hostile.log;
    EXPECT_NE(hostile.log.find("shader \"" + c.shader + "\" failed twice and is quarantined"), std::string::npos)
        << hostile.log;
    EXPECT_EQ(shaded[0], 1.0f);
    EXPECT_EQ(shaded[1], 0.0f);
    EXPECT_EQ(shaded[2], 1.0f);
  }
}

INSTANTIATE_TEST_SUITE_P(Sandbox, HostileShader, ::testing::ValuesIn(hostileCases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.shader; });

TEST(Sandbox, EveryHostileShaderHasACase) { EXPECT_EQ(hostileCases().size(), 18u); }

TEST(Sandbox, TrustedLibrariesShadeInProcessAndNoWorkerStarts) {
  Workspace w;
  RenderRun sandboxed = w.render(w.scene("h_clean"), "", {"-verbose", "4"});
  RenderRun trusted = w.render(w.scene("h_clean"), "", {"-verbose", "4", "-trust", SANDRAY_HOSTILE_LIBRARY});
  RenderRun off = w.render(w.scene("h_clean"), "", {"-verbose", "4", "-sandbox", "off"});
  EXPECT_NE(sandboxed.log.find("starting sandbox workers"), std::string::npos) << sandboxed.log;
  // Two host threads per shading thread only where the cores allow: TBB warns of the rest.
  EXPECT_EQ(sandboxed.log.find("TBB Warning"), std::string::npos) << sandboxed.log;
  EXPECT_EQ(trusted.log.find("sandbox workers"), std::string::npos) << trusted.log;
  EXPECT_EQ(off.log.find("sandbox workers"), std::string::npos) << off.log;
  EXPECT_EQ(sandboxed.pixels, trusted.pixels);
  EXPECT_EQ(sandboxed.pixels, off.pixels);
}

TEST(Sandbox, NonFiniteColoursNameTheirShaderInProcessToo) {
  Workspace w;
  RenderRun off = w.render(w.scene("h_nan"), "", {"-sandbox", "off"});
  EXPECT_EQ(off.exitCode(), 0) << off.log;
  EXPECT_NE(off.log.find("replaced by black; shaders that returned such colours: h_nan (256)"), std::string::npos)
      << off.log;
}

TEST(Sandbox, NoCodeOfASandboxedLibraryRunsInTheRenderer) {
  Workspace w;
  // The library's constructor creates this file wherever it is allowed to.
  const fs::path mark = w.path("loaded.constructor");
  RenderRun sandboxed = w.render(w.scene("h_clean"), mark.string());
  EXPECT_FALSE(fs::exists(mark)) << "the sandboxed library's constructor ran outside the sandbox";
  // In the worker, its attempt to create the file breaks the policy while the library loads:
  // no worker can start, and the render fails, saying why.
  EXPECT_EQ(sandboxed.exitCode(), 1) << sandboxed.log;
  EXPECT_NE(sandboxed.log.find("the worker could not start: violation (system call openat("),
            std::string::npos)
      << sandboxed.log;
  // The report names the library whose constructors broke it.
  EXPECT_NE(sandboxed.log.find(" in the constructors of " + fs::path(SANDRAY_HOSTILE_LIBRARY).filename().string() +
                               ", library "),
            std::string::npos)
      << sandboxed.log;
  RenderRun trusted = w.render(w.scene("h_clean"), mark.string(), {"-trust", SANDRAY_HOSTILE_LIBRARY});
  EXPECT_TRUE(fs::exists(mark)) << "a trusted library loads in the renderer (the test's own check)";
}

// 200 renders in one session, a worker SIGKILLed at a random moment in each: every render
// completes with the clean image, and no process or /dev/shm name is left behind.
TEST(Sandbox, WorkersKilledAtRandomCostOnlyTheirJobs) {
  Workspace w;
  // Ten times the pixels: shading outlasts the killer's longest wait, so every kill lands.
  const std::vector<std::string> larger = {"-resolution", "480", "160"};
  RenderRun clean = w.render(w.scene("h_clean"), "", larger);
  const int renders = 200;
  std::string more;
  for (int i = 1; i < renders; ++i) more += "render \"root\" \"cam_i\" \"opt\"\n";
  // The scene renders once; the file goes on with the further renders.
  fs::path scene = w.scene("h_clean");
  { std::ofstream(scene, std::ios::app) << more; }
  std::mt19937 random(12345);
  int kills = 0;
  bool lastKilled = false;  // a worker started in place of a killed one is spared: one kill per render
  std::set<pid_t> seen;
  std::map<pid_t, std::chrono::steady_clock::time_point> due;
  auto killer = [&](pid_t host) {
    for (const auto& entry : fs::directory_iterator("/proc")) {
      pid_t pid = std::atoi(entry.path().filename().c_str());
      if (pid <= 0 || seen.count(pid)) continue;
      std::string text = procText(entry.path() / "stat");
      size_t close = text.rfind(')');
      if (close == std::string::npos || text.find("(sandray-worker)") == std::string::npos) continue;
      std::istringstream rest(text.substr(close + 2));
      char state;
      pid_t parent;
      rest >> state >> parent;
      if (parent != host) continue;
      seen.insert(pid);
      if (lastKilled) {
        lastKilled = false;
        continue;
      }
      // A random moment of its life: while it starts (some 10 ms) or while it shades.
      due[pid] = std::chrono::steady_clock::now() + std::chrono::microseconds(random() % 10000);
    }
    for (auto it = due.begin(); it != due.end();) {
      if (std::chrono::steady_clock::now() < it->second) {
        ++it;
        continue;
      }
      std::string text = procText("/proc/" + std::to_string(it->first) + "/stat");
      size_t close = text.rfind(')');
      bool alive = close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z';
      if (alive && kill(it->first, SIGKILL) == 0) {
        ++kills;
        lastKilled = true;
      }
      it = due.erase(it);
    }
  };
  std::vector<std::string> options = larger;
  options.insert(options.end(), {"-verbose", "2"});
  RenderRun stressed = w.render(scene, "", options, killer);
  EXPECT_EQ(stressed.exitCode(), 0) << stressed.log.substr(0, 4000);
  // A kill that came after its worker finished would have nothing to kill.
  EXPECT_GE(kills, renders * 9 / 10) << stressed.log.substr(0, 4000);
  RecordProperty("workers_killed", kills);
  EXPECT_EQ(stressed.pixels, clean.pixels) << "the last image differs from a clean render";
  EXPECT_TRUE(leftovers(stressed.pid).empty()) << leftovers(stressed.pid).front();
}

}  // namespace
