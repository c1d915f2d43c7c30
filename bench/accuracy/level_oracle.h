// A bound on what adaptive sampling could gain on a scene: the cheapest way to reach a target
// error if a sampler knew, before taking a single sample, how much error each pixel would
// have at each uniform level, and gave each pixel the level that pays best.
//
// No real sampler knows this. Contrast refinement learns it from the samples it has taken,
// and what those samples missed it cannot know. So the bound says how far the time a sampler
// takes to reach the target could ever fall, not what a sampler should reach.
#pragma once

#include <cstddef>
#include <vector>

namespace sandray::accuracy {

// One uniform level's renders, pixel by pixel (all the same number of pixels).
struct LevelCosts {
  std::vector<double> squaredError;  // against the reference
  std::vector<double> seconds;       // the time the pixel takes at this level
};

struct LevelChoice {
  bool reached = false;           // whether any choice reaches the target error
  double seconds = 0;             // the chosen levels' time, summed over the pixels
  double squaredError = 0;        // their error, summed over the pixels
  std::vector<double> shareAtLevel;  // of the pixels, the share given each level
};

// The levels `levels[first..]` (coarse to fine) chosen pixel by pixel for the least total time
// whose total squared error is at most `targetError`. A coarser level is never credited with
// less error than a finer one gives the same pixel: where 4 samples happened to land closer to
// the reference than 16, no sampler could have known it, so the bound does not use it.
// Each pixel takes the level of least time + lambda * error, for the least lambda whose total
// reaches the target: no choice of levels with no more total error takes less time.
LevelChoice cheapestLevels(const std::vector<LevelCosts>& levels, size_t first, double targetError);

}  // namespace sandray::accuracy
