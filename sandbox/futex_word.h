// Waiting on and waking a 32-bit word in shared memory: a short spin (the peer is often
// about to answer), then the futex system call, always with a deadline. A peer that died
// cannot leave such a word in a state that blocks the other side (DEPS.md §6).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace sandray::sandbox {

// About 70 µs of spinning on this machine's CPUs (measured: 4,000 `pause` instructions).
constexpr int kDefaultSpins = 4000;

// Returns once `word` differs from `value` (true) or when `timeout` has passed (false),
// spinning `spins` times before it sleeps.
bool waitWhileEquals(const std::atomic<uint32_t>& word, uint32_t value, std::chrono::nanoseconds timeout,
                     int spins = kDefaultSpins);
void wakeAll(std::atomic<uint32_t>& word);

// A futex word that counts the threads asleep on it, so that a change costs a system call
// only when one sleeps. System calls are dear here: with page-table isolation and no PCID
// (this machine), every kernel entry flushes the TLB of the shading code that made it.
// A peer that forges `sleepers` can only make the other side wake late (every wait has a
// deadline) or make system calls for nothing.
struct SleeperWord {
  std::atomic<uint32_t> value;
  std::atomic<uint32_t> sleepers;
};
bool waitWhileEquals(SleeperWord& word, uint32_t value, std::chrono::nanoseconds timeout, int spins = kDefaultSpins);
// Sets the word to `value` (or adds one) and wakes its sleepers, if any.
void publish(SleeperWord& word, uint32_t value);
void increment(SleeperWord& word);

}  // namespace sandray::sandbox
