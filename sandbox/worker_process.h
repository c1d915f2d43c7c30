// The host's side of one sandbox worker incarnation: its channel block (fresh for every
// incarnation), starting it with posix_spawn (no shell), handing jobs to its slots (one per
// render thread, used from that thread), and noticing when it dies, hangs or misbehaves.
// Everything read back from the worker is checked.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "base/messages.h"
#include "sandbox/outcome.h"
#include "sandbox/scene_snapshot.h"
#include "sandbox/worker_channel.h"

namespace sandray::sandbox {

// What every worker of a render starts with.
struct WorkerLaunch {
  std::string workerPath;        // the sandray-worker executable
  std::string snapshot;          // the scene (scene_snapshot.h)
  SnapshotLines snapshotLines;   // where its elements were defined, for the worker's messages
  std::string readableFolders;   // one per line
  std::string arenaName;
  uint64_t arenaRoot = 0;
  std::string cameraInstance, options;
  render::ViewOverrides overrides;
  render::SamplingSettings sampling;  // the image the worker renders bands of
  bool wantDepth = false;             // and whether with their depths
  int verbosity = 3;
  uint64_t addressSpaceLimit = 0;
  std::vector<std::string> quarantined;
  std::chrono::milliseconds setupTimeout{60000};
  uint32_t slots = 1;           // render threads of the host
  uint32_t shadingThreads = 1;  // threads of the worker, each serving every shadingThreads-th slot
  int bandPixels = 0;           // the most pixels a band has (0: none); their slot pages are mapped at the start
  bool callOnly = false;  // a worker for one `call` statement (at the end of the snapshot)
  std::string geometryInstance;  // with callOnly: run this instance's geometry shader instead
  size_t resultCapacity = 0;     // bytes it may write of what that shader made
  int outputIndex = -1;          // with callOnly: run this output statement's shader on the image below
  int outputWidth = 0, outputHeight = 0;
  bool outputDepth = false;
  const float* resultSeed = nullptr;  // what the result area holds when the worker starts (resultCapacity bytes)
  bool loadImageModule = false;  // the scene has image textures
};

class WorkerProcess {
 public:
  WorkerProcess() = default;
  ~WorkerProcess();  // kills and reaps a worker that is still alive
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  // Starts the worker and waits until it is ready to shade. False with `failure` set when it
  // could not start (it is then reaped).
  bool start(const WorkerLaunch& launch, Messages& messages, WorkerFailure& failure);
  // How a job went.
  enum class JobResult {
    Done,
    Failed,  // this call found the worker dead or stuck and buried it: `failure` says how
    Lost,    // the worker died of another slot's job (or is being buried): shade it again elsewhere
  };
  // Where a band's pixels go: row r of the band, pixel x at rgba[4 * (r * rowStride + x)]
  // and depth[r * rowStride + x] (depth may be null).
  struct RowsOut {
    float* rgba = nullptr;
    float* depth = nullptr;
    int width = 0;          // pixels a row: the window's width
    size_t rowStride = 0;   // pixels from one row to the next
  };
  // Has the worker render pixel rows [first, last) of the window in slot `slot` (at most
  // kMaxJobPixels pixels) and puts them in `out`. `deadline` is for each row of samples.
  // `badValues` counts values that were not finite (the pixel becomes 0). `blamed` tells,
  // for Failed, whether this slot's own job caused it.
  JobResult renderRows(uint32_t slot, int first, int last, const RowsOut& out, std::chrono::nanoseconds deadline,
                       Messages& messages, WorkerFailure& failure, bool& blamed, uint64_t& badValues);
  // Asks the worker to exit, gives it a moment, then kills it. Reaps it either way.
  void stop(Messages& messages);
  // The worker's shading counts as it last published them.
  render::RenderStatistics counters() const;
  // What a geometry worker wrote into its result area (.mi text, unchecked); false when the
  // size it claims does not fit the area.
  bool result(std::string& text) const;
  // The result area as the worker left it (resultCapacity bytes, unchecked).
  const char* resultArea() const;
  bool dead() const { return dead_.load(std::memory_order_acquire); }

 private:
  bool spawn(const WorkerLaunch& launch, WorkerFailure& failure);
  bool awaitReady(std::chrono::milliseconds timeout, Messages& messages, WorkerFailure& failure);
  // Forwards the complete lines the worker wrote to the host's messages. Under lifecycle_.
  void drainMessages(Messages& messages, bool all);
  // Kills (when alive) and reaps the worker and says how it ended. Under lifecycle_.
  WorkerFailure bury(bool timedOut, const char* why, Messages& messages);
  WorkerFailure died(int status, Messages& messages);
  void nameRunningCode(WorkerFailure& failure, int slot) const;
  // The slot the worker blamed itself on, if it is a real one; else -1.
  int failedSlot() const;
  void releaseBlock();
  // Tells the shading thread that serves `slot` that it has a job.
  void ringDoorbell(uint32_t slot);

  std::mutex lifecycle_;  // reaping, burying and the message pipe: any slot's thread may do them
  std::atomic<bool> dead_{false};
  pid_t pid_ = -1;
  pid_t startedAs_ = 0;  // its pid, for its messages (pid_ is -1 once it is reaped)
  int messagesFd_ = -1;
  std::string pending_;  // a partial line from the worker
  SnapshotLines snapshotLines_;
  size_t forwarded_ = 0;  // lines passed on to the host's messages
  std::string blockName_;
  void* block_ = nullptr;
  size_t blockSize_ = 0;
  WorkerChannel* channel_ = nullptr;
  uint32_t slots_ = 0, shadingThreads_ = 1;
  render::SamplingSettings sampling_;  // the image's, as the host gave it (the block's copy may be scribbled on)
  uint64_t resultOffset_ = 0, resultCapacity_ = 0;  // the geometry result area, as the host laid it out
  std::vector<uint32_t> sequence_;     // per slot: the last job's number
  std::vector<Breadcrumb> knownCode_;  // copied when the worker was ready: what it may run
};

}  // namespace sandray::sandbox
