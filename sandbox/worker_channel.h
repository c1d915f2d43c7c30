// The shared-memory block between the host and one sandbox worker incarnation: what the
// worker needs to start, its breadcrumbs, and one job slot per render thread of the host. A
// job is a band of pixel rows of the image: the worker samples, shades and filters it
// (render::sampleWindowRows) and leaves its pixels in the slot. The worker's shading threads
// are fewer than the slots: thread t serves the slots t, t + threads, t + 2 threads, ..., so
// it renders one slot's band while another slot's render thread on the host files its
// pixels and asks for its next band. A fresh block is made for every worker the host
// starts, and its name is removed from /dev/shm as soon as both sides have it mapped.
//
// Rules (../shared/DEPS.md §6): no lock is ever taken in this block; wake-ups are futex
// words that a dead peer cannot poison; the host bounds every wait with a deadline and
// treats every byte the worker writes as untrusted.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "base/map_ahead.h"
#include "render/image_sampler.h"
#include "render/render_settings.h"
#include "sandbox/futex_word.h"

namespace sandray::sandbox {

constexpr uint32_t kChannelMagic = 0x4b575253;  // "SRWK"
constexpr uint32_t kChannelProtocol = 2;
constexpr int kMaxJobPixels = 262144;  // a slot's pixels (only the pages a band writes are mapped)
constexpr int kMaxBreadcrumbs = 1024;
constexpr int kMaxQuarantined = 64;
constexpr int kMaxSlots = 2048;  // render threads: -threads is at most 1024, sampled on two each
constexpr int kPixelFloats = 5;  // r g b a and the depth
constexpr int32_t kChannelCorrupted = -2;  // `violation`: shader code overwrote the channel's header

enum class WorkerState : uint32_t {
  Starting = 0,
  Ready = 1,        // shaders bound, locked down: jobs may come
  SetupFailed = 2,  // `setupProblem` says why
};

// An entry point the worker may run: the host reads these to name what was running.
struct Breadcrumb {
  uint64_t key;  // the worker's address of the entry point's name; 0: free
  char entry[96];
  char shader[96];
  char library[320];
};

struct WorkerChannel {
  // --- written by the host before the worker starts ---
  uint32_t magic;
  uint32_t protocol;
  uint32_t layout;    // kChannelLayout: host and worker of one build
  uint32_t callOnly;  // 1: no render scene; the snapshot ends in a `call` statement, run while it is read
  uint32_t geometryOnly;  // 1 (with callOnly): run the geometry shader of `geometryInstance`, write what it made
  char geometryInstance[512];
  uint32_t outputOnly;  // 1 (with callOnly): run output statement `outputIndex` of the camera of `cameraInstance`
  int32_t outputIndex;  // on the image in the result area: r g b a of each pixel, then (outputDepth) its depth
  int32_t outputWidth, outputHeight;
  uint32_t outputDepth;
  uint32_t loadImageModule;  // 1: the scene has image textures: load the OpenImageIO module before lockdown
  char arenaName[128];
  uint64_t arenaRoot;
  char cameraInstance[512];
  char options[512];
  render::ViewOverrides overrides;  // what shading sees of the command line (state->options, the camera)
  render::SamplingSettings sampling;  // the image's window, samples and filter
  uint32_t wantDepth;                 // 1: the bands' depths too
  uint32_t bandPixels;                // the most pixels a band has: see mapBandPages
  int32_t verbosity;
  uint64_t addressSpaceLimit;  // bytes of address space the worker may add after start-up; 0: none
  uint64_t snapshotOffset, snapshotSize;    // the scene snapshot (.mi text), in this block
  uint64_t readableOffset, readableSize;    // folders it may read, one per line, in this block
  uint64_t resultOffset, resultCapacity;    // where a geometry worker writes its elements (.mi text)
  uint32_t quarantineCount;
  char quarantined[kMaxQuarantined][96];  // shaders that run as the error shader

  // --- written by the worker ---
  std::atomic<uint32_t> state;
  char setupProblem[512];
  std::atomic<int32_t> violation;         // the system call a filter refused; -1: none; kChannelCorrupted
  std::atomic<int64_t> violationArgument;  // the refused call's first argument
  std::atomic<int32_t> failedSlot;        // the slot whose thread crashed or broke the policy; -1: unknown
  std::atomic<uint32_t> breadcrumbCount;  // entries of `breadcrumbs` in use
  Breadcrumb breadcrumbs[kMaxBreadcrumbs];
  std::atomic<uint32_t> stop;             // 1: every slot's thread exits at its next request
  render::RenderStatistics counters;      // the worker's shading counts, after each job
  std::atomic<uint64_t> resultSize;       // bytes of .mi text in the result area, set before Ready
  uint32_t slotCount;                     // set by the host; the slots follow the block's header
  uint32_t shadingThreads;                // set by the host: 1..slotCount
};

// One render thread's jobs. The host writes a job's rows, increments `request`, then rings
// the doorbell of the shading thread that serves the slot (in the slot with that thread's
// number); the thread renders the rows, counting its rows of samples in `progress`, writes
// their pixels and sets `response` to `request`.
struct JobSlot {
  std::atomic<uint32_t> request;
  SleeperWord response;
  // Shading thread k's, in slot k: incremented after every request to its slots.
  alignas(64) SleeperWord doorbell;
  // The key of the breadcrumb of the code running for this slot's job now; 0: none. Stored
  // around every shader call: on a cache line of its own, away from the words the host spins on.
  alignas(64) std::atomic<uint64_t> running;
  std::atomic<uint32_t> progress;  // rows of samples done: the host's deadline starts again at each
  alignas(64) int32_t firstRow, lastRow;  // the job: pixel rows [firstRow, lastRow) of the window
  // The rows' pixels: r g b a of each, then (with wantDepth) the depth of each.
  float pixels[kPixelFloats * kMaxJobPixels];
};

static_assert(std::is_trivially_copyable_v<render::ViewOverrides> && std::is_trivially_copyable_v<render::RenderStatistics> &&
                  std::is_trivially_copyable_v<render::SamplingSettings>,
              "the overrides, the sampling settings and the counts cross processes as bytes");
static_assert(std::is_trivially_default_constructible_v<JobSlot>,
              "making a slot in the fresh (zero) block must not touch its pixel pages");
static_assert(std::is_standard_layout_v<SleeperWord> && std::atomic<uint32_t>::is_always_lock_free &&
                  std::atomic<uint64_t>::is_always_lock_free && std::atomic<int32_t>::is_always_lock_free,
              "the channel's atomics must work across processes");

// Maps the pages of `slot` that a band of `pixels` pixels writes (r g b a, then with `depth`
// one depth each), in the host and in the worker before their first band (map_ahead.h): each
// page's first touch would otherwise fault on its own, in both processes (`samples -2 -2` at
// 1280 x 720, bands of 64 rows: 1.3 MB a slot, 3.7 ms of the worker's first band and 2 ms of
// the host's copy of it).
inline void mapBandPages(JobSlot& slot, size_t pixels, bool depth) {
  mapPagesAhead(slot.pixels, std::min(pixels, size_t(kMaxJobPixels)) * (depth ? kPixelFloats : 4) * sizeof(float));
}

// Host and worker must come from one build: the sizes of the block's parts say so.
constexpr uint32_t kChannelLayout = uint32_t(sizeof(WorkerChannel) * 131 + sizeof(JobSlot));
constexpr size_t kChannelHeaderBytes = (sizeof(WorkerChannel) + 4095) / 4096 * 4096;
constexpr size_t kSlotBytes = (sizeof(JobSlot) + 4095) / 4096 * 4096;  // a page apart: no false sharing
// The bytes a channel needs with `slots` job slots and `extra` bytes of snapshot and folder text after them.
inline size_t channelBytes(uint32_t slots, size_t extra) { return kChannelHeaderBytes + slots * kSlotBytes + extra; }
inline JobSlot& jobSlot(WorkerChannel& channel, uint32_t i) {
  return *reinterpret_cast<JobSlot*>(reinterpret_cast<char*>(&channel) + kChannelHeaderBytes + i * kSlotBytes);
}

}  // namespace sandray::sandbox
