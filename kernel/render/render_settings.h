// A render's command-line overrides and the statistics it reports; shared by the renderer
// and the sandbox engine that shades for it.
#pragma once

#include <cstdint>
#include <string>

namespace sandray::render {

struct RenderStatistics {
  uint64_t eyeRays = 0;
  uint64_t hits = 0;
  uint64_t shaderCalls = 0;
  uint64_t badSamples = 0;  // NaN or infinite results, replaced by black
  uint64_t lightSamples = 0;
  uint64_t secondaryRays = 0;
  uint64_t shadowRays = 0;
  uint64_t raysCut = 0;       // secondary rays not traced: their ray tree outgrew the stack
  size_t meshesBuilt = 0;
  size_t triangles = 0;
  double compileSeconds = 0;  // scene compilation incl. BVH builds
  double bvhSeconds = 0;      // of which building BVHs
  double renderSeconds = 0;   // the pixel loop
  double readSeconds = 0;     // reading the scene: since the renderer was made, or since the last render
  double outputSeconds = 0;   // writing the camera's outputs
  bool sandboxed = false;     // shaded in sandbox workers
  double workerStartSeconds = 0;  // starting them, until the first was ready to shade
  bool degraded = false;      // some shader failed in a worker and was replaced by the error shader
  uint64_t errorShaderRuns = 0;  // calls of quarantined shaders, answered by the error shader
};

// Adds the shading counts of `from` (rays, shader calls, bad samples, error shader runs) to `to`.
inline void addShadingCounts(RenderStatistics& to, const RenderStatistics& from) {
  to.eyeRays += from.eyeRays;
  to.hits += from.hits;
  to.shaderCalls += from.shaderCalls;
  to.badSamples += from.badSamples;
  to.lightSamples += from.lightSamples;
  to.secondaryRays += from.secondaryRays;
  to.shadowRays += from.shadowRays;
  to.raysCut += from.raysCut;
  to.errorShaderRuns += from.errorShaderRuns;
}

// Command-line settings that override the camera and the options shaders see. Plain data: a
// sandbox worker receives it as it is, in shared memory.
struct ViewOverrides {
  int xResolution = 0, yResolution = 0;  // -resolution
  bool window = false;                   // -window xl yl xh yh
  int windowXl = 0, windowYl = 0, windowXh = 0, windowYh = 0;
  bool samples = false;                  // -samples min max
  int minSamples = 0, maxSamples = 0;
  bool contrast = false;                 // -contrast r g b [a] (a missing alpha is mental ray's 0.1)
  float contrastValues[4] = {0, 0, 0, 0};
  bool jitter = false;                   // -jitter j
  float jitterAmount = 0;
  bool contrastGrowth = false;           // -contrast_growth g
  float contrastGrowthFactor = 1;
  bool traceDepth = false;               // -trace_depth reflect refract sum
  int reflectionDepth = 0, refractionDepth = 0, traceDepthSum = 0;
};

// Command-line settings that override the scene's (mental ray: command line > scene > defaults).
struct RenderOverrides : ViewOverrides {
  std::string filterName;                // -filter type [width [height]]; empty: the options'
  float filterWidth = 0, filterHeight = 0;  // 0: the filter's default
  std::string outputPath;                // -o / -file_name: replaces the camera's outputs
  std::string outputType;                // -file_type
  int taskSize = -1;                     // -task_size: pixels a side of a task (a sandboxed render's bands hold as many); 0 sandray's choice, -1 the options'
};

}  // namespace sandray::render
