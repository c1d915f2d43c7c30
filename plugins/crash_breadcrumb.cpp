#include "crash_breadcrumb.h"

#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <initializer_list>

namespace sandray::plugins {
namespace {

using breadcrumb_detail::tCrumb;

void say(const char* s) {
  ssize_t ignored = write(2, s, strlen(s));
  (void)ignored;
}

struct sigaction gPrevious[32];
CrashBreadcrumb::Sink* gSink = nullptr;

void onFatalSignal(int sig, siginfo_t* info, void* context) {
  if (gSink) gSink->crashed();
  if (tCrumb.entry) {
    say("sandray fatal: shader code crashed in ");
    say(tCrumb.entry);
    if (tCrumb.library) {
      say(" (library ");
      say(tCrumb.library);
      say(")");
    }
    say(sig == SIGSEGV ? ": segmentation fault\n" : sig == SIGFPE ? ": arithmetic exception\n"
        : sig == SIGBUS ? ": bus error\n" : sig == SIGILL ? ": illegal instruction\n" : ": aborted\n");
  }
  // Hand the signal on to whoever had it before (a sanitizer's report), else die of it.
  const struct sigaction& previous = gPrevious[sig];
  if ((previous.sa_flags & SA_SIGINFO) && previous.sa_sigaction) {
    previous.sa_sigaction(sig, info, context);
    return;
  }
  if (previous.sa_handler != SIG_DFL && previous.sa_handler != SIG_IGN && previous.sa_handler) {
    previous.sa_handler(sig);
    return;
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

void installOnce() {
  static bool installed = [] {
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) {
      struct sigaction sa;
      memset(&sa, 0, sizeof sa);
      sa.sa_sigaction = onFatalSignal;
      sa.sa_flags = SA_SIGINFO | SA_NODEFER | SA_ONSTACK;
      sigaction(sig, &sa, &gPrevious[sig]);
    }
    return true;
  }();
  (void)installed;
}

}  // namespace

// A stack overflow in shader code must still reach the handler: each thread that
// runs shaders gets an alternate signal stack once.
static void ensureAlternateStack() {
  stack_t current;
  if (sigaltstack(nullptr, &current) == 0 && !(current.ss_flags & SS_DISABLE)) return;  // someone set one
  static thread_local char area[64 * 1024];
  stack_t st;
  memset(&st, 0, sizeof st);
  st.ss_sp = area;
  st.ss_size = sizeof area;
  sigaltstack(&st, nullptr);
}

namespace breadcrumb_detail {
void prepareThread() {
  installOnce();
  ensureAlternateStack();
  tCrumb.prepared = true;
}
}  // namespace breadcrumb_detail

void CrashBreadcrumb::setSink(Sink* sink) { gSink = sink; }

void CrashBreadcrumb::announce(const char* entryPoint, const char* shader, const char* library) {
  if (gSink) gSink->announce(entryPoint, shader, library);
}

void CrashBreadcrumb::guard(const volatile uint32_t* first, const volatile uint32_t* second, const uint32_t intact[2],
                            void (*broken)()) {
  breadcrumb_detail::Guard& g = breadcrumb_detail::gGuard;
  const bool on = first && second && intact && broken;
  g.words[0] = first;
  g.words[1] = second;
  g.intact[0] = on ? intact[0] : 0;
  g.intact[1] = on ? intact[1] : 0;
  g.broken = on ? broken : nullptr;
}

}  // namespace sandray::plugins
