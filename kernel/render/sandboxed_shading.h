// The seam between the renderer and the sandbox (sandbox/): when a render reaches a shader
// of a sandboxed library, the renderer compiles the scene into its shared arena as usual,
// then asks a SandboxEngine for a SandboxedShading, which has the engine's worker processes
// render the image in bands of rows (sample, trace, shade and filter: sampleWindowRows);
// the renderer writes the image.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "base/messages.h"
#include "db/database.h"
#include "render/image_sampler.h"
#include "render/image_writer.h"
#include "render/render_settings.h"
#include "render/scene_arena.h"

namespace sandray::render {

// A sandboxed render runs this many render threads for each shading thread of its worker, as
// far as the machine's concurrency allows: while the worker renders one render thread's band,
// the next band waits in another's slot, so the worker does not wait for the host between bands.
constexpr int kRenderThreadsPerShadingThread = 2;

// What the workers of one render need to know.
struct SandboxedFrame {
  const db::Database* database = nullptr;  // the scene as it is now: the workers get a snapshot
  const SceneArena* arena = nullptr;       // the compiled render scene
  std::string cameraInstance, options;     // the render statement's names
  RenderOverrides overrides;
  SamplingSettings sampling;  // the window, samples and filter of the image
  bool wantDepth = false;     // an output wants the depth: the workers render it too
  int threads = 1;          // the render's threads (-threads): the worker's shading threads
  int renderThreads = 1;    // the host's threads asking for bands: up to kRenderThreadsPerShadingThread as many
  size_t triangles = 0;     // the scene's size, for the default job deadline
  int taskSize = 0;         // `task size` (-task_size): pixels a side of mental ray's square tasks; 0: the engine's choice
  SourceLocation at;        // the render statement
  std::map<db::Tag, std::string> textureFiles;  // image texture elements: the files they resolved to
};

// One render's image, rendered by sandbox workers.
class SandboxedShading {
 public:
  virtual ~SandboxedShading() = default;
  // The image sampleImage would render with the frame's settings, from bands the workers
  // render, into `pixels` and (with the frame's wantDepth) `depth` as sampleImage's. On the
  // calling TBB arena; `progress` (may be null) advances by each band's rows.
  virtual void render(float* pixels, float* depth, int imageWidth, ProgressBar* progress) = 0;
  // After the pixel loop: adds the workers' counts and what went wrong to `stats`, reports
  // failures. False when the image could not be completed (the render then fails).
  virtual bool finish(RenderStatistics& stats, Messages& messages) = 0;
};

class SandboxEngine {
 public:
  virtual ~SandboxEngine() = default;
  // Starts shading one render; null after reporting when no worker could be started.
  virtual std::unique_ptr<SandboxedShading> begin(const SandboxedFrame& frame, Messages& messages) = 0;
  // Runs the output shader of output statement number `output` (counting every `output`
  // statement) of the camera that `cameraInstance` instances, in a worker of its own, on
  // `image` and, when not null, `depth`, which change in place (every value it leaves is
  // checked: a pixel that is not finite becomes 0). False after reporting when it failed:
  // the buffers are then as they were.
  virtual bool runOutputShader(const db::Database& db, const std::string& cameraInstance, const std::string& options,
                               int output, ImageBuffer& image, ImageBuffer* depth, const SourceLocation& at,
                               Messages& messages) = 0;
};

}  // namespace sandray::render
