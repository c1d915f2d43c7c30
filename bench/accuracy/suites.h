// The parts of scripts/bench accuracy; each renders its scenes, writes its CSV files into
// docs/charts/ and its lines of the summary page. See docs/benchmarks.md for what they show.
#pragma once

#include "bench_context.h"

namespace sandray::accuracy {

// suite_sampling.cpp: error against time.
void antiAliasing(BenchContext& bench);       // uniform against adaptive sampling
void antiAliasingLarge(BenchContext& bench);  // the same at 1920 x 1440
void areaLightNoise(BenchContext& bench);     // light samples against Lambert's closed form
void pixelFilters(BenchContext& bench);       // blur, ringing, error and time of the five filters
void traceDepth(BenchContext& bench);         // depth 1..8 against depth 16

// suite_cost.cpp: time against size.
void sandboxCost(BenchContext& bench);  // in-process against -sandbox all
void scaling(BenchContext& bench);      // triangles, instances, what the scene does not use

// suite_stability.cpp: where methods fail.
void stability(BenchContext& bench);

// The number of eye rays in a render's statistics line (0 when absent).
double eyeRays(const std::string& log);

}  // namespace sandray::accuracy
