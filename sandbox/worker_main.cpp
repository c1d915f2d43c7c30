// sandray-worker: one sandboxed shading process, started by the renderer (worker_process.h)
// with the name of its channel block. It maps the render scene, builds its BVHs, locks
// itself down, reads the scene snapshot (loading the shader libraries), binds the shaders,
// and then renders one band of image rows after another until told to stop.
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <signal.h>
#include <unistd.h>

#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "base/huge_page_allocator.h"
#include "cmd/geometry_shaders.h"
#include "cmd/session.h"
#include "mi/echo_writer.h"
#include "plugins/crash_breadcrumb.h"
#include "plugins/output_image.h"
#include "plugins/render_services.h"
#include "render/oiio_module.h"
#include "render/renderer.h"
#include "sandbox/futex_word.h"
#include "sandbox/lockdown.h"
#include "sandbox/refused_opens.h"
#include "sandbox/scene_snapshot.h"
#include "sandbox/worker_channel.h"

using namespace sandray;
using namespace sandray::sandbox;

namespace {

thread_local uint32_t tSlot = 0;  // the job slot whose job this shading thread runs
WorkerChannel* gChannel = nullptr;
std::atomic<bool> gStopping{false};  // the host asked to stop: exiting is not a failure

// The thread that crashed or made a refused system call: its slot is the one to blame.
void blameThisThread() {
  if (gChannel) gChannel->failedSlot.store(int32_t(tSlot), std::memory_order_release);
}

Messages* gMessages = nullptr;

// The breadcrumb of the code running on this thread, if any.
const Breadcrumb* runningCode() {
  if (!gChannel) return nullptr;
  const uint64_t key = jobSlot(*gChannel, tSlot).running.load(std::memory_order_acquire);
  const uint32_t n = std::min<uint32_t>(gChannel->breadcrumbCount.load(std::memory_order_acquire), kMaxBreadcrumbs);
  for (uint32_t i = 0; key && i < n; ++i)
    if (gChannel->breadcrumbs[i].key == key) return &gChannel->breadcrumbs[i];
  return nullptr;
}

// A file shader code tried to open and was refused (Landlock): said, with the shader.
void reportRefusedOpen(const char* path) {
  const Breadcrumb* code = runningCode();
  if (!code || !gMessages) return;
  gMessages->warning(Module::Sandbox, SourceLocation{},
                     "shader \"" + std::string(code->shader, strnlen(code->shader, sizeof code->shader)) +
                         "\" was refused opening " + path +
                         ": a sandboxed shader reads only beneath its library's and the textures' folders");
}

// Diagnostics go to the host through stderr (a pipe), one line each:
// severity, module, the library whose code was running, location, text; tab-separated.
class PipeSink final : public DiagnosticSink {
 public:
  void report(const Diagnostic& d) override {
    if (!d.visible) return;
    std::string text = d.text;
    std::replace(text.begin(), text.end(), '\n', ' ');
    std::replace(text.begin(), text.end(), '\t', ' ');
    std::string line = std::to_string(int(d.severity)) + "\t" + std::to_string(int(d.module)) + "\t" + runningLibrary() +
                       "\t" + (d.location.known() ? d.location.str() : "") + "\t" + text + "\n";
    ssize_t ignored = write(2, line.data(), line.size());
    (void)ignored;
  }

 private:
  // The library of the code running now, from the breadcrumbs (messages are rare; shader calls are not).
  std::string runningLibrary() const {
    const Breadcrumb* code = runningCode();
    return code ? std::string(code->library, strnlen(code->library, sizeof code->library)) : std::string();
  }
};

// Shader code overwrote the channel's header: said, blamed on this thread's slot, and the
// worker ends at once (the breadcrumb still names the code that just returned).
void channelBroken() {
  gChannel->violation.store(kChannelCorrupted, std::memory_order_release);
  blameThisThread();
  raise(SIGKILL);
}

// Publishes the entry points to the channel, for the host to read after a crash; each thread
// publishes the one running on it into its job's slot (CrashBreadcrumb::publishTo).
class ChannelBreadcrumbs final : public plugins::CrashBreadcrumb::Sink {
 public:
  explicit ChannelBreadcrumbs(WorkerChannel& channel) : channel_(channel) {}
  void announce(const char* entry, const char* shader, const char* library) override {
    uint32_t n = channel_.breadcrumbCount.load(std::memory_order_relaxed);
    if (n >= uint32_t(kMaxBreadcrumbs)) return;
    Breadcrumb& b = channel_.breadcrumbs[n];
    copy(b.entry, entry, sizeof b.entry);
    copy(b.shader, shader, sizeof b.shader);
    copy(b.library, library, sizeof b.library);
    b.key = reinterpret_cast<uint64_t>(entry);
    channel_.breadcrumbCount.store(n + 1, std::memory_order_release);
  }
  void crashed() override { blameThisThread(); }

 private:
  static void copy(char* to, const char* from, size_t size) {
    std::strncpy(to, from ? from : "", size - 1);
    to[size - 1] = 0;
  }
  WorkerChannel& channel_;
};

std::string text(const char* bytes, size_t size) { return std::string(bytes, strnlen(bytes, size)); }

int setupFailed(WorkerChannel& channel, const std::string& problem) {
  std::strncpy(channel.setupProblem, problem.c_str(), sizeof channel.setupProblem - 1);
  channel.state.store(uint32_t(WorkerState::SetupFailed), std::memory_order_release);
  wakeAll(channel.state);
  return 3;
}

// Runs the geometry shader of `instance` on the snapshot; `made` gets what it defined, as
// canonical .mi, for the host to check and define.
bool runGeometryShaderOf(const std::string& instance, Session& session, std::string& made, std::string& problem) {
  const db::StoredElement* inst = session.database().find(instance);
  if (!inst || inst->element.kind != sandray::mi::ElementKind::Instance) {
    problem = "the scene snapshot has no instance \"" + instance + "\"";
    return false;
  }
  db::GeometryResult result;
  if (!runGeometryShaderHere(session.database(), session.shaders(), inst->tag, nullptr, nullptr, session.messages(),
                             result)) {
    problem = "the geometry shader of instance \"" + instance + "\" cannot be bound";
    return false;
  }
  sandray::mi::MiFormatter out(made);
  for (const std::string& name : result.names)
    if (const db::StoredElement* e = session.database().find(name)) out.element(e->element, false);
  return true;
}

// The render services of an output shader's worker: the image in the result area, nothing
// to trace (the scene is not mapped).
class OutputImageServices final : public plugins::RenderServices {
 public:
  OutputImageServices(miImg_image color, miImg_image depth) : color_(color), depth_(depth) {}
  bool sampleLight(void*, void*, float*, void*, unsigned, int*) override { return false; }
  bool traceShadow(void*, void*) override { return true; }
  bool traceSecondary(void*, void*, int, const float*) override { return false; }
  bool traceProbe(void*, const float*, const float*) override { return false; }
  bool traceEye(void*, void*, const float*, const float*) override { return false; }
  bool lookupTexture(unsigned, void*, const float*, int, float*) override { return false; }
  bool triangleVectors(const void*, int, int, const float*[3]) override { return false; }
  bool textureSpaces(const void*, int*, int*) override { return false; }
  const std::vector<unsigned>& globalLights() override { return none_; }
  const std::vector<unsigned>* instanceLights(unsigned) override { return nullptr; }
  void* lightParameters(unsigned) override { return nullptr; }
  miImg_image* outputImage(unsigned index) override {
    if (index == miRC_IMAGE_RGBA) return &color_;
    return index == miRC_IMAGE_Z && depth_.pixels ? &depth_ : nullptr;
  }

 private:
  miImg_image color_, depth_;
  std::vector<unsigned> none_;
};

// Runs output statement `outputIndex` of the camera of `cameraInstance` on the image the host
// left in the result area, as Renderer::runOutputShader does in-process.
bool runOutputShaderOf(WorkerChannel& channel, char* area, size_t capacity, Session& session, std::string& problem) {
  const int width = channel.outputWidth, height = channel.outputHeight;
  const size_t pixels = size_t(std::max(0, width)) * size_t(std::max(0, height));
  if (width <= 0 || height <= 0 || (4 + (channel.outputDepth ? 1 : 0)) * pixels * sizeof(float) > capacity) {
    problem = "the output image does not fit the result area";
    return false;
  }
  const db::StoredElement* instance = session.database().find(text(channel.cameraInstance, sizeof channel.cameraInstance));
  const db::StoredElement* camera = instance ? session.database().find(instance->element.item) : nullptr;
  const db::StoredElement* options = session.database().find(text(channel.options, sizeof channel.options));
  const sandray::mi::Statement* output = nullptr;
  int index = 0;
  for (size_t k = 0; camera && k < camera->element.statements.size(); ++k) {
    const sandray::mi::Statement& s = camera->element.statements[k];
    if (s.keyword == "output" && index++ == channel.outputIndex) output = &s;
  }
  if (!output || output->shaders.empty() || !options) {
    problem = "the scene snapshot has no such output shader";
    return false;
  }
  plugins::BoundList list;
  if (!session.shaders().bind(output->shaders, list)) {
    problem = "the output shader cannot be bound";
    return false;
  }
  auto* pixelsAt = reinterpret_cast<float*>(area);
  OutputImageServices services(miImg_image{pixelsAt, width, height, 4},
                               channel.outputDepth ? miImg_image{pixelsAt + 4 * pixels, width, height, 1} : miImg_image{});
  session.shaders().setRenderServices(&services);
  render::callOutputShader(session.shaders(), list, static_cast<miOptions*>(session.shaders().views().options(options->tag)),
                           static_cast<miCamera*>(session.shaders().views().camera(instance->tag)), instance->tag,
                           output->location, session.messages());
  session.shaders().setRenderServices(nullptr);
  return true;
}

// Renders the band of rows waiting in slot `slot` (its request is not yet answered).
void renderJob(WorkerChannel& channel, uint32_t slot, const render::SamplingSettings& sampling, bool wantDepth,
               render::Renderer& renderer, const plugins::ShaderHost& shaders, std::mutex& publishing) {
  tSlot = slot;
  JobSlot& job = jobSlot(channel, slot);
  plugins::CrashBreadcrumb::publishTo(&job.running);
  const uint32_t request = job.request.load(std::memory_order_acquire);
  const int width = sampling.x1 - sampling.x0, rows = sampling.y1 - sampling.y0;
  const int first = std::clamp(job.firstRow, 0, rows);
  const int last = std::clamp(job.lastRow, first, std::min(rows, first + kMaxJobPixels / std::max(1, width)));
  const size_t pixels = size_t(width) * (last - first);
  // Rendered in this thread's own memory, then copied out at once: stores into the slot's
  // lines, which the host read last, would each wait for the line to come back from its
  // core, and shading would stall behind them (measured: one thread's render of the
  // benchmark scene 0.72 s before, 0.63 s after, 0.56 s in-process).
  // On a huge page at least (3.6 ms of page faults in the first band of `samples -2 -2` at
  // 1280 x 720 otherwise, whose bands of 64 rows take 1.3 MB).
  thread_local std::vector<float, HugePageAllocator<float>> rgba, depth;
  reserveAHugePage(rgba);
  rgba.resize(4 * pixels);
  if (wantDepth) reserveAHugePage(depth);
  depth.resize(wantDepth ? pixels : 0);
  renderer.renderRows(sampling, first, last, rgba.data(), wantDepth ? depth.data() : nullptr, &job.progress);
  std::memcpy(job.pixels, rgba.data(), rgba.size() * sizeof(float));
  if (!depth.empty()) std::memcpy(job.pixels + rgba.size(), depth.data(), depth.size() * sizeof(float));
  {
    std::lock_guard<std::mutex> hold(publishing);
    channel.counters = renderer.shadingStatistics();
    channel.counters.errorShaderRuns = shaders.errorShaderRuns();
  }
  publish(job.response, request);
}

// Shading thread `thread`: the jobs of its slots (thread, thread + threads, ...), taken in
// turn, until the host asks to stop (or disappears).
void serveSlots(WorkerChannel& channel, uint32_t thread, const render::SamplingSettings& sampling, bool wantDepth,
                render::Renderer& renderer, const plugins::ShaderHost& shaders, std::mutex& publishing) {
  render::Renderer::setThreadIndex(int(thread));
  std::vector<uint32_t> mine;
  for (uint32_t slot = thread; slot < channel.slotCount; slot += channel.shadingThreads) mine.push_back(slot);
  SleeperWord& doorbell = jobSlot(channel, thread).doorbell;
  size_t next = 0;  // where the next look for a job starts: the slots take turns
  for (;;) {
    if (channel.stop.load(std::memory_order_acquire)) return;
    // Read before looking: a request made after the look changes it, so the wait below ends.
    const uint32_t rung = doorbell.value.load(std::memory_order_acquire);
    bool served = false;
    for (size_t k = 0; k < mine.size() && !served; ++k) {
      const size_t i = (next + k) % mine.size();
      JobSlot& job = jobSlot(channel, mine[i]);
      if (job.request.load(std::memory_order_acquire) == job.response.value.load(std::memory_order_relaxed)) continue;
      if (channel.stop.load(std::memory_order_acquire)) return;
      renderJob(channel, mine[i], sampling, wantDepth, renderer, shaders, publishing);
      next = i + 1;
      served = true;
    }
    if (!served && !waitWhileEquals(doorbell, rung, std::chrono::milliseconds(200)) && getppid() == 1)
      return;  // the host is gone
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Die with the host, whatever becomes of it.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (argc != 2 || getppid() == 1) {
    std::fprintf(stderr, "sandray-worker: started by the renderer only (sandray-worker CHANNEL)\n");
    return 2;
  }
  int fd = shm_open(argv[1], O_RDWR | O_CLOEXEC, 0);
  struct stat st{};
  if (fd < 0 || fstat(fd, &st) != 0 || size_t(st.st_size) < sizeof(WorkerChannel)) {
    std::fprintf(stderr, "sandray-worker: cannot open the channel %s\n", argv[1]);
    return 2;
  }
  const size_t blockSize = size_t(st.st_size);
  void* block = mmap(nullptr, blockSize, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (block == MAP_FAILED) return 2;
  auto& channel = *static_cast<WorkerChannel*>(block);
  if (channel.magic != kChannelMagic || channel.protocol != kChannelProtocol) return 2;
  if (channel.layout != kChannelLayout) {
    std::fprintf(stderr, "sandray-worker: %s is from another build than the renderer\n", argv[0]);
    return 2;
  }
  const char* base = static_cast<const char*>(block);
  auto inBlock = [&](uint64_t offset, uint64_t size) { return offset <= blockSize && size <= blockSize - offset; };
  if (channel.slotCount == 0 || channel.slotCount > uint32_t(kMaxSlots) || channel.shadingThreads == 0 ||
      channel.shadingThreads > channel.slotCount || channelBytes(channel.slotCount, 0) > blockSize)
    return setupFailed(channel, "the channel block is malformed");
  gChannel = &channel;
  // Shader code that calls exit() is named by the thread it ran on; with other shading
  // threads, the process ends at once with its status: they must not run on into a
  // torn-down process.
  on_exit(
      [](int status, void*) {
        if (gStopping) return;
        blameThisThread();
        // The system call itself: ASan's _exit, called from a shading thread inside shader
        // code, fails one of its own checks and aborts instead of exiting with the status.
        if (gChannel->shadingThreads > 1) syscall(SYS_exit_group, status);
      },
      nullptr);
  if (!inBlock(channel.snapshotOffset, channel.snapshotSize) || !inBlock(channel.readableOffset, channel.readableSize))
    return setupFailed(channel, "the channel block is malformed");
  channel.violation.store(-1);
  if (!channel.callOnly)
    for (uint32_t i = 0; i < channel.slotCount; ++i)
      mapBandPages(jobSlot(channel, i), channel.bandPixels, channel.wantDepth != 0);

  // 1. While this is the only thread: no network, and the file system read-only beneath the given folders.
  std::vector<std::string> readable;
  std::istringstream folders(std::string(base + channel.readableOffset, channel.readableSize));
  for (std::string line; std::getline(folders, line);)
    if (!line.empty()) readable.push_back(line);
  LockdownReport lockdown;
  std::string problem;
  if (!restrictFileSystem(readable, lockdown, problem)) return setupFailed(channel, problem);

  PipeSink sink;
  SessionOptions options;
  options.insideWorker = true;
  options.verbosity = channel.verbosity;
  Session session(sink, options);
  ChannelBreadcrumbs breadcrumbs(channel);
  plugins::CrashBreadcrumb::setSink(&breadcrumbs);
  const uint32_t intact[2] = {kChannelMagic, kChannelProtocol};
  plugins::CrashBreadcrumb::guard(&channel.magic, &channel.protocol, intact, channelBroken);
  plugins::CrashBreadcrumb::publishTo(&jobSlot(channel, 0).running);  // inits and `call`s: slot 0's
  render::Renderer renderer(session.shaders());
  renderer.setThreads(1);
  render::RenderOverrides overrides;
  static_cast<render::ViewOverrides&>(overrides) = channel.overrides;
  renderer.setOverrides(overrides);
  // 2. The scene: this process's BVHs over the shared buffers.
  const bool callOnly = channel.callOnly != 0;
  if (!callOnly && !renderer.attachScene(text(channel.arenaName, sizeof channel.arenaName), channel.arenaRoot, session.messages()))
    return setupFailed(channel, "cannot map the render scene");
  // OpenImageIO, when the scene has image textures: its libraries start up before the filter.
  if (channel.loadImageModule && !render::oiioModule(problem)) return setupFailed(channel, problem);
  gMessages = &session.messages();
  setRefusedOpenReporter(reportRefusedOpen);
  // 3. No system call outside the allow-list from here on, on any thread.
  if (!restrictSystemCalls(&channel.violation, &channel.violationArgument, blameThisThread, channel.addressSpaceLimit,
                           problem))
    return setupFailed(channel, problem);
  session.messages().info(Module::Sandbox, SourceLocation{},
                          "locked down: Landlock " + (lockdown.landlockAbi ? "ABI " + std::to_string(lockdown.landlockAbi)
                                                                           : std::string("unavailable")) +
                              ", " + (lockdown.networkNamespace ? "a network namespace of its own" : "the host's network namespace (seccomp refuses sockets)") +
                              ", seccomp allow-list, rlimits");
  for (uint32_t i = 0; i < std::min<uint32_t>(channel.quarantineCount, kMaxQuarantined); ++i)
    session.shaders().quarantine(text(channel.quarantined[i], sizeof channel.quarantined[i]));
  // 4. The scene's elements and libraries: shader code loads and runs only now (a `call`
  // statement at the end of the snapshot runs as it is read).
  session.parseText(std::string(base + channel.snapshotOffset, channel.snapshotSize), kSnapshotName);
  if (callOnly && channel.geometryOnly) {
    std::string made;
    if (!runGeometryShaderOf(text(channel.geometryInstance, sizeof channel.geometryInstance), session, made, problem))
      return setupFailed(channel, problem);
    if (!inBlock(channel.resultOffset, channel.resultCapacity) || made.size() > channel.resultCapacity)
      return setupFailed(channel, "what the geometry shader made (" + std::to_string(made.size()) +
                                      " bytes of .mi) does not fit the result area");
    std::memcpy(static_cast<char*>(block) + channel.resultOffset, made.data(), made.size());
    channel.resultSize.store(made.size(), std::memory_order_release);
  }
  if (callOnly && channel.outputOnly) {
    if (!inBlock(channel.resultOffset, channel.resultCapacity) ||
        !runOutputShaderOf(channel, static_cast<char*>(block) + channel.resultOffset, channel.resultCapacity, session,
                           problem))
      return setupFailed(channel, problem);
  }
  if (callOnly) {
    channel.state.store(uint32_t(WorkerState::Ready), std::memory_order_release);
    wakeAll(channel.state);
    plugins::CrashBreadcrumb::setSink(nullptr);
    gStopping = true;
    return 0;
  }
  const db::StoredElement* camera = session.database().find(text(channel.cameraInstance, sizeof channel.cameraInstance));
  const db::StoredElement* opts = session.database().find(text(channel.options, sizeof channel.options));
  if (!camera || !opts || !renderer.prepareWorker(session.database(), *camera, *opts, session.messages()))
    return setupFailed(channel, "the scene snapshot does not name its camera instance and options");
  // The shading threads, this one the first. The image's settings are the host's, read once:
  // shader code that scribbles over the channel cannot change them under a band. The others
  // start before the worker says it is ready, so that they wait for their first band already
  // asleep: a thread created as the render starts waits on its creator's core while the other
  // core idles, until the scheduler moves it (measured: the first 10-14 ms of the benchmark
  // scene's render phase ran on one core).
  const render::SamplingSettings sampling = channel.sampling;
  const bool wantDepth = channel.wantDepth != 0;
  std::mutex publishing;
  std::vector<std::thread> threads;
  for (uint32_t thread = 1; thread < channel.shadingThreads; ++thread)
    threads.emplace_back(serveSlots, std::ref(channel), thread, std::cref(sampling), wantDepth, std::ref(renderer),
                         std::cref(session.shaders()), std::ref(publishing));
  channel.state.store(uint32_t(WorkerState::Ready), std::memory_order_release);
  wakeAll(channel.state);
  serveSlots(channel, 0, sampling, wantDepth, renderer, session.shaders(), publishing);
  gStopping = true;
  for (std::thread& t : threads) t.join();
  for (const plugins::ShaderHost::NonFinite& n : session.shaders().takeNonFiniteResults())
    session.messages().warning(Module::Sandbox, SourceLocation{},
                               "shader \"" + n.shader + "\" (library " + n.library + ") returned " +
                                   std::to_string(n.count) + " colours that were NaN or infinite (replaced by black)");
  plugins::CrashBreadcrumb::setSink(nullptr);
  return 0;
}
