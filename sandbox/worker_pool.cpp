#include "worker_pool.h"

#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <set>
#include <vector>

#include "base/files.h"
#include "plugins/light_profile.h"
#include "render/oiio_module.h"
#include "sandbox/band_values.h"
#include "sandbox/scene_snapshot.h"
#include "sandbox/worker_process.h"

namespace sandray::sandbox {
namespace {

using Seconds = std::chrono::duration<double>;


// One render's image from a sandbox worker: one process with a shading thread per thread of
// the render (measured against a process per thread: one BVH build and one start instead of
// several, docs/benchmarks.md), which renders the image in bands of rows. Render thread k
// hands its bands to slot k; the host has kRenderThreadsPerShadingThread render threads per
// shading thread.
class PooledShading final : public render::SandboxedShading {
 public:
  PooledShading(WorkerPool& pool, WorkerLaunch launch, int threads, int renderThreads, int taskSize,
                std::chrono::nanoseconds deadline, Messages& messages)
      : pool_(pool), launch_(std::move(launch)), deadline_(deadline), messages_(messages) {
    launch_.slots = uint32_t(std::clamp(renderThreads, 1, kMaxSlots));
    launch_.shadingThreads = uint32_t(std::clamp(threads, 1, int(launch_.slots)));
    const render::SamplingSettings& s = launch_.sampling;
    bandRows_ = bandHeight(s, launch_.shadingThreads, taskSize);
    launch_.bandPixels = std::min(bandRows_, std::max(0, s.y1 - s.y0)) * std::max(0, s.x1 - s.x0);
  }

  // Starts the worker. False after reporting when it cannot start (twice).
  bool start() {
    std::lock_guard<std::mutex> hold(lifecycle_);
    return ensureWorker(nullptr) != nullptr;
  }

  void render(float* pixels, float* depth, int imageWidth, render::ProgressBar* progress) override {
    const render::SamplingSettings& sampling = launch_.sampling;
    const int width = sampling.x1 - sampling.x0, rows = sampling.y1 - sampling.y0;
    if (width <= 0 || rows <= 0) return;
    const int height = bandRows_;
    const int bands = (rows + height - 1) / height;
    // Task k renders band order[k]: every `slots`-th band from each start, so that a render
    // thread's share of tasks (TBB hands each a run of neighbouring ones) lies all over the
    // image rather than in one region of it, whose cost may differ from the rest's; a slot's
    // shading thread is not helped by the others. bench/scenes/aa.mi at 1280 x 720 (black
    // above, a shaded floor below), medians of 7 alternating: `samples 1 3` 0.850 s to 0.758 s
    // (in-process 0.788 s), `samples -2 0` 0.057 s to 0.052 s, uniform 0.058 s either way.
    std::vector<int> order;
    for (int start = 0; start < int(launch_.slots); ++start)
      for (int b = start; b < bands; b += int(launch_.slots)) order.push_back(b);
    // One band a task: a render thread waits for its band while the worker renders it.
    tbb::parallel_for(
        tbb::blocked_range<int>(0, bands, 1),
        [&](const tbb::blocked_range<int>& range) {
          const uint32_t slot = uint32_t(std::max(0, tbb::this_task_arena::current_thread_index())) % launch_.slots;
          for (int k = range.begin(); k != range.end(); ++k) {
            const int first = order[size_t(k)] * height, last = std::min(rows, first + height);
            const size_t at = size_t(sampling.y0 + first) * imageWidth + sampling.x0;
            WorkerProcess::RowsOut out;
            out.rgba = pixels + 4 * at;
            out.depth = depth ? depth + at : nullptr;
            out.width = width;
            out.rowStride = size_t(imageWidth);
            renderBand(slot, first, last, out);
            for (int r = first; progress && r < last; ++r) progress->advance();
          }
        },
        tbb::simple_partitioner());
  }

  bool finish(render::RenderStatistics& stats, Messages& messages) override {
    std::lock_guard<std::mutex> hold(lifecycle_);
    render::RenderStatistics total = retired_;
    if (worker_) {
      worker_->stop(messages);
      addShadingCounts(total, worker_->counters());
      worker_.reset();
    }
    total.badSamples += badValues_;
    addShadingCounts(stats, total);
    for (const WorkerFailure& f : failures_)
      messages.warning(Module::Sandbox, at_, "sandbox: a worker failed: " + f.describe() + "; its bands were rendered again");
    for (const std::string& shader : quarantinedNow_)
      messages.warning(Module::Sandbox, at_,
                       "sandbox: shader \"" + shader +
                           "\" failed twice and is quarantined for the rest of the session: the error shader (magenta) "
                           "runs in its place, and the image is degraded");
    if (badValues_)
      messages.warning(Module::Sandbox, at_,
                       std::to_string(badValues_) + " sample values from the worker were not finite and were replaced");
    stats.degraded = stats.degraded || stats.errorShaderRuns > 0;
    return !failed_;
  }

  SourceLocation at_;

 private:
  // The worker to give jobs to: the current one, or a new one when `broken` is it (it died) or
  // when shaders were quarantined since it started. Null after reporting when none starts.
  // Under lifecycle_.
  std::shared_ptr<WorkerProcess> ensureWorker(const WorkerProcess* broken) {
    if (failed_) return nullptr;
    if (worker_ && worker_.get() != broken && !worker_->dead() && generation_ == pool_.quarantineGeneration())
      return worker_;
    if (worker_) {
      if (!worker_->dead()) worker_->stop(messages_);
      addShadingCounts(retired_, worker_->counters());
      worker_.reset();
    }
    WorkerFailure failure;
    // A start that fails twice is the scene's or the library's fault, not chance.
    for (int attempt = 0; attempt < 3; ++attempt) {
      launch_.quarantined = pool_.quarantined();
      generation_ = pool_.quarantineGeneration();
      auto worker = std::make_shared<WorkerProcess>();
      if (worker->start(launch_, messages_, failure)) return worker_ = worker;
      if (failure.outcome == Outcome::SetupError && attempt > 0) break;
    }
    failed_ = true;
    messages_.error(Module::Sandbox, at_, "sandbox: the worker could not start: " + failure.describe());
    return nullptr;
  }

  // Rows of a band: enough bands for each shading thread to have many, since the last band
  // of a render is rendered alone (the benchmark scene's render phase, docs/benchmarks.md#sandbox:
  // bands of 4 rows 1.02x-1.05x in-process, 8 rows 1.03x-1.07x, 16 rows 1.07x-1.08x); when
  // cells are refined, tall enough that the cell rows a band samples again beside it
  // (sampleWindowRows) are a small part of it. And no band of fewer than kMinBandPixels
  // pixels, whose hand-over would cost more than its rendering (a small image). A `task size`
  // n that the scene or the command line gives is mental ray's square task of n x n pixels:
  // the band holds as many pixels, in whole rows (any band height gives the same image), as far
  // as a slot holds it.
  static constexpr int kBandsPerShadingThread = 128, kMinBandPixels = 4096;
  static int bandHeight(const render::SamplingSettings& s, uint32_t shadingThreads, int taskSize) {
    const int width = s.x1 - s.x0, rows = s.y1 - s.y0;
    const int most = kMaxJobPixels / std::max(1, width);
    if (taskSize > 0) {
      const int64_t pixels = int64_t(taskSize) * taskSize;
      return int(std::clamp<int64_t>((pixels + width - 1) / std::max(1, width), 1, std::max(1, most)));
    }
    int height = std::max({1, rows / int(kBandsPerShadingThread * shadingThreads),
                           (kMinBandPixels + width - 1) / std::max(1, width)});
    const int minLevel = std::clamp(s.minLevel, render::kMinSampleLevel, render::kMaxSampleLevel);
    if (minLevel != std::clamp(s.maxLevel, minLevel, render::kMaxSampleLevel) || minLevel < 0)
      height = std::max(height, 16 << std::max(0, -minLevel));
    return std::clamp(height, 1, std::max(1, most));
  }

  void renderBand(uint32_t slot, int first, int last, const WorkerProcess::RowsOut& out) {
    // A band lost with a worker is rendered again by the next one. The failures of a shader
    // the breadcrumbs name end in its quarantine after the second; failures nothing names
    // (the worker killed from outside) are retried a few times.
    for (int attempt = 0, lost = 0; attempt < 8 && lost < 64; ++attempt) {
      std::shared_ptr<WorkerProcess> worker;
      {
        std::lock_guard<std::mutex> hold(lifecycle_);
        worker = ensureWorker(nullptr);
      }
      if (!worker) break;
      WorkerFailure failure;
      bool blamed = false;
      uint64_t bad = 0;
      WorkerProcess::JobResult result =
          worker->renderRows(slot, first, last, out, deadline_, messages_, failure, blamed, bad);
      if (result == WorkerProcess::JobResult::Done) {
        badValues_ += bad;
        return;
      }
      std::lock_guard<std::mutex> hold(lifecycle_);
      if (result == WorkerProcess::JobResult::Failed) {
        failures_.push_back(failure);
        if (pool_.recordFailure(failure)) quarantinedNow_.push_back(failure.shader);
      }
      if (!blamed && ++lost < 64) --attempt;  // another slot's failure: not this band's
      ensureWorker(worker.get());
    }
    std::lock_guard<std::mutex> hold(lifecycle_);
    if (!failed_) messages_.error(Module::Sandbox, at_, "sandbox: a band of the image failed in every attempt; the image cannot be completed");
    failed_ = true;
    for (int r = 0; r < last - first; ++r) {
      std::fill_n(out.rgba + 4 * out.rowStride * r, 4 * out.width, 0.0f);
      if (out.depth) std::fill_n(out.depth + out.rowStride * r, out.width, 0.0f);
    }
  }

  WorkerPool& pool_;
  WorkerLaunch launch_;
  int bandRows_ = 1;  // bandHeight's, for the scene's or the command line's task size
  std::chrono::nanoseconds deadline_;
  Messages& messages_;
  std::mutex lifecycle_;  // worker_ and everything below
  std::shared_ptr<WorkerProcess> worker_;
  uint64_t generation_ = 0;  // the pool's quarantine generation worker_ started with
  std::vector<WorkerFailure> failures_;
  std::vector<std::string> quarantinedNow_;
  render::RenderStatistics retired_;  // the counts of the workers that ended
  std::atomic<uint64_t> badValues_{0};
  std::atomic<bool> failed_{false};
};

}  // namespace

const std::vector<std::string>& systemReadableFolders() {
  static const std::vector<std::string> folders = {
      "/lib", "/lib64", "/usr/lib", "/usr/lib64", "/usr/local/lib", "/etc/ld.so.cache", "/sys/devices/system/cpu",
      "/proc/self"};  // its own process only: Landlock resolves it to the worker's pid
  return folders;
}

std::string findWorkerExecutable() {
  if (const char* env = std::getenv("SANDRAY_WORKER"); env && *env) return env;
  char self[4096];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = 0;
    std::string beside = folderOf(self) + "/sandray-worker";
    if (isRegularFile(beside)) return beside;
  }
  if (isRegularFile(SANDRAY_WORKER_BUILD_PATH)) return SANDRAY_WORKER_BUILD_PATH;
  return SANDRAY_WORKER_INSTALLED_PATH;
}

WorkerPool::WorkerPool(plugins::ShaderHost& shaders, plugins::LibraryRegistry& libraries, SandboxSettings settings)
    : shaders_(shaders), libraries_(libraries), settings_(std::move(settings)) {
  if (settings_.workerPath.empty()) settings_.workerPath = findWorkerExecutable();
}

WorkerPool::~WorkerPool() = default;

std::unique_ptr<render::SandboxedShading> WorkerPool::begin(const render::SandboxedFrame& frame, Messages& messages) {
  if (frame.sampling.x1 - frame.sampling.x0 > kMaxJobPixels) {
    messages.error(Module::Sandbox, frame.at,
                   "sandbox: an image window wider than " + std::to_string(kMaxJobPixels) +
                       " pixels cannot be rendered in a worker; render it in narrower windows");
    return nullptr;
  }
  WorkerLaunch launch;
  describeScene(*frame.database, frame.textureFiles, messages.level(), launch);
  launch.sampling = frame.sampling;
  launch.wantDepth = frame.wantDepth;
  launch.readableFolders += "/dev/shm/" + frame.arena->name() + "\n";  // the render scene itself, read-only
  launch.loadImageModule = !frame.textureFiles.empty();
  launch.arenaName = frame.arena->name();
  launch.arenaRoot = frame.arena->rootHandle();
  launch.cameraInstance = frame.cameraInstance;
  launch.options = frame.options;
  launch.overrides = frame.overrides;
  const double millions = double(frame.triangles) / 1e6;
  launch.setupTimeout = std::chrono::milliseconds(int64_t(1000 * (60 + 20 * millions)));
  // A row of samples of a band is at most a row of cells of the image with everything they spawn.
  double jobSeconds = settings_.jobTimeoutSeconds > 0 ? settings_.jobTimeoutSeconds : 20 + 5 * millions;
  auto deadline = std::chrono::duration_cast<std::chrono::nanoseconds>(Seconds(jobSeconds));
  auto shading = std::make_unique<PooledShading>(*this, std::move(launch), std::max(1, frame.threads),
                                                 std::max(1, frame.renderThreads), frame.taskSize, deadline, messages);
  shading->at_ = frame.at;
  messages.info(Module::Sandbox, frame.at,
                "shading in a sandbox worker with " + std::to_string(std::max(1, frame.threads)) + " threads (" +
                    settings_.workerPath + ")");
  if (!shading->start()) return nullptr;
  return shading;
}

void WorkerPool::describeScene(const db::Database& db, const std::map<db::Tag, std::string>& textureFiles,
                               int verbosity, WorkerLaunch& launch) const {
  launch.workerPath = settings_.workerPath;
  launch.snapshot = writeSceneSnapshot(db, libraries_, textureFiles, &launch.snapshotLines);
  std::set<std::string> folders(systemReadableFolders().begin(), systemReadableFolders().end());
  for (const plugins::LinkedLibraryFile& l : libraries_.libraries()) folders.insert(folderOf(l.canonical));
  for (const auto& [tag, file] : textureFiles)
    if (!file.empty()) folders.insert(folderOf(file));
  // The light profiles' files, which mi_lightprofile_sample reads in the worker.
  db.forEach([&](const db::StoredElement& e) {
    if (e.element.kind != mi::ElementKind::LightProfile) return;
    const std::string file = plugins::lightProfilePath(e);
    if (isRegularFile(file)) folders.insert(folderOf(canonicalPath(file)));
  });
  folders.insert(render::oiioModulePath());
  for (const std::string& f : folders) launch.readableFolders += f + "\n";
  launch.verbosity = verbosity;
  launch.addressSpaceLimit = settings_.memoryBytes;
  launch.quarantined = quarantined();
}

WorkerLaunch WorkerPool::oneOffLaunch(const db::Database& db, int verbosity) const {
  WorkerLaunch launch;
  describeScene(db, {}, verbosity, launch);
  launch.callOnly = true;
  // Its whole work happens while it starts: setting up plus one job's deadline.
  const double seconds = settings_.jobTimeoutSeconds > 0 ? settings_.jobTimeoutSeconds : 20;
  launch.setupTimeout = std::chrono::milliseconds(int64_t(1000 * (60 + seconds)));
  return launch;
}

bool WorkerPool::runCall(const db::Database& db, const std::string& statement, const SourceLocation& at,
                         Messages& messages) {
  WorkerLaunch launch = oneOffLaunch(db, messages.level());
  launch.snapshotLines.mark(nextLineOf(launch.snapshot), at);
  launch.snapshot += statement;
  WorkerProcess worker;
  WorkerFailure failure;
  if (worker.start(launch, messages, failure)) {
    worker.stop(messages);
    return true;
  }
  messages.error(Module::Sandbox, at, "call: the sandbox worker failed: " + failure.describe());
  recordFailure(failure);
  return false;
}

bool WorkerPool::runGeometry(const db::Database& db, const std::string& instance, const SourceLocation& at,
                             Messages& messages, std::string& elements) {
  WorkerLaunch launch = oneOffLaunch(db, messages.level());
  launch.geometryInstance = instance;
  launch.resultCapacity = kGeometryResultBytes;  // a sparse file: pages cost only once written
  WorkerProcess worker;
  WorkerFailure failure;
  if (worker.start(launch, messages, failure)) {
    const bool fits = worker.result(elements);
    worker.stop(messages);
    if (fits) return true;
    messages.error(Module::Sandbox, at,
                   "instance \"" + instance + "\": the sandbox worker that ran its geometry shader claimed more "
                   "text than its result area holds; nothing it made is used");
    return false;
  }
  messages.error(Module::Sandbox, at,
                 "instance \"" + instance + "\": its geometry shader failed in the sandbox worker: " + failure.describe());
  recordFailure(failure);
  return false;
}

bool WorkerPool::runOutputShader(const db::Database& db, const std::string& cameraInstance, const std::string& options,
                                 int output, render::ImageBuffer& image, render::ImageBuffer* depth,
                                 const SourceLocation& at, Messages& messages) {
  const size_t pixels = size_t(image.width) * size_t(image.height);
  if (image.channels != 4 || image.pixels.size() != 4 * pixels || (depth && depth->pixels.size() != pixels)) return false;
  WorkerLaunch launch = oneOffLaunch(db, messages.level());
  launch.cameraInstance = cameraInstance;
  launch.options = options;
  launch.outputIndex = output;
  launch.outputWidth = image.width;
  launch.outputHeight = image.height;
  launch.outputDepth = depth != nullptr;
  // The image as the worker sees it: r g b a of every pixel, then the depths.
  std::vector<float> seed(image.pixels.begin(), image.pixels.end());
  if (depth) seed.insert(seed.end(), depth->pixels.begin(), depth->pixels.end());
  launch.resultSeed = seed.data();
  launch.resultCapacity = seed.size() * sizeof(float);
  WorkerProcess worker;
  WorkerFailure failure;
  if (!worker.start(launch, messages, failure)) {
    messages.error(Module::Sandbox, at, "output shader: the sandbox worker failed: " + failure.describe() +
                                            "; the images are written without this shader");
    recordFailure(failure);
    return false;
  }
  // Read once the worker has ended: nothing writes into its block any more.
  worker.stop(messages);
  const uint64_t replaced = copyCheckedBand(reinterpret_cast<const float*>(worker.resultArea()), image.width,
                                            image.height, image.pixels.data(), depth ? depth->pixels.data() : nullptr,
                                            size_t(image.width));
  if (replaced)
    messages.warning(Module::Sandbox, at,
                     std::to_string(replaced) + " values the output shader left were not finite and were replaced");
  return true;
}

bool WorkerPool::recordFailure(const WorkerFailure& failure) {
  std::lock_guard<std::mutex> hold(lock_);
  failures_.push_back(failure);
  if (failure.shader.empty()) return false;
  if (++failuresOf_[failure.shader] != 2) return false;
  quarantined_.push_back(failure.shader);
  shaders_.quarantine(failure.shader);
  return true;
}

uint64_t WorkerPool::quarantineGeneration() const {
  std::lock_guard<std::mutex> hold(lock_);
  return quarantined_.size();
}

std::vector<WorkerFailure> WorkerPool::failures() const {
  std::lock_guard<std::mutex> hold(lock_);
  return failures_;
}

std::vector<std::string> WorkerPool::quarantined() const {
  std::lock_guard<std::mutex> hold(lock_);
  return quarantined_;
}

}  // namespace sandray::sandbox
