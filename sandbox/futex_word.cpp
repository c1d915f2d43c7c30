#include "futex_word.h"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <immintrin.h>

namespace sandray::sandbox {
namespace {

bool spinWhileEquals(const std::atomic<uint32_t>& word, uint32_t value, int spins) {
  for (int i = 0; i < spins; ++i) {
    if (word.load(std::memory_order_acquire) != value) return true;
    _mm_pause();
  }
  return false;
}

// One futex wait of at most `left`, while `word` still holds `value`.
void sleepWhileEquals(const std::atomic<uint32_t>& word, uint32_t value, std::chrono::nanoseconds left) {
  auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
  timespec relative{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  // Not FUTEX_PRIVATE: the word is shared between processes.
  syscall(SYS_futex, reinterpret_cast<const uint32_t*>(&word), FUTEX_WAIT, value, &relative, nullptr, 0);
}

template <class BeforeSleep, class AfterSleep>
bool waitUntilChanged(const std::atomic<uint32_t>& word, uint32_t value, std::chrono::nanoseconds timeout, int spins,
                      BeforeSleep before, AfterSleep after) {
  if (spinWhileEquals(word, value, spins)) return true;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    before();
    // Read after saying so: a peer that changes the word from now on sees the sleeper.
    const bool unchanged = word.load(std::memory_order_seq_cst) == value;
    auto left = deadline - std::chrono::steady_clock::now();
    if (unchanged && left > std::chrono::nanoseconds(0)) sleepWhileEquals(word, value, left);
    after();
    if (word.load(std::memory_order_acquire) != value) return true;
    if (deadline <= std::chrono::steady_clock::now()) return false;
  }
}

}  // namespace

bool waitWhileEquals(const std::atomic<uint32_t>& word, uint32_t value, std::chrono::nanoseconds timeout, int spins) {
  return waitUntilChanged(word, value, timeout, spins, [] {}, [] {});
}

void wakeAll(std::atomic<uint32_t>& word) {
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(&word), FUTEX_WAKE, INT32_MAX, nullptr, nullptr, 0);
}

bool waitWhileEquals(SleeperWord& word, uint32_t value, std::chrono::nanoseconds timeout, int spins) {
  return waitUntilChanged(
      word.value, value, timeout, spins, [&] { word.sleepers.fetch_add(1, std::memory_order_seq_cst); },
      [&] { word.sleepers.fetch_sub(1, std::memory_order_relaxed); });
}

void publish(SleeperWord& word, uint32_t value) {
  word.value.store(value, std::memory_order_seq_cst);
  if (word.sleepers.load(std::memory_order_seq_cst) != 0) wakeAll(word.value);
}

void increment(SleeperWord& word) {
  word.value.fetch_add(1, std::memory_order_seq_cst);
  if (word.sleepers.load(std::memory_order_seq_cst) != 0) wakeAll(word.value);
}

}  // namespace sandray::sandbox
