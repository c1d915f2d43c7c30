#include "worker_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>

#include "sandbox/band_values.h"
#include "sandbox/futex_word.h"
#include "sandbox/lockdown.h"

extern char** environ;

namespace sandray::sandbox {
namespace {

constexpr size_t kMaxMessageLines = 1000;  // per incarnation: a worker cannot flood the log
constexpr size_t kMaxLineBytes = 2000;
constexpr int kHostSpins = 200;
constexpr size_t kResultAlignment = 64;
std::atomic<uint64_t> gBlocks{0};

std::string signalName(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

std::string fixed(const char* bytes, size_t size) { return std::string(bytes, strnlen(bytes, size)); }

void copyText(char* to, const std::string& from, size_t size) {
  std::strncpy(to, from.c_str(), size - 1);
  to[size - 1] = 0;
}

// The environment of a worker: the host's, and sanitizer settings that let a crash be a
// crash and a refused allocation a null pointer, as without a sanitizer (its own handlers
// would turn them into an exit), and that need no ptrace (the leak checker does).
std::vector<std::string> workerEnvironment() {
  const std::string asan = "handle_segv=0:handle_sigbus=0:handle_abort=0:handle_sigfpe=0:handle_sigill=0:"
                           "detect_leaks=0:use_sigaltstack=0:allocator_may_return_null=1";
  const std::string ubsan = "handle_segv=0:handle_sigbus=0:handle_abort=0:handle_sigfpe=0:handle_sigill=0";
  std::string hostAsan, hostUbsan;
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    std::string v = *e;
    if (v.rfind("ASAN_OPTIONS=", 0) == 0) hostAsan = v.substr(13) + ":";
    else if (v.rfind("UBSAN_OPTIONS=", 0) == 0) hostUbsan = v.substr(14) + ":";
    else env.push_back(v);
  }
  // The host's settings first: the later of two settings wins.
  env.push_back("ASAN_OPTIONS=" + hostAsan + asan);
  env.push_back("UBSAN_OPTIONS=" + hostUbsan + ubsan);
  return env;
}

}  // namespace

WorkerProcess::~WorkerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    int status;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (messagesFd_ >= 0) close(messagesFd_);
  releaseBlock();
}


void WorkerProcess::releaseBlock() {
  if (block_) munmap(block_, blockSize_);
  if (!blockName_.empty()) shm_unlink(blockName_.c_str());
  block_ = nullptr;
  channel_ = nullptr;
  blockName_.clear();
}

bool WorkerProcess::start(const WorkerLaunch& launch, Messages& messages, WorkerFailure& failure) {
  return spawn(launch, failure) && awaitReady(launch.setupTimeout, messages, failure);
}

bool WorkerProcess::spawn(const WorkerLaunch& launch, WorkerFailure& failure) {
  dead_ = true;  // until it is running
  failure = WorkerFailure{};
  failure.outcome = Outcome::SetupError;
  // A fresh block for every incarnation: nothing a dead worker left behind is reused.
  blockName_ = "/sandray-worker-" + std::to_string(getpid()) + "-" + std::to_string(gBlocks.fetch_add(1));
  slots_ = std::clamp<uint32_t>(launch.slots, 1, kMaxSlots);
  snapshotLines_ = launch.snapshotLines;
  shadingThreads_ = std::clamp<uint32_t>(launch.shadingThreads, 1, slots_);
  sequence_.assign(slots_, 0);
  const size_t header = channelBytes(slots_, 0);
  blockSize_ = channelBytes(slots_, launch.snapshot.size() + launch.readableFolders.size() + kResultAlignment +
                                        launch.resultCapacity);
  int fd = shm_open(blockName_.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0 || ftruncate(fd, off_t(blockSize_)) != 0) {
    failure.detail = std::string("cannot create its channel in /dev/shm: ") + std::strerror(errno);
    if (fd >= 0) close(fd);
    releaseBlock();
    return false;
  }
  block_ = mmap(nullptr, blockSize_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (block_ == MAP_FAILED) {
    block_ = nullptr;
    failure.detail = "cannot map its channel";
    releaseBlock();
    return false;
  }
  channel_ = new (block_) WorkerChannel();
  WorkerChannel& c = *channel_;
  c.slotCount = slots_;
  c.shadingThreads = shadingThreads_;
  // The block is fresh from ftruncate, all zero: the slots' words start at 0 as they are,
  // and of their pixel arrays only the pages a band writes are mapped.
  c.bandPixels = uint32_t(std::clamp(launch.bandPixels, 0, kMaxJobPixels));
  for (uint32_t i = 0; i < slots_; ++i) {
    new (&jobSlot(c, i)) JobSlot;
    if (!launch.callOnly) mapBandPages(jobSlot(c, i), c.bandPixels, launch.wantDepth);
  }
  c.failedSlot.store(-1);
  c.magic = kChannelMagic;
  c.protocol = kChannelProtocol;
  c.layout = kChannelLayout;
  c.callOnly = launch.callOnly ? 1 : 0;
  c.geometryOnly = launch.callOnly && !launch.geometryInstance.empty() ? 1 : 0;
  copyText(c.geometryInstance, launch.geometryInstance, sizeof c.geometryInstance);
  c.outputOnly = launch.callOnly && launch.outputIndex >= 0 ? 1 : 0;
  c.outputIndex = launch.outputIndex;
  c.outputWidth = launch.outputWidth;
  c.outputHeight = launch.outputHeight;
  c.outputDepth = launch.outputDepth ? 1 : 0;
  c.loadImageModule = launch.loadImageModule ? 1 : 0;
  copyText(c.arenaName, launch.arenaName, sizeof c.arenaName);
  c.arenaRoot = launch.arenaRoot;
  copyText(c.cameraInstance, launch.cameraInstance, sizeof c.cameraInstance);
  copyText(c.options, launch.options, sizeof c.options);
  c.overrides = launch.overrides;
  c.sampling = sampling_ = launch.sampling;
  c.wantDepth = launch.wantDepth ? 1 : 0;
  c.verbosity = launch.verbosity;
  c.addressSpaceLimit = launch.addressSpaceLimit;
  char* bytes = static_cast<char*>(block_);
  c.snapshotOffset = header;
  c.snapshotSize = launch.snapshot.size();
  std::memcpy(bytes + header, launch.snapshot.data(), launch.snapshot.size());
  c.readableOffset = header + launch.snapshot.size();
  c.readableSize = launch.readableFolders.size();
  std::memcpy(bytes + c.readableOffset, launch.readableFolders.data(), launch.readableFolders.size());
  // Aligned: an output shader's image is floats.
  c.resultOffset = resultOffset_ =
      (c.readableOffset + launch.readableFolders.size() + kResultAlignment - 1) / kResultAlignment * kResultAlignment;
  c.resultCapacity = resultCapacity_ = launch.resultCapacity;
  if (launch.resultSeed) std::memcpy(bytes + resultOffset_, launch.resultSeed, resultCapacity_);
  c.quarantineCount = uint32_t(std::min<size_t>(launch.quarantined.size(), kMaxQuarantined));
  for (uint32_t i = 0; i < c.quarantineCount; ++i) copyText(c.quarantined[i], launch.quarantined[i], sizeof c.quarantined[i]);
  c.violation.store(-1);

  int pipeFds[2];
  if (pipe2(pipeFds, O_CLOEXEC) != 0) {
    failure.detail = "cannot make its message pipe";
    releaseBlock();
    return false;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], 2);
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &all);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<std::string> env = workerEnvironment();
  std::vector<char*> envp;
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::string path = launch.workerPath, name = blockName_;
  char* argv[] = {path.data(), name.data(), nullptr};
  int rc = posix_spawn(&pid_, path.c_str(), &actions, &attributes, argv, envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  close(pipeFds[1]);
  if (rc != 0) {
    pid_ = -1;
    close(pipeFds[0]);
    failure.detail = "cannot start " + path + ": " + std::strerror(rc);
    releaseBlock();
    return false;
  }
  messagesFd_ = pipeFds[0];
  fcntl(messagesFd_, F_SETFL, O_NONBLOCK);
  startedAs_ = pid_;
  dead_ = false;
  return true;
}

bool WorkerProcess::awaitReady(std::chrono::milliseconds timeout, Messages& messages, WorkerFailure& failure) {
  std::lock_guard<std::mutex> hold(lifecycle_);
  failure = WorkerFailure{};
  failure.outcome = Outcome::SetupError;
  WorkerChannel& c = *channel_;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    uint32_t state = c.state.load(std::memory_order_acquire);
    if (state == uint32_t(WorkerState::Ready)) break;
    if (state == uint32_t(WorkerState::SetupFailed)) {
      std::string problem = fixed(c.setupProblem, sizeof c.setupProblem);
      failure = bury(false, nullptr, messages);
      failure.outcome = Outcome::SetupError;
      failure.detail = problem;
      return false;
    }
    int status;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      dead_ = true;
      failure = died(status, messages);
      failure.detail += " while starting";
      return false;
    }
    auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds(0)) {
      failure = bury(true, "not ready", messages);
      failure.outcome = Outcome::SetupError;
      nameRunningCode(failure, 0);  // a library's constructors that never returned, say
      return false;
    }
    waitWhileEquals(c.state, state, std::min<std::chrono::nanoseconds>(left, std::chrono::milliseconds(20)));
    drainMessages(messages, false);
  }
  drainMessages(messages, false);
  uint32_t known = std::min<uint32_t>(c.breadcrumbCount.load(std::memory_order_acquire), kMaxBreadcrumbs);
  knownCode_.assign(c.breadcrumbs, c.breadcrumbs + known);
  // Both sides have it mapped: the name can go, so nothing is left in /dev/shm whatever happens.
  shm_unlink(blockName_.c_str());
  blockName_.clear();
  return true;
}

WorkerProcess::JobResult WorkerProcess::renderRows(uint32_t slot, int first, int last, const RowsOut& out,
                                                   std::chrono::nanoseconds deadline, Messages& messages,
                                                   WorkerFailure& failure, bool& blamed, uint64_t& badValues) {
  if (dead_ || slot >= slots_) return JobResult::Lost;
  WorkerChannel& c = *channel_;
  JobSlot& job = jobSlot(c, slot);
  job.firstRow = first;
  job.lastRow = last;
  const uint32_t number = ++sequence_[slot];
  job.request.store(number, std::memory_order_release);
  ringDoorbell(slot);
  // The deadline is for a row of samples: it starts again whenever the worker says it
  // finished one, but no more often than the band has rows of samples, so a worker that
  // forges its count cannot make the host wait for ever.
  auto until = std::chrono::steady_clock::now() + deadline;
  uint32_t rowsSeen = job.progress.load(std::memory_order_relaxed);
  int restartsLeft = render::sampleRowsOfBand(sampling_, first, last);
  // Only this thread writes the slot's request; the worker may write anything anywhere.
  auto corrupted = [&] {
    std::lock_guard<std::mutex> hold(lifecycle_);
    if (dead_) return JobResult::Lost;
    failure = bury(false, nullptr, messages);
    failure.outcome = Outcome::Violation;
    failure.detail = "it corrupted its job channel";
    blamed = true;
    return JobResult::Failed;
  };
  for (;;) {
    uint32_t response = job.response.value.load(std::memory_order_acquire);
    if (response == number) break;
    if (dead_) return JobResult::Lost;
    if (response != number - 1) return corrupted();
    if (const uint32_t rows = job.progress.load(std::memory_order_relaxed); rows != rowsSeen && restartsLeft > 0) {
      rowsSeen = rows;
      --restartsLeft;
      until = std::chrono::steady_clock::now() + deadline;
    }
    auto left = until - std::chrono::steady_clock::now();
    // A short spin only: a band takes far longer than a wake-up, and spinning here would take
    // a core from the worker.
    // Only a wait that ends unanswered looks at the worker's health: no system calls per job.
    if (left > std::chrono::nanoseconds(0) &&
        waitWhileEquals(job.response, response, std::min<std::chrono::nanoseconds>(left, std::chrono::milliseconds(20)),
                        kHostSpins))
      continue;
    std::lock_guard<std::mutex> hold(lifecycle_);
    if (dead_) continue;
    int status;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      failure = died(status, messages);
      blamed = failedSlot() < 0 || failedSlot() == int(slot);
      return JobResult::Failed;
    }
    if (std::chrono::steady_clock::now() >= until) {
      char why[64];
      std::snprintf(why, sizeof why, "no answer within %.1f s", std::chrono::duration<double>(deadline).count());
      failure = bury(true, why, messages);
      nameRunningCode(failure, int(slot));
      // A slot running no shader code waits for one that does: an init holds the shader host's lock.
      if (failure.shader.empty()) nameRunningCode(failure, -1);
      blamed = true;
      return JobResult::Failed;
    }
    drainMessages(messages, false);
  }
  if (c.magic != kChannelMagic || c.protocol != kChannelProtocol || job.firstRow != first || job.lastRow != last)
    return corrupted();
  badValues += copyCheckedBand(job.pixels, out.width, last - first, out.rgba, out.depth, out.rowStride);
  return JobResult::Done;
}

void WorkerProcess::ringDoorbell(uint32_t slot) { increment(jobSlot(*channel_, slot % shadingThreads_).doorbell); }

render::RenderStatistics WorkerProcess::counters() const {
  return channel_ ? channel_->counters : render::RenderStatistics{};
}

bool WorkerProcess::result(std::string& text) const {
  text.clear();
  if (!channel_) return false;
  // The worker may have scribbled over the header: the host's own record of the area counts.
  const uint64_t size = channel_->resultSize.load(std::memory_order_acquire);
  if (size > resultCapacity_) return false;
  text.assign(static_cast<const char*>(block_) + resultOffset_, size);
  return true;
}

const char* WorkerProcess::resultArea() const {
  return channel_ ? static_cast<const char*>(block_) + resultOffset_ : nullptr;
}

int WorkerProcess::failedSlot() const {
  int slot = channel_ ? channel_->failedSlot.load(std::memory_order_acquire) : -1;
  return slot >= 0 && uint32_t(slot) < slots_ ? slot : -1;
}

void WorkerProcess::stop(Messages& messages) {
  std::lock_guard<std::mutex> hold(lifecycle_);
  if (pid_ <= 0) return;
  channel_->stop.store(1, std::memory_order_release);
  for (uint32_t i = 0; i < slots_; ++i) {
    jobSlot(*channel_, i).request.store(sequence_[i] + 1, std::memory_order_release);
    ringDoorbell(i);
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  int status;
  while (std::chrono::steady_clock::now() < until) {
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      break;
    }
    usleep(1000);
  }
  if (pid_ > 0) bury(true, "did not stop", messages);
  dead_ = true;
  drainMessages(messages, true);
}

WorkerFailure WorkerProcess::bury(bool timedOut, const char* why, Messages& messages) {
  WorkerFailure failure;
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    if (!timedOut) failure = died(status, messages);
  }
  dead_ = true;
  if (timedOut) {
    failure.outcome = Outcome::Timeout;
    failure.detail = why ? why : "";
  }
  drainMessages(messages, true);
  return failure;
}

WorkerFailure WorkerProcess::died(int status, Messages& messages) {
  dead_ = true;
  // Wake the other slots' threads: their jobs are lost with the worker.
  for (uint32_t i = 0; channel_ && i < slots_; ++i) wakeAll(jobSlot(*channel_, i).response.value);
  WorkerFailure failure;
  if (WIFSIGNALED(status)) {
    int sig = WTERMSIG(status);
    int call = channel_ ? channel_->violation.load(std::memory_order_acquire) : -1;
    if (call == kChannelCorrupted) {
      failure.outcome = Outcome::Violation;
      failure.detail = "it corrupted its job channel";
    } else if (sig == SIGSYS) {
      failure.outcome = Outcome::Violation;
      // An int argument arrives in the register's low half: openat's AT_FDCWD is -100, not 4294967196.
      const int64_t argument = channel_->violationArgument.load();
      const int64_t shown = uint64_t(argument) >> 32 == 0 ? int64_t(int32_t(uint32_t(argument))) : argument;
      failure.detail =
          call >= 0 ? "system call " + systemCallName(call) + "(" + std::to_string(shown) + ", ...) refused" : "SIGSYS";
    } else {
      failure.outcome = Outcome::Signaled;
      failure.detail = signalName(sig);
    }
  } else {
    failure.outcome = Outcome::Exited;
    failure.detail = "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  }
  nameRunningCode(failure, failedSlot());
  drainMessages(messages, true);
  return failure;
}

void WorkerProcess::nameRunningCode(WorkerFailure& failure, int slot) const {
  if (!channel_) return;
  // With no slot named (a kill from outside, _exit), the one slot running shader code, if
  // only one was.
  for (uint32_t i = 0; slot < 0 && i < slots_; ++i)
    if (jobSlot(*channel_, i).running.load(std::memory_order_acquire) != 0) {
      bool alone = true;
      for (uint32_t j = i + 1; j < slots_; ++j) alone = alone && jobSlot(*channel_, j).running.load() == 0;
      slot = alone ? int(i) : -2;
    }
  if (slot < 0) return;
  const uint64_t key = jobSlot(*channel_, uint32_t(slot)).running.load(std::memory_order_acquire);
  if (key == 0) return;
  auto name = [&](const Breadcrumb& b) {
    failure.entryPoint = fixed(b.entry, sizeof b.entry);
    failure.shader = fixed(b.shader, sizeof b.shader);
    failure.library = fixed(b.library, sizeof b.library);
  };
  for (const Breadcrumb& b : knownCode_)
    if (b.key == key) return name(b);
  // Code announced after start-up (a shader bound while shading): the worker's table as it is now.
  uint32_t n = std::min<uint32_t>(channel_->breadcrumbCount.load(std::memory_order_acquire), kMaxBreadcrumbs);
  for (uint32_t i = 0; i < n; ++i)
    if (channel_->breadcrumbs[i].key == key) return name(channel_->breadcrumbs[i]);
}

void WorkerProcess::drainMessages(Messages& messages, bool all) {
  if (messagesFd_ < 0) return;
  char buffer[8192];
  for (;;) {
    ssize_t n = read(messagesFd_, buffer, sizeof buffer);
    if (n > 0) {
      if (pending_.size() < 64 * kMaxLineBytes) pending_.append(buffer, size_t(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  if (all && !pending_.empty() && pending_.back() != '\n') pending_ += '\n';
  size_t start = 0;
  for (size_t end; (end = pending_.find('\n', start)) != std::string::npos; start = end + 1) {
    std::string line = pending_.substr(start, std::min(end - start, kMaxLineBytes));
    if (line.empty()) continue;
    if (++forwarded_ > kMaxMessageLines) continue;
    // severity \t module \t library \t location \t text, from the worker's PipeSink; anything
    // else (a shader's printf, a sanitizer) is passed on as a warning.
    std::vector<std::string> field;
    size_t from = 0;
    for (int i = 0; i < 4; ++i) {
      size_t tab = line.find('\t', from);
      if (tab == std::string::npos) break;
      field.push_back(line.substr(from, tab - from));
      from = tab + 1;
    }
    std::string who = "worker " + std::to_string(startedAs_);
    if (field.size() == 4 && field[0].size() == 1 && field[0][0] >= '0' && field[0][0] <= '6') {
      auto severity = static_cast<Severity>(std::max(1, field[0][0] - '0'));
      if (!field[2].empty()) who += " [" + field[2].substr(field[2].rfind('/') + 1) + "]";
      messages.report(severity, Module::Sandbox, SourceLocation{},
                      who + ": " + (field[3].empty() ? "" : snapshotLines_.translate(field[3]) + ": ") + line.substr(from));
    } else {
      messages.warning(Module::Sandbox, SourceLocation{}, who + " printed: " + line);
    }
  }
  pending_.erase(0, start);
  if (all) {
    close(messagesFd_);
    messagesFd_ = -1;
  }
}

}  // namespace sandray::sandbox
