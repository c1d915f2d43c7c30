// The sandbox engine: for each render that reaches a sandboxed library, one worker process
// with a shading thread per thread of the render, each rendering the bands of rows that two
// render threads ask for. It supervises the worker: one that crashes, exits, hangs past the
// deadline or breaks the policy is reaped, a new one starts, and the bands that were in
// flight are rendered again. The shader the breadcrumb names is quarantined after its second failure in the
// session (the error shader runs instead, and the image is marked degraded). Failures are
// listed when the render finishes.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cmd/scene_builder.h"
#include "plugins/library_registry.h"
#include "plugins/shader_host.h"
#include "render/sandboxed_shading.h"
#include "sandbox/outcome.h"
#include "sandbox/worker_process.h"

namespace sandray::sandbox {

struct SandboxSettings {
  std::string workerPath;         // empty: found beside this executable, else the build's or the installed one
  double jobTimeoutSeconds = 0;   // -sandbox_timeout; 0: from the scene's size
  uint64_t memoryBytes = 4ull << 30;  // address space a worker may add once started
};

class WorkerPool final : public render::SandboxEngine, public SandboxedCallHandler {
 public:
  WorkerPool(plugins::ShaderHost& shaders, plugins::LibraryRegistry& libraries, SandboxSettings settings);
  ~WorkerPool() override;
  std::unique_ptr<render::SandboxedShading> begin(const render::SandboxedFrame& frame, Messages& messages) override;
  // A `call` statement of sandboxed shaders: one worker reads the scene as it is now and runs it.
  bool runCall(const db::Database& db, const std::string& statement, const SourceLocation& at,
               Messages& messages) override;
  // A geometry shader of a sandboxed library: one worker reads the scene as it is now, runs it
  // and writes what it made (at most kGeometryResultBytes of .mi text) for the host to check.
  bool runGeometry(const db::Database& db, const std::string& instance, const SourceLocation& at, Messages& messages,
                   std::string& elements) override;
  static constexpr size_t kGeometryResultBytes = size_t(256) << 20;
  // An output shader of a sandboxed library: one worker reads the scene, gets the image in its
  // block, runs the shader on it; the host takes back every value checked.
  bool runOutputShader(const db::Database& db, const std::string& cameraInstance, const std::string& options,
                       int output, render::ImageBuffer& image, render::ImageBuffer* depth, const SourceLocation& at,
                       Messages& messages) override;

  // Every failure of the session so far, in order.
  std::vector<WorkerFailure> failures() const;
  std::vector<std::string> quarantined() const;

  // Called by a render's shading when a worker failed; true when the shader was quarantined now.
  bool recordFailure(const WorkerFailure& failure);
  uint64_t quarantineGeneration() const;  // grows with each quarantined shader

 private:
  plugins::ShaderHost& shaders_;
  plugins::LibraryRegistry& libraries_;
  SandboxSettings settings_;
  // What every worker of this session reads, apart from the render's own settings.
  void describeScene(const db::Database& db, const std::map<db::Tag, std::string>& textureFiles, int verbosity,
                     WorkerLaunch& launch) const;
  // A worker for one `call` statement or geometry shader, which it runs while it starts.
  WorkerLaunch oneOffLaunch(const db::Database& db, int verbosity) const;
  mutable std::mutex lock_;
  std::vector<WorkerFailure> failures_;
  std::map<std::string, int> failuresOf_;  // by shader
  std::vector<std::string> quarantined_;
};

// The sandray-worker executable to start: $SANDRAY_WORKER, else beside this executable,
// else this build's, else the installed one.
std::string findWorkerExecutable();

// Where shader libraries' own dependencies and the C++ runtime may be read from: the folders
// every worker may read, besides its libraries' and textures'.
const std::vector<std::string>& systemReadableFolders();

}  // namespace sandray::sandbox
