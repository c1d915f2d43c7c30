// Names the shader code that is running, so that a crash inside a shader
// library is reported with the library and the shader before the process dies.
// In a sandbox worker, each thread also publishes the running entry point to a word in shared
// memory, where the host reads it after the worker died or hung (sandbox/worker_channel.h).
// Around every shader call, so inline: a few thread-local stores, and in a worker a check of
// two words and a store. Out of line, with a virtual call to publish, it cost 6.1 ns a call
// in-process and 8.0-8.4 ns in a worker; inline 2.9 and 4.4 ns (a micro-benchmark; a connected
// shader call of `scripts/bench calls` went from 33-34 ns to 29-30 ns, docs/benchmarks.md).
#pragma once

#include <atomic>
#include <cstdint>

namespace sandray::plugins {

namespace breadcrumb_detail {
struct ThreadCrumb {
  const char* entry = nullptr;
  const char* library = nullptr;
  std::atomic<uint64_t>* published = nullptr;  // CrashBreadcrumb::publishTo
  bool prepared = false;                       // the signal handlers and this thread's alternate stack are set
};
inline thread_local ThreadCrumb tCrumb;
struct Guard {
  const volatile uint32_t* words[2] = {nullptr, nullptr};
  uint32_t intact[2] = {0, 0};
  void (*broken)() = nullptr;
};
inline Guard gGuard;
void prepareThread();
inline void publish(ThreadCrumb& t, const char* entry) {
  t.published->store(reinterpret_cast<uint64_t>(entry), std::memory_order_release);
}
inline void checkGuard() {
  if (gGuard.broken && (*gGuard.words[0] != gGuard.intact[0] || *gGuard.words[1] != gGuard.intact[1])) gGuard.broken();
}
}  // namespace breadcrumb_detail

class CrashBreadcrumb {
 public:
  // The strings must outlive the breadcrumb (they belong to the shader host).
  CrashBreadcrumb(const char* entryPoint, const char* library)
      : previousEntry_(breadcrumb_detail::tCrumb.entry), previousLibrary_(breadcrumb_detail::tCrumb.library) {
    breadcrumb_detail::ThreadCrumb& t = breadcrumb_detail::tCrumb;
    if (__builtin_expect(!t.prepared, 0)) breadcrumb_detail::prepareThread();
    t.entry = entryPoint;
    t.library = library;
    if (t.published) {
      // Called from shader code: the caller is checked before it is no longer named (a call from
      // the renderer follows a return, which was checked).
      if (previousEntry_) breadcrumb_detail::checkGuard();
      breadcrumb_detail::publish(t, entryPoint);
    }
  }
  ~CrashBreadcrumb() {
    breadcrumb_detail::ThreadCrumb& t = breadcrumb_detail::tCrumb;
    if (t.published) {
      breadcrumb_detail::checkGuard();  // before the entry that returns is no longer named
      breadcrumb_detail::publish(t, previousEntry_);
    }
    t.entry = previousEntry_;
    t.library = previousLibrary_;
  }

  // Told about every entry point a shader library has, once, when it is resolved. Null by default.
  struct Sink {
    virtual ~Sink() = default;
    // `shader`: the declared shader the entry point belongs to.
    virtual void announce(const char* entryPoint, const char* shader, const char* library) = 0;
    // From the fatal-signal handler, on the thread that crashed: async-signal-safe work only.
    virtual void crashed() {}
  };
  static void setSink(Sink* sink);
  static void announce(const char* entryPoint, const char* shader, const char* library);

  // Where the calling thread publishes the entry point that starts or stops running on it (the
  // address of its name; 0: none), with a release store; null: nowhere (the default).
  static void publishTo(std::atomic<uint64_t>* word) { breadcrumb_detail::tCrumb.published = word; }
  // As each entry point returns, or calls another, on a thread that publishes, the words `first`
  // and `second` are checked against `intact`, and `broken` is called (on that thread, still
  // naming the code that ran) when they differ: shader code that overwrote them is caught as it
  // returns. Set before any thread publishes; null `broken`: no check.
  static void guard(const volatile uint32_t* first, const volatile uint32_t* second, const uint32_t intact[2],
                    void (*broken)());

  CrashBreadcrumb(const CrashBreadcrumb&) = delete;
  CrashBreadcrumb& operator=(const CrashBreadcrumb&) = delete;

 private:
  const char* previousEntry_;
  const char* previousLibrary_;
};

}  // namespace sandray::plugins
