// The image sampler's lattice rows: for each point of a window's lattice, its sample values
// (r g b a, and the depth where the sampler keeps it) and a state byte, held for a strip of
// rows at a time.
//
// Rows are held in blocks of a power of two rows, taken from a pool of huge pages and given
// back to it, so that adding rows below and dropping rows above moves nothing already held:
// threads may sample and filter rows in blocks already held while the lattice gains and
// loses others (a contiguous strip instead moved every kept row at each drop, and could not
// be grown while other threads read it). A block is found by its index in a table of slots,
// a power of two of them, so finding a point's row costs a shift and a mask.
//
// Internal to the image sampler (image_sampler.cpp); header-only so that the sampler's
// valgrind check (tests/image_sampler_reads_check.cpp) compiles it with its client requests.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#ifdef SANDRAY_VALGRIND_CLIENT_REQUESTS
#include <valgrind/memcheck.h>
#endif

#include "base/huge_page_allocator.h"
#include "render/image_sampler.h"

namespace sandray::render {

class LatticeRows {
 public:
  // A sandbox worker's thread samples band after band, and the fresh huge pages of a new
  // lattice for each cost the kernel's zeroing of them (bench/scenes/aa.mi at 1536 x 1152,
  // `samples 0 3` with nothing split: 71 bands of 36 MB). ReusedOnThisThread keeps the pool
  // for the thread's next lattice, up to kKeptBytes, so that a thread does not hold a large
  // lattice for good.
  enum class Storage { Own, ReusedOnThisThread };
  static constexpr size_t kKeptBytes = size_t(256) << 20;
  // A block holds the largest power of two of rows that fits in this (and in the caller's
  // limit), at least one, and no more than `maxBlockRows`.
  static constexpr size_t kBlockBytes = size_t(4) << 20;

  // Rows of `width` points of `values` floats. `maxBlockRows` is a power of two: the rows that
  // one task samples together, so that blocks start where tasks' rows do. A block takes no
  // more than `maxBlockBytes` (nor kBlockBytes) unless one row does.
  LatticeRows(int width, int maxBlockRows, int values, size_t maxBlockBytes, Storage storage)
      : width_(width), values_(size_t(values)), reuse_(storage == Storage::ReusedOnThisThread) {
    const size_t rowBytes = size_t(width) * (values_ * sizeof(float) + 1);
    const size_t blockLimit = std::min(kBlockBytes, maxBlockBytes);
    while ((2 << shift_) <= maxBlockRows && rowBytes * (size_t(2) << shift_) <= blockLimit) ++shift_;
    blockRows_ = 1 << shift_;
    colorBytes_ = rounded(size_t(blockRows_) * size_t(width) * values_ * sizeof(float));
    blockBytes_ = colorBytes_ + rounded(size_t(blockRows_) * size_t(width));
    if (reuse_) pool_.swap(spare());
    carvePool();
  }
  ~LatticeRows() {
    if (reuse_ && pool_.bytes() <= kKeptBytes) pool_.swap(spare());
  }
  LatticeRows(const LatticeRows&) = delete;
  LatticeRows& operator=(const LatticeRows&) = delete;

  int blockRows() const { return blockRows_; }
  size_t blockBytes() const { return blockBytes_; }
  // The block that holds lattice row j.
  int blockOf(int j) const { return j >> shift_; }
  // The blocks held: [firstBlock(), endBlock()).
  int firstBlock() const { return firstBlock_; }
  int endBlock() const { return endBlock_; }

  float* color(int i, int j) {
    return slot(j).colors + (size_t(j & (blockRows_ - 1)) * width_ + size_t(i)) * values_;
  }
  uint8_t& state(int i, int j) { return slot(j).states[size_t(j & (blockRows_ - 1)) * width_ + size_t(i)]; }

  // An empty lattice starts at the block of `row` instead of the window's first.
  void startAt(int row) {
    if (endBlock_ == firstBlock_) firstBlock_ = endBlock_ = blockOf(row);
  }
  // Room for `blocks` blocks at once: until more are held, holding a block never moves the
  // table of slots, so other threads may go on reading held blocks meanwhile.
  void reserveBlocks(int blocks) { growTable(blocks); }
  // Holds the blocks up to the one of `lastRow`, their states empty.
  void extendTo(int lastRow) {
    const int first = endBlock_;
    holdThrough(blockOf(lastRow));
    for (int b = first; b < endBlock_; ++b) clearBlock(b);
  }
  // Holds the blocks up to `lastBlock` without clearing them: the caller clears each with
  // clearBlock before anything reads it. Without moving the table when reserveBlocks allowed for them.
  void holdThrough(int lastBlock) {
    if (lastBlock < endBlock_) return;
    growTable(lastBlock + 1 - firstBlock_);
    for (; endBlock_ <= lastBlock; ++endBlock_) slots_[size_t(endBlock_) & slotMask_] = takeBlock();
  }
  void clearBlock(int block) {
    Block& b = slots_[size_t(block) & slotMask_];
    std::memset(b.states, kEmptyState, size_t(blockRows_) * width_);
#ifdef SANDRAY_VALGRIND_CLIENT_REQUESTS
    VALGRIND_MAKE_MEM_UNDEFINED(b.colors, size_t(blockRows_) * width_ * values_ * sizeof(float));
#endif
  }
  // Gives back the blocks that hold only rows before `row`.
  void dropBelow(int row) {
    const int keep = std::min(blockOf(row), endBlock_);
    for (; firstBlock_ < keep; ++firstBlock_) pool_.free.push_back(slots_[size_t(firstBlock_) & slotMask_].colors);
  }

  // A state the lattice's points start in.
  static constexpr uint8_t kEmptyState = 0;

 private:
  struct Block {
    float* colors = nullptr;
    uint8_t* states = nullptr;
  };
  // Huge-page slabs, carved into blocks; `free` holds the blocks not in use, by their start.
  struct Pool {
    struct Slab {
      uint8_t* start;
      size_t bytes;
    };
    std::vector<Slab> slabs;
    std::vector<float*> free;
    Pool() = default;
    Pool(const Pool&) = delete;
    Pool& operator=(const Pool&) = delete;
    ~Pool() {
      for (const Slab& s : slabs) HugePageAllocator<uint8_t>().deallocate(s.start, s.bytes);
    }
    size_t bytes() const {
      size_t total = 0;
      for (const Slab& s : slabs) total += s.bytes;
      return total;
    }
    void swap(Pool& other) {
      slabs.swap(other.slabs);
      free.swap(other.free);
    }
  };
  static Pool& spare() {
    thread_local Pool kept;
    return kept;
  }
  static size_t rounded(size_t bytes) { return (bytes + 63) / 64 * 64; }
  static constexpr size_t kSlabBlocks = 16, kSlabBytes = size_t(64) << 20;

  // Every block of every slab free, at this lattice's block size; slabs too small for one go.
  void carvePool() {
    pool_.free.clear();
    std::vector<Pool::Slab> kept;
    for (const Pool::Slab& s : pool_.slabs) {
      if (s.bytes < blockBytes_) {
        HugePageAllocator<uint8_t>().deallocate(s.start, s.bytes);
        continue;
      }
      kept.push_back(s);
      for (size_t at = 0; at + blockBytes_ <= s.bytes; at += blockBytes_)
        pool_.free.push_back(reinterpret_cast<float*>(s.start + at));
    }
    pool_.slabs.swap(kept);
    // Taken from the back: the slabs' first blocks first, whose pages are the likeliest touched.
    std::reverse(pool_.free.begin(), pool_.free.end());
  }
  Block takeBlock() {
    if (pool_.free.empty()) {
      // Whole huge pages, with room for kSlabBlocks blocks up to kSlabBytes, one block beyond:
      // touching any part of a huge page faults all of it in, so a slab of one block of 2.6 MB
      // would take 4 MB.
      const size_t hugePage = HugePageAllocator<uint8_t>::kHugePage;
      const size_t wanted = std::max(blockBytes_, std::min(kSlabBlocks * blockBytes_, kSlabBytes));
      const size_t bytes = (wanted + hugePage - 1) / hugePage * hugePage;
      pool_.slabs.push_back({HugePageAllocator<uint8_t>().allocate(bytes), bytes});
      const Pool::Slab& s = pool_.slabs.back();
      for (size_t at = (s.bytes / blockBytes_ - 1) * blockBytes_;; at -= blockBytes_) {
        pool_.free.push_back(reinterpret_cast<float*>(s.start + at));
        if (at == 0) break;
      }
    }
    float* colors = pool_.free.back();
    pool_.free.pop_back();
    return {colors, reinterpret_cast<uint8_t*>(colors) + colorBytes_};
  }
  // A table of at least `blocks` slots, the held blocks in their new slots.
  void growTable(int blocks) {
    if (size_t(blocks) <= slots_.size()) return;
    size_t size = 1;
    while (size < size_t(blocks)) size *= 2;
    std::vector<Block> grown(size);
    for (int b = firstBlock_; b < endBlock_; ++b) grown[size_t(b) & (size - 1)] = slots_[size_t(b) & slotMask_];
    slots_.swap(grown);
    slotMask_ = size - 1;
  }
  Block& slot(int j) { return slots_[size_t(j >> shift_) & slotMask_]; }

  size_t width_, values_;
  bool reuse_;
  int shift_ = 0, blockRows_ = 1;
  size_t colorBytes_ = 0, blockBytes_ = 0;
  Pool pool_;
  std::vector<Block> slots_;
  size_t slotMask_ = 0;
  int firstBlock_ = 0, endBlock_ = 0;  // the blocks held: [firstBlock_, endBlock_)
};

}  // namespace sandray::render
