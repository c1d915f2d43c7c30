#include "render/image_sampler.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <mutex>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_for_each.h>
#include <tbb/task_arena.h>

#include "base/cache_line_allocator.h"
#include "render/lattice_rows.h"
#include "render/sample_pattern.h"

namespace sandray::render {
namespace {

// A point's state: not yet known, traced, or interpolated by a cell of size 2^(s - kInterpolated).
constexpr uint8_t kEmpty = LatticeRows::kEmptyState, kTraced = 1, kInterpolated = 2;

// Values onto the end of `v` (push_back is cheaper than inserting a list at the end: measured).
template <typename V, typename... T>
void append(V& v, T... values) {
  (v.push_back(values), ...);
}

int log2Of(int power) {
  int l = 0;
  while ((1 << l) < power) ++l;
  return l;
}

// Where the lattice's points and cells lie for a window's settings, and which lattice rows a
// pixel row's filter reads.
class LatticeLayout {
 public:
  explicit LatticeLayout(const SamplingSettings& s) : settings_(s) {
    maxLevel_ = std::clamp(s.maxLevel, kMinSampleLevel, kMaxSampleLevel);
    minLevel_ = std::clamp(s.minLevel, kMinSampleLevel, maxLevel_);
    int evalLevel = std::max(0, maxLevel_);
    side_ = 1 << evalLevel;
    spacing_ = 1.0f / side_;
    tracedStep_ = 1 << (evalLevel - maxLevel_);
    cell_ = 1 << (evalLevel - minLevel_);
    windowX_ = std::max(0, s.x1 - s.x0) * side_;
    windowY_ = std::max(0, s.y1 - s.y0) * side_;
    cellsX_ = (windowX_ + cell_ - 1) / cell_;
    cellsY_ = (windowY_ + cell_ - 1) / cell_;
    nx_ = cellsX_ * cell_ + 1;
    filterTaps(settings_.filter.width, tapsX_, firstTapX_);
    filterTaps(settings_.filter.height, tapsY_, firstTapY_);
  }

  // The cell rows [cyLo, cyHi) that pixel rows [first, last) of the window depend on. A
  // point's value depends on its own cell row, and a point on the edge between two cell rows
  // on both: the cell rows the rows' filter reads, and the neighbour of each edge row among them.
  void cellRowsFor(int first, int last, int& cyLo, int& cyHi) const {
    cyLo = cyHi = 0;
    if (windowX_ == 0 || windowY_ == 0 || first >= last) return;
    const int lo = firstRowFor(first), hi = lastRowFor(last - 1);
    // Cells of one lattice step share no points that are not traced (`samples n n`).
    cyLo = std::max(0, cell_ == 1 || lo % cell_ != 0 ? lo / cell_ : lo / cell_ - 1);
    cyHi = std::min(cellsY_, hi / cell_ + 1);
  }

 protected:
  // The lattice offsets (from a pixel's first point) within the filter's reach, and their weights.
  void filterTaps(float support, std::vector<float>& weights, int& first) const {
    float r = 0.5f * support;
    first = static_cast<int>(std::ceil((0.5f - r) / spacing_ - 0.5f));
    int last = static_cast<int>(std::floor((0.5f + r) / spacing_ - 0.5f));
    weights.clear();
    for (int k = first; k <= last; ++k) weights.push_back(settings_.filter.weight1d((k + 0.5f) * spacing_ - 0.5f, support));
  }
  // The lattice rows a pixel row reads: its filter's reach and (for the depth) its own points.
  int lastRowFor(int pixelRow) const {
    return std::min(std::max(pixelRow * side_ + firstTapY_ + int(tapsY_.size()), (pixelRow + 1) * side_) - 1, windowY_ - 1);
  }
  int firstRowFor(int pixelRow) const { return std::max(0, pixelRow * side_ + std::min(firstTapY_, 0)); }
  size_t windowWidth() const { return size_t(std::max(0, settings_.x1 - settings_.x0)); }

  const SamplingSettings& settings_;
  int minLevel_ = 0, maxLevel_ = 0;
  int side_ = 1;          // lattice points per pixel side at the filter's level, max(0, max)
  float spacing_ = 1;     // pixels between lattice points
  int tracedStep_ = 1;    // lattice steps between points of the `max` level
  int cell_ = 1;          // lattice steps per side of a `min` cell
  int windowX_ = 0, windowY_ = 0, cellsX_ = 0, cellsY_ = 0, nx_ = 0;
  std::vector<float> tapsX_, tapsY_;
  int firstTapX_ = 0, firstTapY_ = 0;
};

// kPointValues: the values the lattice keeps a point, r g b a and, only where a depth image is
// written, the depth (a 5th less lattice without it: fewer pages to fault in and fewer cache
// lines to read).
template <int kPointValues>
class AdaptiveSampler : private LatticeLayout {
 public:
  // Pixel rows a filtering task takes, at most: a wide filter's pass along the lattice rows
  // is done again for the rows two tasks share, and its sums are held for the task's rows.
  static constexpr int kFilterChunk = 16;
  // The most lattice a band or stream holds where one row of cells or a filter's reach needs more
  // than SamplingSettings::latticeBytes.
  static constexpr size_t kMaxBandBytes = size_t(2) << 30;

  AdaptiveSampler(const SamplingSettings& s, SampleSource& source, LatticeRows::Storage storage)
      : LatticeLayout(s), source_(source), lattice_(nx_, cell_, kPointValues, s.latticeBytes / 16, storage) {
    // filterRow keeps a pixel's own point where the taps' products sum to nothing; so must the
    // corners, or writing a depth image would change the colours (lanczos 1 1 at level 1,
    // whose taps fall on its zeros). The same sum as filterRow's, for a pixel inside the window.
    double sumX = 0, sumY = 0, products = 0;
    for (float t : tapsX_) sumX += t;
    for (float t : tapsY_) sumY += t;
    for (float ty : tapsY_)
      for (float tx : tapsX_) products += double(ty * tx);
    edgeTapNorm_ = 1.0 / (sumX * sumY);
    // The contrast of each level from `min` down, the finest last.
    std::array<float, 4> contrast;
    std::copy_n(s.contrast, 4, contrast.begin());
    const float growth = std::isfinite(s.contrastGrowth) && s.contrastGrowth >= 1 ? s.contrastGrowth : 1.0f;
    for (int level = minLevel_; level <= maxLevel_; ++level) {
      levelContrast_.push_back(contrast);
      for (float& c : contrast) c *= growth;
    }
    if (std::fabs(products) > 1e-12) {
      cornerWeights(tapsX_, firstTapX_, sumX, cornerWeightsX_);
      cornerWeights(tapsY_, firstTapY_, sumY, cornerWeightsY_);
    }
  }

  uint64_t run(float* pixels, float* depth, int imageWidth, ProgressBar* progress) {
    if (windowX_ == 0 || windowY_ == 0) return 0;
    fromCorners_ = canFilterFromCorners(depth);
    if (cell_ > 1 && settings_.streamRows && stream(pixels, depth, imageWidth, progress)) return samples_;
    // Otherwise band by band (uniform sampling, whose rows share nothing, and rows of cells
    // too tall to stream). A band is worked on at once. Each ends in a wait for the slowest
    // thread, so a band of cells is tall (uniform sampling's are not, below): up to 512
    // lattice rows where the lattice takes no more than
    // the budget (bench/scenes/aa.mi, median of 7: 64 rows 0.146 s, 128 rows 0.139 s, 256
    // rows 0.137 s, 512 rows 0.134 s with `samples 1 3`; 0.057 s to 0.049 s with `samples 0
    // 2`), at least 64 rows, and no more than an eighth of the window, whose progress is shown
    // band by band. Memory stays a strip of the image. Even, so both halves of a band are the
    // same size. 64 MB rather than 32: at
    // level 3 a lattice row of a 1920-wide image takes 322 KB, and bands of 13 pixel rows
    // waited more than they worked (`samples 0 3` at 1920 x 1440, medians of 5 alternating,
    // with the filter's finer tasks below: 1.212 s at 32 MB, 1.153 s at 64, 1.149 s at 128).
    const size_t rowBytes = size_t(nx_) * (kPointValues * sizeof(float) + 1);
    const int rows = std::min(int(std::clamp<size_t>(settings_.latticeBytes / rowBytes, 64, 512)), std::max(64, (windowY_ + 7) / 8));
    int band = std::max(8, (rows + cell_ - 1) / cell_);
    // A band's lattice stays near kMaxBandBytes, but holds two rows of cells at least, which
    // can take more: `samples -6 4` at 1920 x 1080 took 5.9 GB without this, and at 4096 wide
    // takes 2.8 GB with it (docs/language.md).
    band = std::max(2, std::min(band, int(std::min<size_t>(kMaxBandBytes / (rowBytes * size_t(cell_)), 1 << 20))));
    band += band & 1;
    // Uniform sampling's rows share nothing and cost about the same, so its bands need no
    // height to keep the threads busy: 64 rows, within an eighth of the budget, touch fewer
    // fresh pages (uniform 16 at 1920 x 1440, medians of 7 alternating, with each row's block
    // cleared by its own task below: 2.049 s to 1.993 s, and 1.981 s to 1.947 s in a second
    // run; the same image).
    if (cell_ == 1) {
      const size_t budgetRows = std::max<size_t>(8, settings_.latticeBytes / 8 / rowBytes);
      band = int(std::clamp<size_t>(std::min(budgetRows, kMaxBandBytes / rowBytes), 1, 64));
    }
    int pixelRows = settings_.y1 - settings_.y0, nextPixelRow = 0;
    for (int cy0 = 0; cy0 < cellsY_; cy0 += band) {
      int cy1 = std::min(cellsY_, cy0 + band);
      if (cell_ == 1) {
        // A block holds one row here (blocks hold no more rows than a cell), cleared by the
        // task that samples it: the first band's fresh pages are then faulted in on every
        // thread, not on this one while the others wait.
        const int firstNew = lattice_.endBlock();
        lattice_.holdThrough(lattice_.blockOf(cy1));
        for (int b = std::max(firstNew, lattice_.blockOf(cy1)); b < lattice_.endBlock(); ++b) lattice_.clearBlock(b);
        // Uniform sampling refines nothing, so rows share nothing: a row a task balances best (measured).
        tbb::parallel_for(cy0, cy1, [&](int cy) {
          if (lattice_.blockOf(cy) >= firstNew) lattice_.clearBlock(lattice_.blockOf(cy));
          uint64_t taken = 0;
          sampleUniformRows(cy, cy + 1, taken);
          samples_ += taken;
          source_.batchDone();
        });
      } else {
        lattice_.extendTo(cy1 * cell_);
        sampleBand(cy0, cy1);
      }
      // Points on the band's lower edge may still be refined by the next band.
      int finalRow = cy1 == cellsY_ ? cy1 * cell_ : cy1 * cell_ - 1;
      int readyRows = nextPixelRow;
      while (readyRows < pixelRows && lastRowFor(readyRows) <= finalRow) ++readyRows;
      if (fromCorners_) fillWhereReadInParallel(nextPixelRow, readyRows);
      // A narrow filter's rows are independent: a row a task, or a band of fewer pixel rows than
      // a chunk is filtered by one thread while the others wait (1.278 s to 1.212 s above).
      const int grain = wideFilter() ? kFilterChunk : 1;
      tbb::parallel_for(tbb::blocked_range<int>(nextPixelRow, readyRows, grain), [&](const tbb::blocked_range<int>& r) {
        const size_t first = size_t(settings_.y0 + r.begin()) * imageWidth + settings_.x0;
        const uint8_t* corners = fromCorners_ ? &readsCorners_[size_t(r.begin() - nextPixelRow) * windowWidth()] : nullptr;
        filterRows(r.begin(), r.end(), pixels + 4 * first, depth ? depth + first : nullptr, size_t(imageWidth), corners);
        for (int p = r.begin(); progress && p < r.end(); ++p) progress->advance();
      }, tbb::simple_partitioner());
      nextPixelRow = readyRows;
      // Keep what the next pixel rows read, and the band's lower edge, which the next band shares.
      // Whether a pixel can be filtered from its corners depends on the cell row above it too.
      if (nextPixelRow < pixelRows)
        lattice_.dropBelow(std::min(firstRowFor(nextPixelRow) - (fromCorners_ ? cell_ : 0), cy1 * cell_));
    }
    return samples_;
  }

  // Rows [cy0, cy1) of `min` cells. Rows side by side share the lattice row between them, and
  // a row's refinement traces points on it, so a row is not sampled while a neighbour is: the
  // rows cy0, cy0 + 2, ... are sampled first, and each row between them as soon as both its
  // neighbours in the band are done (a band's last row, when it is one of those, waits for the
  // row above only: the next band starts after this one ends). Of two neighbours the same one
  // runs first whatever the threads, rows two apart share no point, and a traced point's value
  // depends on the point alone, so the image and the samples are the same on any number of
  // threads. A barrier between the two kinds of row instead left a thread idle behind one row
  // that refines a long edge (`samples 0 3` at 1920 x 1440: one row of 54,000 samples among
  // rows of 500; the pass over the rows between kept two threads 82% busy).
  void sampleBand(int cy0, int cy1) {
    // Even rows still to finish beside each odd row.
    std::vector<std::atomic<uint8_t>> waitingFor(size_t(cy1 - cy0));
    for (int cy = cy0 + 1; cy < cy1; cy += 2) waitingFor[size_t(cy - cy0)] = uint8_t(1 + (cy + 1 < cy1));
    std::vector<int> evenRows;
    for (int cy = cy0; cy < cy1; cy += 2) evenRows.push_back(cy);
    tbb::parallel_for_each(evenRows.begin(), evenRows.end(), [&](int cy, tbb::feeder<int>& feeder) {
      uint64_t taken = 0;
      sampleRow(cy, taken);
      samples_ += taken;
      source_.batchDone();
      if ((cy - cy0) % 2 != 0) return;
      for (int odd : {cy - 1, cy + 1})
        if (odd > cy0 && odd < cy1 && waitingFor[size_t(odd - cy0)].fetch_sub(1) == 1) feeder.add(odd);
    });
  }

  // Pixel rows [first, last) that are filled and filtered together, the cell rows [cyLo, cyHi)
  // they wait for, and their first lattice row still read.
  struct FilterUnit {
    int first, last, cyLo, cyHi, firstRowRead;
  };

  // The whole window as one stream of tasks rather than band by band: a row of cells starts as
  // soon as the rows it shares lattice rows with allow, and pixel rows are filled and filtered
  // as soon as the cell rows they read are done, while the rows below are sampled. Each band
  // instead ended in a wait for its slowest row and then for its filtering: two threads were
  // 90% busy over the sampling of `samples 0 3` at 1920 x 1440 (56 bands), and one thread
  // filled and filtered while the other waited.
  //
  // The rows of cells of even index start in order, each as soon as the lattice has room for
  // its rows (and for those of a last row of odd index below it); each row of odd index as
  // soon as both its neighbours are done: never beside a row at work. What a row traces and
  // splits does not depend on which neighbour ran first (refineRow), so the image is the same
  // on any number of threads, and the same as band by band. Pixel rows are filtered in units (a
  // row, the rows of one cell when cells are taller than a pixel, or kFilterChunk for a wide
  // filter), each once the cell rows it reads are done. Filling a
  // unit from its cells' corners writes their lower edge too, which the cell row below traces
  // and a next unit fills: it also waits for that row, and for the unit above to be filled.
  // Lattice blocks are given back as the units above them are filtered.
  //
  // Returns false, having done nothing, where the blocks that one unit needs at once would
  // take more than kMaxBandBytes (cells of a thousand lattice rows, `samples -6 4`): run()
  // then works band by band, which needs two rows of cells only.
  bool stream(float* pixels, float* depth, int imageWidth, ProgressBar* progress) {
    const int unitRows = wideFilter() ? kFilterChunk : phases();
    const int pixelRows = settings_.y1 - settings_.y0;
    const int units = (pixelRows + unitRows - 1) / unitRows;
    std::vector<FilterUnit> plan(static_cast<size_t>(units));
    // The last lattice row the even row cy holds: its lower edge, or the window's lower edge
    // when the row below it is the last.
    auto holdsThrough = [&](int cy) { return std::min(cellsY_, cy + 1 + (cy + 2 == cellsY_)) * cell_; };
    int needBlocks = 1;
    for (int u = 0; u < units; ++u) {
      FilterUnit& unit = plan[size_t(u)];
      unit.first = u * unitRows;
      unit.last = std::min(pixelRows, unit.first + unitRows);
      cellRowsFor(unit.first, unit.last, unit.cyLo, unit.cyHi);
      if (fromCorners_ && unit.cyHi < cellsY_) ++unit.cyHi;
      unit.firstRowRead = std::min(std::max(0, firstRowFor(unit.first) - (fromCorners_ ? cell_ : 0)), unit.cyLo * cell_);
      // With the units above done, this one needs the blocks from its first row read through
      // those of the last even row its cell rows wait for.
      int lastEven = unit.cyHi - 1;
      if (lastEven % 2 != 0) lastEven = lastEven + 1 < cellsY_ ? lastEven + 1 : lastEven - 1;
      needBlocks = std::max(needBlocks, lattice_.blockOf(holdsThrough(std::max(0, lastEven))) -
                                            lattice_.blockOf(unit.firstRowRead) + 1);
    }
    if (size_t(needBlocks) * lattice_.blockBytes() > kMaxBandBytes) return false;
    // Room for 16 rows of cells a thread beyond the most any unit needs, within the budget:
    // rows of cells differ in cost a hundredfold, and one slow row holds back the filtering
    // and so the rows after it. More only touches more fresh pages, whose zeroing costs more
    // than a reused page's (`samples 0 3` contrast 0.15 at 1920 x 1440, 2.6 MB a row of cells:
    // 0.91 s with room for 4 a thread, 0.87 s for 16 (the 64 MB), 1.05 s with 256 MB).
    const int blocksPerCellRow = std::max(1, cell_ / lattice_.blockRows());
    const int ahead = needBlocks + 16 * blocksPerCellRow * tbb::this_task_arena::max_concurrency();
    const int capacity = std::max(needBlocks, int(std::min<size_t>(ahead, settings_.latticeBytes / lattice_.blockBytes())));
    lattice_.reserveBlocks(capacity + 1);

    // What is left to wait for, changed under `lock`.
    std::mutex lock;
    std::vector<uint8_t> rowDone(size_t(cellsY_), 0), unitDone(size_t(units), 0);
    std::vector<int> neighboursLeft(size_t(cellsY_), 0), rowsLeft(size_t(units), 0);
    std::vector<int> unitsFrom(size_t(cellsY_), units), unitsTo(size_t(cellsY_), 0);  // units waiting for a row
    std::vector<int> clearFrom(size_t(cellsY_), 0), clearTo(size_t(cellsY_), 0);     // blocks an even row clears
    for (int cy = 1; cy < cellsY_; cy += 2) neighboursLeft[size_t(cy)] = 1 + (cy + 1 < cellsY_);
    for (int u = 0; u < units; ++u) {
      const FilterUnit& unit = plan[size_t(u)];
      rowsLeft[size_t(u)] = unit.cyHi - unit.cyLo + (fromCorners_ && u > 0);
      for (int cy = unit.cyLo; cy < unit.cyHi; ++cy)
        unitsFrom[size_t(cy)] = std::min(unitsFrom[size_t(cy)], u), unitsTo[size_t(cy)] = u + 1;
    }
    int nextEven = 0, firstOpenRow = 0, firstOpenUnit = 0;
    // Tasks: a row of cells cy as cy, a unit u as -(u + 1).
    auto admit = [&](std::vector<int>& ready) {
      for (; nextEven < cellsY_; nextEven += 2) {
        const int last = lattice_.blockOf(holdsThrough(nextEven));
        if (last - lattice_.firstBlock() + 1 > capacity) break;
        clearFrom[size_t(nextEven)] = lattice_.endBlock();
        lattice_.holdThrough(last);
        clearTo[size_t(nextEven)] = lattice_.endBlock();
        ready.push_back(nextEven);
      }
    };
    std::vector<int> first;
    admit(first);
    for (int u = 0; u < units; ++u)
      if (rowsLeft[size_t(u)] == 0) first.push_back(-(u + 1));

    tbb::parallel_for_each(first.begin(), first.end(), [&](int task, tbb::feeder<int>& feeder) {
      // Not thread_local: were the source to wait on TBB work of its own (batchDone may), this
      // thread could run another of these tasks meanwhile, which would feed this one's tasks too.
      std::vector<int> ready;
      if (task >= 0) {
        const int cy = task;
        for (int b = clearFrom[size_t(cy)]; b < clearTo[size_t(cy)]; ++b) lattice_.clearBlock(b);
        uint64_t taken = 0;
        sampleRow(cy, taken);
        samples_ += taken;
        source_.batchDone();
        std::lock_guard<std::mutex> hold(lock);
        rowDone[size_t(cy)] = 1;
        while (firstOpenRow < cellsY_ && rowDone[size_t(firstOpenRow)]) ++firstOpenRow;
        for (int odd : {cy - 1, cy + 1})
          if (cy % 2 == 0 && odd >= 0 && odd < cellsY_ && --neighboursLeft[size_t(odd)] == 0) ready.push_back(odd);
        for (int u = unitsFrom[size_t(cy)]; u < unitsTo[size_t(cy)]; ++u)
          if (--rowsLeft[size_t(u)] == 0) ready.push_back(-(u + 1));
      } else {
        const int u = -task - 1;
        const FilterUnit& unit = plan[size_t(u)];
        thread_local PerThreadVector<uint8_t> corners;
        if (fromCorners_) {
          corners.resize(size_t(unit.last - unit.first) * windowWidth());
          fillWhereRead(unit.first, unit.last, corners.data());
          std::lock_guard<std::mutex> hold(lock);
          if (u + 1 < units && --rowsLeft[size_t(u + 1)] == 0) ready.push_back(-(u + 2));
        }
        for (int t : ready) feeder.add(t);
        ready.clear();
        const size_t at = size_t(settings_.y0 + unit.first) * imageWidth + settings_.x0;
        filterRows(unit.first, unit.last, pixels + 4 * at, depth ? depth + at : nullptr, size_t(imageWidth),
                   fromCorners_ ? corners.data() : nullptr);
        for (int p = unit.first; progress && p < unit.last; ++p) progress->advance();
        std::lock_guard<std::mutex> hold(lock);
        unitDone[size_t(u)] = 1;
        while (firstOpenUnit < units && unitDone[size_t(firstOpenUnit)]) ++firstOpenUnit;
        if (firstOpenUnit < units) {
          lattice_.dropBelow(std::min(plan[size_t(firstOpenUnit)].firstRowRead, firstOpenRow * cell_));
          admit(ready);
        }
      }
      for (int t : ready) feeder.add(t);
    });
    return true;
  }

  // Pixel rows [first, last) of the window, on this thread alone: the cell rows they depend on, sampled.
  uint64_t runRows(int first, int last, float* rgba, float* depth) {
    int cyLo, cyHi;
    cellRowsFor(first, last, cyLo, cyHi);
    if (cyLo >= cyHi) return 0;
    lattice_.startAt(cyLo * cell_);
    lattice_.extendTo(cyHi * cell_);
    fromCorners_ = canFilterFromCorners(depth);
    uint64_t taken = 0;
    for (int cy = cyLo; cy < cyHi; ++cy) {
      if (cell_ == 1)
        sampleUniformRows(cy, cy + 1, taken);
      else
        sampleRow(cy, taken);
      source_.batchDone();
    }
    if (fromCorners_) readsCorners_.resize(size_t(last - first) * windowWidth()), fillWhereRead(first, last, readsCorners_.data());
    filterRows(first, last, rgba, depth, windowWidth(), fromCorners_ ? readsCorners_.data() : nullptr);
    return taken;
  }

 private:
  // Traces the points of `batch` (`pairs` lattice i j pairs) not traced yet, together, in
  // chunks of kTraceChunk: the source's per-ray buffers (Embree's rays and hits, 80 bytes a
  // point) then stay small whatever the window's width (a lattice row of a 1,048,576-pixel-wide
  // image at level 4 took 14 GB without it).
  static constexpr size_t kTraceChunk = 65536;
  void trace(const int* batch, size_t pairs, uint64_t& taken) {
    for (size_t first = 0; first < pairs; first += kTraceChunk)
      traceChunk(batch + 2 * first, std::min(kTraceChunk, pairs - first), taken);
  }

  void traceChunk(const int* batch, size_t pairs, uint64_t& taken) {
    thread_local PerThreadVector<float> xy, values;
    thread_local PerThreadVector<uint8_t> answered;
    thread_local PerThreadVector<int> todo;
    todo.clear();
    xy.clear();
    float jitterScale = settings_.jitter * tracedStep_ * spacing_;
    for (size_t k = 0; k < pairs; ++k) {
      int i = batch[2 * k], j = batch[2 * k + 1];
      uint8_t& state = lattice_.state(i, j);
      if (state == kTraced) continue;
      state = kTraced;  // also keeps a point listed twice from being traced twice
      float x = settings_.x0 + (i + 0.5f) * spacing_, y = settings_.y0 + (j + 0.5f) * spacing_;
      if (jitterScale > 0) {
        // Keyed by the point's place in the whole image's lattice, not the window's, so that a
        // window renders the samples the whole image would.
        const int gi = i + settings_.x0 * side_, gj = j + settings_.y0 * side_;
        x += (sampleRandom(gi, gj, 0, 0) - 0.5f) * jitterScale;
        y += (sampleRandom(gi, gj, 0, 1) - 0.5f) * jitterScale;
      }
      append(todo, i, j);
      append(xy, x, y);
    }
    int count = int(todo.size() / 2);
    if (count == 0) return;
    // Not cleared: the source answers every position, and only answered values are read.
    // Grown, never shrunk, so that they are zeroed once, not at every larger batch.
    if (answered.size() < size_t(count)) values.resize(size_t(count) * kSampleValues), answered.resize(size_t(count));
    // Isolated: a shader that runs TBB loops of its own may otherwise, while its thread waits
    // for them, be handed another row of this render, which would reuse this thread's scratch
    // buffers while this row still holds them (ImageSampler.ASourceRunningTbbLoopsOfItsOwn...).
    tbb::this_task_arena::isolate([&] { source_.sampleMany(count, xy.data(), values.data(), answered.data()); });
    for (int k = 0; k < count; ++k) {
      float* c = lattice_.color(todo[2 * k], todo[2 * k + 1]);
      if (answered[k])
        std::copy_n(&values[size_t(k) * kSampleValues], kPointValues, c);
      else
        std::fill_n(c, kPointValues, 0.0f);
    }
    taken += uint64_t(count);
  }

  // Rows [cy0, cy1) of cells of one lattice step, which cannot be split (`samples n n`):
  // their far corners belong to the next cells, and the window's last points are the near
  // corners of the last cells, so each cell traces one point. All of them together.
  void sampleUniformRows(int cy0, int cy1, uint64_t& taken) {
    thread_local PerThreadVector<int> batch;
    batch.clear();
    for (int j = cy0; j < std::min(cy1, windowY_); ++j)
      for (int i = 0; i < windowX_; ++i) append(batch, i, j);
    if (!batch.empty()) trace(batch.data(), batch.size() / 2, taken);
  }

  // One row of `min` cells (of more than one lattice step): their corners traced together,
  // then each cell refined.
  void sampleRow(int cy, uint64_t& taken) {
    thread_local PerThreadVector<int> batch;
    batch.clear();
    int j0 = cy * cell_;
    for (int cx = 0; cx <= cellsX_; ++cx) append(batch, cx * cell_, j0, cx * cell_, j0 + cell_);
    trace(batch.data(), batch.size() / 2, taken);
    refineRow(j0, taken);
  }

  // The contrast that splits a cell of side s (lattice steps).
  const float* contrastOf(int s) const {
    return levelContrast_[size_t(__builtin_ctz(unsigned(cell_)) - __builtin_ctz(unsigned(s)))].data();
  }

  bool differs(int i0, int j0, int s) {
    const float* c[4] = {lattice_.color(i0, j0), lattice_.color(i0 + s, j0), lattice_.color(i0, j0 + s),
                         lattice_.color(i0 + s, j0 + s)};
    // All four channels, with no early exit: refineRow took 8% less time than with a branch
    // for each channel, in the profile that key() names.
    float lo[4], hi[4];
    for (int k = 0; k < 4; ++k) lo[k] = hi[k] = c[0][k];
    for (int corner = 1; corner < 4; ++corner)
      for (int k = 0; k < 4; ++k) lo[k] = std::min(lo[k], c[corner][k]), hi[k] = std::max(hi[k], c[corner][k]);
    const float* contrast = contrastOf(s);
    bool any = false;
    for (int k = 0; k < 4; ++k) any |= hi[k] - lo[k] > contrast[k];
    return any;
  }

  // The row's cells, whose corners are traced: split where they differ, else interpolated.
  // Level by level across the row, so that each level's new points are traced together (a
  // sandbox worker gets them in one job; Embree traces them as packets). A cell whose corners
  // agree is split too when a point its split neighbour traced on their shared edge differs
  // from them: a feature that crosses the cell between its corners is then followed from a
  // neighbour that caught it. The result does not depend on the order: a cell splits when its
  // corners or its neighbours' points say so, whichever splits first, and fill() lets finer
  // cells win. Only the row's own points count, never those on its upper and lower edges,
  // which the next row may or may not have traced yet.
  void refineRow(int j0, uint64_t& taken) {
    // The level's cells by key(), in order, and whether each is split.
    thread_local PerThreadVector<int64_t> cells, finer;
    thread_local PerThreadVector<uint8_t> split;
    thread_local PerThreadVector<int> batch;
    thread_local PerThreadVector<size_t> fresh, next;  // cells split in the last round
    // A level's cells by their place among the row of `min` cells' cells of that size, row by
    // row: where each is in `cells`. Never cleared: an entry counts only where it names the cell
    // looked for, so old entries are harmless. Binary searches of `cells` for the cells above and
    // below a split one took a fifth of refineRow's time (`samples 0 3` at 1920 x 1440).
    thread_local PerThreadVector<uint32_t> cellAt;
    cells.clear();
    for (int cx = 0; cx < cellsX_; ++cx) cells.push_back(key(cx * cell_, j0));
    for (int s = cell_; !cells.empty(); s /= 2) {
      if (s <= tracedStep_) {
        for (int64_t c : cells) fill(keyI(c), keyJ(c), s);
        break;
      }
      batch.clear();
      fresh.clear();
      split.assign(cells.size(), 0);
      size_t splits = 0;
      for (size_t k = 0; k < cells.size(); ++k) {
        const int i0 = keyI(cells[k]), c0 = keyJ(cells[k]);
        if (differs(i0, c0, s)) split[k] = 1, ++splits, splitPoints(i0, c0, s, batch), fresh.push_back(k);
      }
      // Cells above and below are looked up in cellAt where the level's grid takes no more than
      // a 16th of the lattice's budget (4 MB a thread; cells of a thousand lattice rows, `samples
      // -6 4`, would take more), else searched for.
      const int levelShift = log2Of(s), levelRows = cell_ >> levelShift, levelColumns = (cellsX_ * cell_) >> levelShift;
      const size_t gridCells = size_t(levelRows) * size_t(levelColumns);
      const bool indexed = levelRows > 1 && !batch.empty() && gridCells * sizeof(uint32_t) <= settings_.latticeBytes / 16;
      auto placeOf = [&](int64_t cell) {
        return size_t((keyJ(cell) - j0) >> levelShift) * size_t(levelColumns) + size_t(keyI(cell) >> levelShift);
      };
      if (indexed) {
        if (cellAt.size() < gridCells) cellAt.resize(gridCells);
        for (size_t k = 0; k < cells.size(); ++k) cellAt[placeOf(cells[k])] = uint32_t(k);
      }
      auto find = [&](int64_t there, size_t& at) {
        if (indexed) {
          at = cellAt[placeOf(there)];
          return at < cells.size() && cells[at] == there;
        }
        auto found = std::lower_bound(cells.begin(), cells.end(), there);
        at = size_t(found - cells.begin());
        return found != cells.end() && *found == there;
      };
      while (!batch.empty()) {
        trace(batch.data(), batch.size() / 2, taken);
        batch.clear();
        next.clear();
        for (size_t k : fresh) {
          size_t around[4], count = 0;
          // Beside it in the same lattice row, it is the cell before or after in `cells`;
          // above and below (only inside the row of `min` cells), it is looked for.
          if (k > 0 && cells[k - 1] == cells[k] - s) around[count++] = k - 1;
          if (k + 1 < cells.size() && cells[k + 1] == cells[k] + s) around[count++] = k + 1;
          const int row = keyJ(cells[k]);
          for (int dj : {-s, s}) {
            if (row + dj < j0 || row + dj >= j0 + cell_) continue;
            size_t at;
            if (find(cells[k] + key(0, dj), at)) around[count++] = at;
          }
          for (size_t a = 0; a < count; ++a) {
            const size_t m = around[a];
            const int i = keyI(cells[m]), j = keyJ(cells[m]);
            if (split[m] || !edgeDiffers(i, j, s, j0)) continue;
            split[m] = 1, ++splits, splitPoints(i, j, s, batch), next.push_back(m);
          }
        }
        fresh.swap(next);
      }
      // Where nothing was split and nothing is to be filled (the `min` cells of a pixel
      // filtered from its corners), the row is done: most rows of most images.
      finer.clear();
      const bool fillUnsplit = !(fromCorners_ && s == cell_);
      if (splits == 0 && !fillUnsplit) break;
      // The split cells' quarters, in order: the cells of one lattice row of this level share
      // their upper quarters' row, then their lower quarters'.
      const int h = s / 2;
      const uint8_t* isSplit = split.data();  // read once, not through the thread_local at every cell
      for (size_t first = 0; first < cells.size();) {
        const int row = keyJ(cells[first]);
        size_t last = first;
        while (last < cells.size() && keyJ(cells[last]) == row) ++last;
        for (int q = 0; q < 2 && splits > 0; ++q)
          for (size_t k = first; k < last; ++k)
            if (isSplit[k]) finer.push_back(cells[k] + key(0, q * h)), finer.push_back(cells[k] + key(h, q * h));
        for (size_t k = first; k < last && fillUnsplit; ++k)
          if (!isSplit[k]) fill(keyI(cells[k]), row, s);
        first = last;
      }
      cells.swap(finer);
    }
  }

  // A cell by its corner (i, j): j in the high half, so that keys sort by row, then column, and
  // neither comes back through a division (up to four a cell per level: a fifth of refineRow's
  // time where nothing is split, `samples 1 2` at 1920 x 1440 in a profile). A key plus or
  // minus a step within the row stays in its row for every cell that exists there.
  static int64_t key(int i, int j) { return int64_t(j) * (int64_t(1) << 32) + i; }
  static int keyI(int64_t key) { return int(uint32_t(uint64_t(key))); }
  static int keyJ(int64_t key) { return int(key >> 32); }

  // The five new points of the cell of side s at lattice point (i0, j0), into `batch`.
  void splitPoints(int i0, int j0, int s, PerThreadVector<int>& batch) {
    const int h = s / 2;
    append(batch, i0 + h, j0, i0, j0 + h, i0 + h, j0 + h, i0 + s, j0 + h, i0 + h, j0 + s);
  }

  // Whether a traced midpoint of the cell's edges differs from its corners by more than
  // `contrast`, counting only the midpoints inside the cell row that starts at lattice row j0.
  bool edgeDiffers(int i0, int c0, int s, int j0) {
    const int h = s / 2;
    const float* c[4] = {lattice_.color(i0, c0), lattice_.color(i0 + s, c0), lattice_.color(i0, c0 + s),
                         lattice_.color(i0 + s, c0 + s)};
    const int mids[4][2] = {{i0, c0 + h}, {i0 + s, c0 + h}, {i0 + h, c0}, {i0 + h, c0 + s}};
    const bool inRow[4] = {true, true, c0 != j0, c0 + s != j0 + cell_};
    const float* contrast = contrastOf(s);
    for (int m = 0; m < 4; ++m) {
      if (!inRow[m] || lattice_.state(mids[m][0], mids[m][1]) != kTraced) continue;
      const float* v = lattice_.color(mids[m][0], mids[m][1]);
      for (int k = 0; k < 4; ++k) {
        float lo = std::min({c[0][k], c[1][k], c[2][k], c[3][k], v[k]});
        float hi = std::max({c[0][k], c[1][k], c[2][k], c[3][k], v[k]});
        if (hi - lo > contrast[k]) return true;
      }
    }
    return false;
  }

  // Filtering a pixel from the traced corners of its `min` cells, which refineRow then leaves
  // unfilled: where the cells that hold a pixel's points, and the cells beside its left and
  // upper edges where those are cell edges, are all unsplit, every lattice point it reads is
  // the bilinear interpolation of those corners, so the filter's taps fold into one weight
  // per corner. That skips filling and reading 64 points a pixel at level 3 where nothing was
  // refined (bench/scenes/aa.mi at 1536 x 1152, medians of 5 alternating: `samples 1 3`
  // contrast 0.2 1.491 s to 1.244 s, nothing split 0.860 s to 0.619 s; `-1 3` contrast 0.2
  // 0.981 s to 0.825 s; the same samples, pixels within a float's rounding). It needs taps
  // inside the pixel (a narrow filter such as the box), no depth (the nearest of the pixel's
  // points, interpolated ones included), and more than one point a pixel: with one (`max` <=
  // 0), filling it is cheaper than finding the corners (`samples -2 0`: 0.056 s to 0.066 s).
  bool canFilterFromCorners(const float* depth) const {
    const bool narrow = firstTapX_ >= 0 && firstTapX_ + int(tapsX_.size()) <= side_ && firstTapY_ >= 0 &&
                        firstTapY_ + int(tapsY_.size()) <= side_;
    return !depth && cell_ > 1 && side_ > 1 && narrow && !cornerWeightsX_.empty() && !cornerWeightsY_.empty();
  }

  // Pixels along one axis whose points lie alike among the cells: one, or a cell's width of
  // pixels when cells are wider than a pixel (`min` < 0).
  int phases() const { return std::max(1, cell_ / side_); }
  // The first cell corner at or before a pixel's first point, along one axis (cells are a
  // power of two of lattice steps).
  int firstCorner(int pixel) const { return (pixel * side_) & -cell_; }

  // For each phase, the taps' weights folded onto the cell corners from firstCorner on,
  // divided by `sum`, the taps' sum.
  void cornerWeights(const std::vector<float>& taps, int firstTap, double sum, std::vector<std::vector<double>>& weights) const {
    weights.assign(size_t(phases()), {});
    for (int phase = 0; phase < phases(); ++phase) {
      const int offset = phase * side_ % cell_;  // from the pixel's first corner to its first point
      std::vector<double>& w = weights[size_t(phase)];
      w.assign(size_t((offset + side_ + cell_ - 1) / cell_ + 1), 0.0);
      for (size_t t = 0; t < taps.size(); ++t) {
        const int i = offset + firstTap + int(t);
        for (size_t k = 0; k < w.size(); ++k)
          w[k] += double(taps[t]) * std::max(0.0, 1.0 - std::fabs(double(i - int(k) * cell_)) / cell_) / sum;
      }
    }
  }

  // A cell is split exactly when its centre is traced: no other cell's split traces that point.
  bool isSplit(int i0, int j0) { return lattice_.state(i0 + cell_ / 2, j0 + cell_ / 2) == kTraced; }

  // Whether a cell beside pixel (px, p)'s left or upper edge, where the edge is cells' edge, is
  // split. A pixel whose own cells and these are unsplit reads only its cells' corners.
  bool splitBeyondEdges(int px, int p) {
    const int i0 = px * side_, j0 = p * side_, ci = firstCorner(px), cj = firstCorner(p);
    if (p > 0 && j0 == cj)
      for (int i = ci; i < i0 + side_; i += cell_)
        if (isSplit(i, cj - cell_)) return true;
    if (px > 0 && i0 == ci)
      for (int j = cj; j < j0 + side_; j += cell_)
        if (isSplit(ci - cell_, j)) return true;
    return false;
  }
  // Whether the cells that hold pixel (px, p)'s points are unsplit.
  bool ownCellsUnsplit(int px, int p) {
    for (int j = firstCorner(p); j < (p + 1) * side_; j += cell_)
      for (int i = firstCorner(px); i < (px + 1) * side_; i += cell_)
        if (isSplit(i, j)) return false;
    return true;
  }

  // What filterRow reads for a pixel, as fillWhereRead marks it: its points; its cells'
  // corners; or those and the points on its edges that split neighbours traced or filled.
  enum : uint8_t { kReadsPoints = 0, kReadsCorners = 1, kReadsCornersAndEdges = 2 };

  // The `min` cells refineRow left unfilled that hold the points of pixels in rows [first,
  // last) that read them: pixels with a split cell of their own. A cell shared by several
  // such pixels is filled once: fill() skips what it wrote before. What each pixel reads goes
  // to `readsCorners` for filterRow, a byte a pixel of the rows. A pixel whose own cells are
  // unsplit reads their corners, and the points on its edges a split neighbour traced or
  // filled, never its cells' filled points (`samples 0 3` contrast 0.15 at 1920 x 1440: 0.813 s to
  // 0.797 s, medians of 7 alternating; pixels within a float's rounding).
  void fillWhereRead(int first, int last, uint8_t* readsCorners) {
    const int width = windowWidth();
    for (int p = first; p < last; ++p)
      for (int px = 0; px < width; ++px) {
        const uint8_t reads = !ownCellsUnsplit(px, p) ? kReadsPoints
                              : splitBeyondEdges(px, p) ? kReadsCornersAndEdges
                                                        : kReadsCorners;
        readsCorners[size_t(p - first) * width + px] = reads;
        if (reads != kReadsPoints) continue;
        for (int j = firstCorner(p); j < (p + 1) * side_; j += cell_)
          for (int i = firstCorner(px); i < (px + 1) * side_; i += cell_)
            if (!isSplit(i, j)) fill(i, j, cell_);
      }
  }

  // fillWhereRead on the TBB threads, for pixel rows [first, last). Rows of cells side by side
  // share the lattice row between them, so rows of cells of even index are filled together,
  // then those of odd index (a cell row is the pixel rows it holds, or one pixel row that holds
  // several cell rows).
  void fillWhereReadInParallel(int first, int last) {
    if (first >= last) return;
    readsCorners_.resize(size_t(last - first) * windowWidth());
    const int rowsPerGroup = phases();
    const int g0 = first / rowsPerGroup, g1 = (last - 1) / rowsPerGroup + 1;
    for (int parity = 0; parity < 2; ++parity)
      tbb::parallel_for(0, (g1 - g0 - parity + 1) / 2, [&](int r) {
        const int g = g0 + parity + 2 * r;
        const int from = std::max(first, g * rowsPerGroup);
        fillWhereRead(from, std::min(last, (g + 1) * rowsPerGroup), &readsCorners_[size_t(from - first) * windowWidth()]);
      });
  }

  // Points inside an unsplit cell are interpolated from its corners; a point on an edge
  // shared with a finer cell keeps the finer cell's value.
  void fill(int i0, int j0, int s) {
    if (s == 1) return;
    const uint8_t mark = static_cast<uint8_t>(kInterpolated + log2Of(s));
    float c00[kSampleValues] = {}, c10[kSampleValues] = {}, c01[kSampleValues] = {}, c11[kSampleValues] = {};
    std::copy_n(lattice_.color(i0, j0), kPointValues, c00);
    std::copy_n(lattice_.color(i0 + s, j0), kPointValues, c10);
    std::copy_n(lattice_.color(i0, j0 + s), kPointValues, c01);
    std::copy_n(lattice_.color(i0 + s, j0 + s), kPointValues, c11);
    const float step = 1.0f / float(s);  // exact: s is a power of two
    // A depth of 0 is a miss, not a distance: where some corners hit and some miss, a point's
    // depth is the bilinear mean of the hitting corners' alone (the interpolated depth over
    // the interpolated share of hits), never a depth between an object and nothing.
    constexpr int kDepth = kSampleValues - 1;
    const int hits = (c00[kDepth] > 0) + (c10[kDepth] > 0) + (c01[kDepth] > 0) + (c11[kDepth] > 0);
    const bool silhouette = kPointValues > kDepth && hits > 0 && hits < 4;
    // Bilinear, as a lerp along each row between the cell's edges: a quarter of the arithmetic of
    // four weights a point (`samples 1 3` at 1536 x 1152: 1.170 s to 1.131 s, nothing split
    // 0.736 s to 0.684 s, medians of 5 alternating).
    for (int j = j0; j <= j0 + s; ++j) {
      const float u = float(j - j0) * step;
      float left[kSampleValues], slope[kSampleValues];
      for (int k = 0; k < kSampleValues; ++k) {
        left[k] = (1 - u) * c00[k] + u * c01[k];
        slope[k] = (1 - u) * c10[k] + u * c11[k] - left[k];
      }
      float hitLeft = 1, hitSlope = 0;  // the share of hits, lerped like the values
      if (silhouette) {
        hitLeft = (1 - u) * (c00[kDepth] > 0) + u * (c01[kDepth] > 0);
        hitSlope = (1 - u) * (c10[kDepth] > 0) + u * (c11[kDepth] > 0) - hitLeft;
      }
      uint8_t* states = &lattice_.state(i0, j);
      float* c = lattice_.color(i0, j);
      for (int i = 0; i <= s; ++i, c += kPointValues) {
        if (states[i] == kTraced || (states[i] != kEmpty && states[i] <= mark)) continue;
        const float t = float(i) * step;
        for (int k = 0; k < kPointValues; ++k) c[k] = left[k] + t * slope[k];
        if (silhouette) {
          const float hitShare = hitLeft + t * hitSlope;
          c[kDepth] = hitShare > 0 ? c[kDepth] / hitShare : 0.0f;
        }
        states[i] = mark;
      }
    }
  }

  // Whether the filter reaches past a pixel's own points: filterRows then sums in two passes.
  bool wideFilter() const { return int(tapsY_.size()) > side_ || int(tapsX_.size()) > side_; }

  // Pixel rows [first, last) into `rgba` (4 floats a pixel of the window's rows, rows
  // `stride` pixels apart) and `depth` (1), if not null; `readsCorners` (fillWhereRead's, for
  // these rows) when pixels are filtered from their corners. A filter wider than a pixel is
  // applied in two passes, along the lattice rows and then down the columns: its taps cost
  // their width plus their height a pixel instead of the product (mitchell 4 x 4 at level 2:
  // 80 instead of 256). Each lattice row's pass depends on that row alone, so the image does
  // not depend on how the rows are cut into chunks or bands.
  void filterRows(int first, int last, float* rgba, float* depth, size_t stride, const uint8_t* readsCorners) {
    const bool wide = wideFilter();
    for (int p = first; p < last; p += wide ? kFilterChunk : last - first) {
      const int end = wide ? std::min(last, p + kFilterChunk) : last;
      float* out = rgba + 4 * stride * (p - first);
      float* z = depth ? depth + stride * (p - first) : nullptr;
      if (wide)
        filterInTwoPasses(p, end, out, z, stride);
      else
        for (int q = p; q < end; ++q)
          filterRow(q, out + 4 * stride * (q - p), z ? z + stride * (q - p) : nullptr,
                    readsCorners ? readsCorners + size_t(q - first) * windowWidth() : nullptr);
    }
  }

  // filterRows for a filter wider than a pixel, at most kFilterChunk rows: their sums along
  // the lattice rows are held at once.
  void filterInTwoPasses(int first, int last, float* rgba, float* depth, size_t stride) {
    const int width = settings_.x1 - settings_.x0, taps = int(tapsX_.size());
    const int jLo = std::max(0, first * side_ + firstTapY_);
    const int jHi = std::min(windowY_, (last - 1) * side_ + firstTapY_ + int(tapsY_.size()));
    // Along the rows: per lattice row and pixel column, the taps' weighted sums of r g b a.
    thread_local PerThreadVector<double> across, columnWeight;
    if (across.size() < size_t(std::max(0, jHi - jLo)) * width * 4) across.resize(size_t(jHi - jLo) * width * 4);
    if (columnWeight.size() < size_t(width)) columnWeight.resize(size_t(width));
    for (int px = 0; px < width; ++px) {
      const int i0 = px * side_ + firstTapX_;
      const int txLo = std::max(0, -i0), txHi = std::min(taps, windowX_ - i0);
      double w = 0;
      for (int tx = txLo; tx < txHi; ++tx) w += tapsX_[size_t(tx)];
      columnWeight[size_t(px)] = w;
      for (int j = jLo; j < jHi; ++j) {
        double sum[4] = {0, 0, 0, 0};
        const float* row = lattice_.color(i0 + txLo, j);
        for (int tx = txLo; tx < txHi; ++tx, row += kPointValues) {
          const double wx = tapsX_[size_t(tx)];
          for (int k = 0; k < 4; ++k) sum[k] += wx * row[k];
        }
        std::copy_n(sum, 4, &across[(size_t(j - jLo) * width + px) * 4]);
      }
    }
    // Down the columns.
    for (int p = first; p < last; ++p) {
      float* out = rgba + 4 * stride * (p - first);
      for (int px = 0; px < width; ++px) {
        double sum[4] = {0, 0, 0, 0}, rowWeight = 0;
        for (size_t ty = 0; ty < tapsY_.size(); ++ty) {
          const int j = p * side_ + firstTapY_ + int(ty);
          if (j < 0 || j >= windowY_) continue;
          const double wy = tapsY_[ty];
          const double* h = &across[(size_t(j - jLo) * width + px) * 4];
          for (int k = 0; k < 4; ++k) sum[k] += wy * h[k];
          rowWeight += wy;
        }
        const double weights = rowWeight * columnWeight[size_t(px)];
        const float* own = lattice_.color(px * side_ + side_ / 2, p * side_ + side_ / 2);
        for (int k = 0; k < 4; ++k)
          out[4 * px + k] = std::fabs(weights) > 1e-12 ? static_cast<float>(sum[k] / weights) : own[k];
        if (depth) depth[stride * (p - first) + px] = nearestDepth(px, p);
      }
    }
  }

  // Pixel row p into `rgba` (4 floats a pixel of the window's row) and `depth` (1), if not
  // null; from their corners the pixels `readsCorners` (the row's, or null) marks.
  void filterRow(int p, float* rgba, float* depth, const uint8_t* readsCorners) {
    int width = windowWidth();
    const int taps = int(tapsX_.size());
    for (int px = 0; px < width; ++px) {
      if (readsCorners && readsCorners[px] != kReadsPoints) {
        filterFromCorners(px, p, rgba + 4 * size_t(px), readsCorners[px] == kReadsCornersAndEdges);
        continue;
      }
      double sum[4] = {0, 0, 0, 0}, weights = 0;
      // The taps that fall inside the window, found once for the pixel's column.
      const int i0 = px * side_ + firstTapX_;
      const int txLo = std::max(0, -i0), txHi = std::min(taps, windowX_ - i0);
      for (size_t ty = 0; ty < tapsY_.size(); ++ty) {
        int j = p * side_ + firstTapY_ + int(ty);
        if (j < 0 || j >= windowY_ || tapsY_[ty] == 0) continue;
        const float* row = lattice_.color(i0 + txLo, j);
        for (int tx = txLo; tx < txHi; ++tx, row += kPointValues) {
          float w = tapsY_[ty] * tapsX_[size_t(tx)];
          if (w == 0) continue;
          for (int k = 0; k < 4; ++k) sum[k] += double(w) * row[k];
          weights += w;
        }
      }
      float* out = rgba + 4 * size_t(px);
      const float* own = lattice_.color(px * side_ + side_ / 2, p * side_ + side_ / 2);
      for (int k = 0; k < 4; ++k) out[k] = std::fabs(weights) > 1e-12 ? static_cast<float>(sum[k] / weights) : own[k];
      if (depth) depth[px] = nearestDepth(px, p);
    }
  }

  // Pixel (px, p) from its cells' corners, and with `edges` what the points on its edges that
  // split neighbours traced or filled add (addEdgePoints).
  void filterFromCorners(int px, int p, float* rgba, bool edges) {
    const std::vector<double>& wx = cornerWeightsX_[size_t(px & (phases() - 1))];  // phases(): a power of two
    const std::vector<double>& wy = cornerWeightsY_[size_t(p & (phases() - 1))];
    // The usual counts of corners a side with their loops unrolled, the same sums in the same
    // order: 2 for cells of a pixel (`samples 0 3` at 1920 x 1440: 0.827 s to 0.815 s, and 0.830 s
    // to 0.807 s written out by hand, medians of 7 alternating), 3 for cells of half a pixel.
    double sum[4] = {0, 0, 0, 0};
    if (wx.size() == 2 && wy.size() == 2)
      sumCorners<2>(wx.data(), wy.data(), 2, 2, px, p, sum);
    else if (wx.size() == 3 && wy.size() == 3)
      sumCorners<3>(wx.data(), wy.data(), 3, 3, px, p, sum);
    else
      sumCorners<0>(wx.data(), wy.data(), int(wx.size()), int(wy.size()), px, p, sum);
    if (edges) addEdgePoints(px, p, sum);
    for (int q = 0; q < 4; ++q) rgba[q] = static_cast<float>(sum[q]);
  }

  // What the points on the upper and left edges of pixel (px, p), whose own cells are unsplit,
  // add to its corners' sum where a split neighbour beyond the edge traced or filled them more
  // finely: each such point's tap weight times its difference from the bilinear value its own
  // cell gives it. Its own cell's fill would have kept exactly those points, and filled every
  // other point with that bilinear value.
  void addEdgePoints(int px, int p, double sum[4]) {
    const int i0 = px * side_, j0 = p * side_;
    const uint8_t cellMark = static_cast<uint8_t>(kInterpolated + log2Of(cell_));
    // Point (i, j) on the edge of the own cell from corner a to corner b, t of the way.
    auto add = [&](int i, int j, const float* a, const float* b, double t) {
      const uint8_t state = lattice_.state(i, j);
      if (state != kTraced && (state == kEmpty || state >= cellMark)) return;
      const int tx = i - i0 - firstTapX_, ty = j - j0 - firstTapY_;
      if (tx < 0 || tx >= int(tapsX_.size()) || ty < 0 || ty >= int(tapsY_.size())) return;
      const double w = double(tapsX_[size_t(tx)]) * double(tapsY_[size_t(ty)]) * edgeTapNorm_;
      const float* v = lattice_.color(i, j);
      for (int q = 0; q < 4; ++q) sum[q] += w * (double(v[q]) - ((1 - t) * a[q] + t * b[q]));
    };
    if (p > 0 && j0 == firstCorner(p))  // the upper edge is the edge of cells
      for (int ci = firstCorner(px); ci < i0 + side_; ci += cell_) {
        if (!isSplit(ci, j0 - cell_)) continue;
        const float *a = lattice_.color(ci, j0), *b = lattice_.color(ci + cell_, j0);
        for (int i = std::max(ci, i0); i < std::min(ci + cell_, i0 + side_); ++i) add(i, j0, a, b, double(i - ci) / cell_);
      }
    if (px > 0 && i0 == firstCorner(px))  // the left edge is
      for (int cj = firstCorner(p); cj < j0 + side_; cj += cell_) {
        if (!isSplit(i0 - cell_, cj)) continue;
        const float *a = lattice_.color(i0, cj), *b = lattice_.color(i0, cj + cell_);
        // A corner both edges hold adds nothing: it is traced, and its own bilinear value.
        for (int j = std::max(cj, j0); j < std::min(cj + cell_, j0 + side_); ++j) add(i0, j, a, b, double(j - cj) / cell_);
      }
  }
  // The corners' weighed sum for filterFromCorners: `columns` x `rows` corners, or kCorners x
  // kCorners when that is not 0.
  template <int kCorners>
  void sumCorners(const double* wx, const double* wy, int columns, int rows, int px, int p, double sum[4]) {
    if constexpr (kCorners > 0) columns = rows = kCorners;
    for (int l = 0; l < rows; ++l) {
      const float* c = lattice_.color(firstCorner(px), firstCorner(p) + l * cell_);
      for (int k = 0; k < columns; ++k, c += kPointValues * cell_) {
        const double w = wy[l] * wx[k];
        for (int q = 0; q < 4; ++q) sum[q] += w * c[q];
      }
    }
  }

  // The nearest depth among the pixel's own lattice points; 0 when none of them hit anything
  // (or the lattice keeps no depth: no depth image is written then).
  float nearestDepth(int px, int p) {
    float nearest = 0;
    if constexpr (kPointValues <= kSampleValues - 1) return nearest;
    for (int j = p * side_; j < std::min((p + 1) * side_, windowY_); ++j)
      for (int i = px * side_; i < std::min((px + 1) * side_, windowX_); ++i) {
        float z = lattice_.color(i, j)[kSampleValues - 1];
        if (z > 0 && (nearest == 0 || z < nearest)) nearest = z;
      }
    return nearest;
  }

  SampleSource& source_;
  LatticeRows lattice_;
  std::atomic<uint64_t> samples_{0};
  std::vector<std::vector<double>> cornerWeightsX_, cornerWeightsY_;  // see cornerWeights
  double edgeTapNorm_ = 1;  // 1 over the filter's taps' sums' product: addEdgePoints' weights
  std::vector<std::array<float, 4>> levelContrast_;   // the contrast of each level, `min`'s first
  bool fromCorners_ = false;                           // see canFilterFromCorners
  std::vector<uint8_t> readsCorners_;                  // see fillWhereRead, for the rows being filtered
};

}  // namespace

void SampleSource::sampleMany(int count, const float* xy, float* values, uint8_t* answered) {
  for (int k = 0; k < count; ++k) answered[k] = sample(xy[2 * k], xy[2 * k + 1], values + kSampleValues * k) ? 1 : 0;
}

uint64_t sampleImage(const SamplingSettings& settings, SampleSource& source, float* pixels, float* depth,
                     int imageWidth, ProgressBar* progress) {
  if (depth) return AdaptiveSampler<kSampleValues>(settings, source, LatticeRows::Storage::Own).run(pixels, depth, imageWidth, progress);
  return AdaptiveSampler<4>(settings, source, LatticeRows::Storage::Own).run(pixels, depth, imageWidth, progress);
}

uint64_t sampleWindowRows(const SamplingSettings& settings, SampleSource& source, int first, int last, float* rgba,
                          float* depth) {
  // A worker's thread renders band after band: each band's lattice reuses the last one's pages.
  constexpr auto kReused = LatticeRows::Storage::ReusedOnThisThread;
  if (depth) return AdaptiveSampler<kSampleValues>(settings, source, kReused).runRows(first, last, rgba, depth);
  return AdaptiveSampler<4>(settings, source, kReused).runRows(first, last, rgba, depth);
}

int sampleRowsOfBand(const SamplingSettings& settings, int first, int last) {
  int cyLo, cyHi;
  LatticeLayout(settings).cellRowsFor(first, last, cyLo, cyHi);
  return cyHi - cyLo;
}

}  // namespace sandray::render
