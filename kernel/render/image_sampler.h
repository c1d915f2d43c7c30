// mental ray's adaptive sampling: `samples min max` and `contrast r g b a`.
//
// Samples lie on a lattice. Level n has 2^n points per pixel side (negative n: one point
// per 2^-n pixels). The window is cut into cells the size of the `min` lattice; a cell
// whose four corner samples differ by more than `contrast` in any channel is split into
// four, down to the `max` lattice (with sandray's own contrastGrowth g above 1, a cell k
// levels finer than `min` splits only where they differ by more than contrast * g^k). So is
// a cell beside a split one of its size when the point that split traced on their shared
// edge differs from its corners by as much (edges between rows of `min` cells excepted): a
// feature caught at one cell's corner is followed into its neighbours. A cell that is not
// split fills the finer lattice points inside it by bilinear interpolation of its corners.
// The pixel filter then gathers the lattice points of level max(0, max) around each pixel
// (where a narrow filter reads only unsplit cells, it weighs their corners instead, which is
// the same sum without the points, plus what the points a split neighbour traced or filled on
// the pixel's edges add).
//
// A sample's position and colour depend only on its lattice point, a row of cells is worked on
// only when neither row beside it is (the rows of even index as the lattice has room for them,
// and each of odd index once both its neighbours are done), and what a row traces and splits
// does not depend on which of its neighbours ran first (a traced point wins over a filled one,
// a finer fill over a coarser, and fills of the same size agree): the image does not depend
// on the number of threads. Pixel rows are filtered as soon as the rows of cells they read are
// done. Only a strip of lattice
// rows is held at a time, about SamplingSettings::latticeBytes, so memory grows with the
// width, not the image.
//
// Each sample also carries a depth (0: nothing hit). A pixel's depth is the nearest of
// its own lattice points, unfiltered, as mental ray's depth buffer keeps the frontmost object.
// A point filled between the corners of an unsplit cell takes their interpolated depth, and
// where only some corners hit, the hitting corners' alone: never a blend with a miss.
#pragma once

#include <cstddef>
#include <cstdint>

#include "render/pixel_filter.h"
#include "render/progress_bar.h"

namespace sandray::render {

struct SamplingSettings {
  int minLevel = -2, maxLevel = 0;         // mental ray's defaults
  float contrast[4] = {0.1f, 0.1f, 0.1f, 0.1f};
  // What the contrast is multiplied by at each level finer than `min`: 1, mental ray's rule,
  // splits cells of every size on the same contrast; 4 weighs a cell's contrast by its area,
  // the share of a `min` cell its interpolation can get wrong (at 1920 x 1440, bench/scenes/aa.mi
  // reaches uniform 16's error in three quarters of the time that mental ray's rule takes).
  // Below 1, or not finite, it is taken as 1.
  float contrastGrowth = 1;
  float jitter = 0;                        // 0..1 of the finest sample spacing
  PixelFilter filter;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;      // the window: pixels [x0, x1) x [y0, y1)
  // About the most lattice held at once (more where the filter's reach or a few rows of cells
  // need more), in blocks of at most a 16th of it, and a 16th of it a thread for finding
  // split cells' neighbours: 64 MB, which kept two threads busy at 1920 wide
  // (docs/benchmarks.md).
  size_t latticeBytes = size_t(64) << 20;
  // Adaptive sampling works on the whole window at once, its rows of cells and pixel rows
  // started as the rows they share allow; false, band by band, each band's rows sampled, then
  // filtered (what it does anyway where rows of cells are too tall to hold several: `samples
  // -6 4`). The image is the same either way (tests compare them).
  bool streamRows = true;
};

// A sample: r g b a, then the depth along the camera's view axis (0 where nothing is hit).
constexpr int kSampleValues = 5;

// Levels are clamped to this range: level 4 is 256 samples per pixel.
constexpr int kMinSampleLevel = -6, kMaxSampleLevel = 4;

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  // What is seen through raster position (x, y): rgba and the depth (kSampleValues
  // floats); false for nothing (black, alpha 0, depth 0). Called from several threads at once.
  virtual bool sample(float x, float y, float values[]) = 0;
  // Several positions at once (x y pairs), kSampleValues floats each into `values`,
  // `answered` 1 or 0 each. The default calls sample() for each; a source may trace them
  // together.
  virtual void sampleMany(int count, const float* xy, float* values, uint8_t* answered);
  // Called on a render thread after each row of cells it sampled.
  virtual void batchDone() {}
};

// Renders the window into `pixels` (imageWidth x rows, rgba floats, row-major; pixels
// outside the window are left alone) and, when not null, `depth` (one float per pixel).
// Runs on the calling TBB arena. Returns the number of samples taken. `progress` advances
// once per pixel row; it may be null.
uint64_t sampleImage(const SamplingSettings& settings, SampleSource& source, float* pixels, float* depth,
                     int imageWidth, ProgressBar* progress);

// Pixel rows [first, last) of the window (0: its first row) as sampleImage renders them, on
// the calling thread alone: `rgba` gets 4 floats and `depth` (when not null) 1 float for each
// pixel of those rows of the window, row after row. The same lattice points are sampled, so
// bands rendered apart give the image sampleImage gives. A band samples the cell rows its
// filter reaches and, above and below, the cell row that shares their edge, so bands cost
// more samples than the whole image would: none more for `samples n n` (n >= 0) and a filter
// one pixel tall. Returns the number of samples taken.
uint64_t sampleWindowRows(const SamplingSettings& settings, SampleSource& source, int first, int last, float* rgba,
                          float* depth);

// How many rows of samples sampleWindowRows takes for pixel rows [first, last): the times it
// calls the source's batchDone.
int sampleRowsOfBand(const SamplingSettings& settings, int first, int last);

}  // namespace sandray::render
