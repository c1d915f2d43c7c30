// `render`: compiles the scene, traces eye rays with Embree, shades hits with the
// materials' shader lists, and writes the camera's output images.
//
// What it does and does not do yet is listed in docs/status.md: eye rays (through lens
// shaders) sampled adaptively by `samples min max` and `contrast` (image_sampler.h) with
// the pixel filters, on TBB threads; lights, area lights and shadow rays (with shadow
// shaders); secondary rays under the trace depths; textures. Volumes are still to come.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <map>
#include <memory>

#include "cmd/scene_builder.h"
#include "shader.h"
#include "plugins/output_image.h"
#include "plugins/shader_host.h"
#include "render/image_sampler.h"
#include "render/image_writer.h"
#include "render/render_scene.h"
#include "render/render_settings.h"
#include "render/sandboxed_shading.h"
#include "render/texture_cache.h"

namespace sandray::render {

// The triangle a state's hit is on; state->pri points at it while the hit is shaded.
struct HitTriangle {
  const Mesh* mesh = nullptr;
  uint32_t primitive = 0;
};

// A hit being shaded: how far its ray came from the eye, and its pixel's footprint in
// texture space 0 (what a filtered texture averages over; all zero without coordinates).
struct ShadingFootprint {
  double pathLength = 0;
  TextureCache::Footprint texture;
  RayVisibility visibility;  // the hit instance's: which rays from it see what
  uint32_t rayMask = kEyeRays;  // of the ray that hit it (a continued ray keeps it)
};

struct ServicesRegistration;

// Calls an output shader's bound list as mental ray does (a miRAY_OUTPUT state with the options
// and the camera) and warns at `at` when it returns failure; the renderer and a sandbox worker
// both call it. The frame buffers are whatever mi_output_image_open gives the shader.
void callOutputShader(plugins::ShaderHost& shaders, const plugins::BoundList& list, miOptions* options,
                      miCamera* camera, db::Tag cameraInstance, const SourceLocation& at, Messages& messages);

// One of the camera's `output` statements, in the order they run: a file to write, or an
// output shader to run on the frame buffers (renderer_outputs.cpp).
struct RenderOutput {
  OutputSettings settings;                // a file's
  const mi::Statement* shader = nullptr;  // an output shader's statement: its data types, its shader list
  int index = 0;                          // its place among the camera's `output` statements
  bool wantsDepth() const;
};

class Renderer final : public RenderHandler, private plugins::RenderServices, private SampleSource {
 public:
  explicit Renderer(plugins::ShaderHost& shaders);
  ~Renderer() override;
  // Renders the camera instance's view of `root` and writes its outputs; false after an error
  // (reported in `messages`, out of memory included: the session can go on).
  bool render(const db::Database& db, const db::StoredElement& root, const db::StoredElement& cameraInstance,
              const db::StoredElement& options, const SourceLocation& at, Messages& messages) override;

  // Render threads; 0 (the default) uses every core. Images do not depend on it.
  void setThreads(int threads) { threads_ = threads; }
  // Folders where a texture file with a relative name is looked for, in order, before the
  // working folder and the folder of the scene file that names it (-texture_path).
  void setTexturePaths(std::vector<std::string> folders) { texturePaths_ = std::move(folders); }
  // When set, a render that reaches a shader of a sandboxed library is shaded by the
  // engine's worker processes; otherwise (and without an engine) in this process.
  void setSandbox(SandboxEngine* engine) { sandbox_ = engine; }
  void setOverrides(const RenderOverrides& o) { overrides_ = o; }
  const ImageBuffer& image() const { return image_; }
  // One channel: the view-axis depth, 0 for nothing; empty unless the camera has a `z` output.
  const ImageBuffer& depth() const { return depth_; }
  const RenderStatistics& statistics() const { return stats_; }
  // Renders whose image has error-shader pixels (a quarantined sandboxed shader).
  int degradedRenders() const { return degradedRenders_; }
  // The compiled scene of the last render (null before the first).
  const RenderScene* scene() const { return scene_.get(); }

  // Inside a sandbox worker: prepares to shade the scene another process compiled into the
  // arena `arenaName` (its root at `rootHandle`), seen through `cameraInstance` with `options`.
  // BVHs are built here over the arena's buffers. False after reporting.
  bool attachScene(const std::string& arenaName, uint64_t rootHandle, Messages& messages);
  bool prepareWorker(const db::Database& db, const db::StoredElement& cameraInstance, const db::StoredElement& options,
                     Messages& messages);
  // Then: pixel rows [first, last) of the window `sampling` describes, as sampleWindowRows
  // renders them (rgba and depth), on the calling thread. `rowsDone` is incremented after
  // each row of samples.
  uint64_t renderRows(const SamplingSettings& sampling, int first, int last, float* rgba, float* depth,
                      std::atomic<uint32_t>* rowsDone);
  // The counts of the shading done so far, by all threads (for the host's statistics).
  RenderStatistics shadingStatistics() {
    std::lock_guard<std::mutex> hold(statsLock_);
    return stats_;
  }
  // The thread index shaders see in state->thread, for a thread that is not one of TBB's
  // (a sandbox worker's shading threads); -1: TBB's index.
  static void setThreadIndex(int index);

 private:
  // plugins::RenderServices, for the mi_* calls of shaders during the render.
  bool sampleLight(void* result, void* direction, float* dotNl, void* state, unsigned lightInstance,
                   int* samples) override;
  bool traceShadow(void* result, void* state) override;
  bool traceSecondary(void* result, void* state, int kind, const float* direction) override;
  bool lookupTexture(unsigned texture, void* state, const float* coord, int channels, float* out) override;
  bool traceEye(void* result, void* state, const float* origin, const float* direction) override;
  bool traceProbe(void* state, const float* direction, const float* origin) override;
  bool triangleVectors(const void* state, int which, int space, const float* vertices[3]) override;
  bool textureSpaces(const void* state, int* spaces, int* bumps) override;
  const std::vector<unsigned>& globalLights() override;
  const std::vector<unsigned>* instanceLights(unsigned instance) override;
  void* lightParameters(unsigned lightOrInstance) override;
  miImg_image* outputImage(unsigned index) override;
  // The camera's outputs, files and output shaders (`-o` replaces the files by its one, written last).
  std::vector<RenderOutput> outputsOf(const mi::Element& camera) const;
  // Runs them in order on the rendered frame buffers; false after an error.
  bool writeOutputs(const std::vector<RenderOutput>& outputs, const db::StoredElement& cameraInstance,
                    const db::StoredElement& options, const SourceLocation& at, Messages& messages);
  bool runOutputShader(const RenderOutput& output, const db::StoredElement& cameraInstance,
                       const db::StoredElement& options, const SourceLocation& at, Messages& messages);
  // SampleSource: an eye ray through the lens shaders, for the image sampler.
  bool sample(float x, float y, float values[]) override;
  void sampleMany(int count, const float* xy, float* values, uint8_t* answered) override;
  // Shades an intersected eye ray into a sample's values (colour and depth).
  bool eyeSample(const Ray& ray, RTCRayHit& rh, float x, float y, float values[]);
  // The sample's colour into rgba if it is finite; false (counted) if not.
  static bool finiteSample(const miColor& color, float rgba[4]);
  void batchDone() override;  // adds this thread's ray counts to the statistics
  // Where a traced ray comes from: the state that spawned it (null for eye rays), its type,
  // its raster position, the volume it travels through (a volume tag, or 0) and the
  // reflection and refraction levels its hit will have.
  struct RaySource {
    miState* parent = nullptr;
    int kind = miRAY_EYE;
    float rasterX = 0, rasterY = 0;
    miTag volume = 0;
    int reflectionLevel = 0, refractionLevel = 0;
    uint32_t mask = kEyeRays;  // the instances it sees (ray_visibility.h)
  };
  RaySource eyeRay(float x, float y) const { return RaySource{nullptr, miRAY_EYE, x, y, cameraVolume_, 0, 0, kEyeRays}; }
  bool trace(const Ray& ray, const RaySource& from, miColor* result);
  // Shades what `rh` (intersected along `ray`) hit, after face culling, or the environment;
  // then the volume the ray came through.
  bool shadeHit(const Ray& ray, RTCRayHit& rh, const RaySource& from, miColor* result);
  bool shadeEnvironment(const Ray& ray, const RaySource& from, miColor* result);
  // The hit being shaded on this thread (innermost); null outside a hit.
  static const ShadingFootprint* currentFootprint();
  // Runs the volume shader list of `volume` on `result`: its return value replaces the shader's.
  bool runVolume(miTag volume, miColor* result, miState* state);
  miTag bindVolume(const mi::ShaderList& shaders);  // 0 when there is nothing to bind
  // A zeroed state of this render (camera, options) for a ray of `kind`.
  void startState(miState& state, int kind, const Ray& ray) const;
  // Whether `face front|back` hides a hit with this world-space geometric normal from a ray along `direction`.
  bool culls(const SceneInstance& instance, const Vec3& normal, const Vec3& direction) const;
  Vec3 objectLightPoint(const SceneLight& light, float su, float sv) const;
  Vec3 areaSample(const SceneLight& light, int index, const miState* surface) const;
  // Binds every material and light shader the scene uses, before threads start.
  void bindShaders(const db::Database& db);
  void reportStatistics(Messages& messages, const SourceLocation& at) const;
  // render() without its out-of-memory handling.
  bool renderFrame(const db::Database& db, const db::StoredElement& root, const db::StoredElement& cameraInstance,
                   const db::StoredElement& options, const SourceLocation& at, Messages& messages);
  // The camera and options of a render, the command line's overrides applied: the camera
  // model, the options copy, the pixel footprint. False after reporting.
  bool setUpView(const db::StoredElement& cameraInstance, const db::StoredElement& options, const SourceLocation& at,
                 Messages& messages);
  // Binds everything the render shades with (materials, lights, environment, lens, volumes)
  // and resolves its textures.
  void prepareShading(const db::Database& db, const db::StoredElement& cameraInstance, Messages& messages);
  // Whether any shader prepareShading bound (or a texture shader) lives in a sandboxed library.
  bool reachesSandboxedShaders(const db::Database& db);
  // A material's shader list and the tag of its volume list (0 for none), bound once per render.
  struct BoundMaterial {
    plugins::BoundList shaders;
    miTag volume = 0;
    plugins::BoundList environment;  // what rays leaving it meet where nothing is; else the camera's
  };
  const BoundMaterial* boundMaterial(db::Tag material) const;

  plugins::ShaderHost& shaders_;
  std::unique_ptr<RenderScene> scene_;
  std::map<db::Tag, BoundMaterial> materials_;
  std::map<db::Tag, plugins::BoundList> lightShaders_;
  std::map<db::Tag, plugins::BoundList> shadowShaders_;  // by material
  bool hasShadowShaders_ = false;
  bool culling_ = false;  // some `face front|back` applies: shadow rays look at each hit
  const db::Database* db_ = nullptr;
  // The current render's camera and options (for the states of secondary rays).
  db::Tag cameraInstance_ = db::kNullTag;
  miCamera* camera_ = nullptr;
  miOptions* options_ = nullptr;
  plugins::BoundList environment_;
  plugins::BoundList lens_;  // the camera's lens shaders: eye rays go through them
  // Volume shader lists (the camera's and the materials' `volume`). Shaders see them in
  // state->volume as kVolumeTagBase + index, above any database tag.
  static constexpr miTag kVolumeTagBase = 0xF0000000u;
  std::vector<plugins::BoundList> volumes_;
  miTag cameraVolume_ = 0;
  // The size of a pixel: its angle for perspective cameras, its width for orthographic
  // ones; with the distance a ray has travelled, the width of its cone at a hit (the texture
  // filter's footprint).
  float pixelSpread_ = 0, pixelWidth_ = 0;
  const CameraModel* eyeCamera_ = nullptr;  // during the pixel loop
  CameraModel cameraModel_;
  CameraSettings cameraSettings_;
  SandboxEngine* sandbox_ = nullptr;
  int degradedRenders_ = 0;
  std::unique_ptr<ServicesRegistration> workerServices_;  // inside a worker: for its lifetime
  ImageBuffer image_;
  ImageBuffer depth_;
  miImg_image colorImage_, depthImage_;  // what output shaders see of image_ and depth_
  Vec3 viewAxis_;  // the camera's -Z in world space, during the pixel loop
  RenderStatistics stats_;
  std::chrono::steady_clock::time_point lastRenderEnd_ = std::chrono::steady_clock::now();
  int threads_ = 0;
  std::vector<std::string> texturePaths_;
  RenderOverrides overrides_;
  Messages* messages_ = nullptr;
  TextureCache textures_;
  std::mutex textureLock_;  // shader textures bound on first use, missing files reported once
  std::map<db::Tag, plugins::BoundList> textureShaders_;
  // Image textures that failed in this render: reported (with OpenImageIO's reason, which only
  // the thread that read the file gets), or failed without a reason so far (the other
  // threads' lookups of the broken file): reported at the render's end if no reason came.
  enum class TextureFailure { Unreported, Reported };
  std::map<db::Tag, TextureFailure> textureFailed_;
  void reportTexturesFailedWithoutAReason();
  void reportUnreadableTexture(const db::StoredElement& texture, const std::string& file, const std::string& why);
  // Image textures: their files resolved once per render (read-only while it runs), and the
  // version each had at the last render, to notice `touch` and incremental changes.
  struct TextureFile {
    std::string path;
    float filterScale = 0;  // `filter [scale]`: 0 unfiltered, else the footprint's multiplier
  };
  std::map<db::Tag, TextureFile> textureFiles_;
  std::map<db::Tag, uint64_t> textureVersions_;
  void resolveTextureFiles(const db::Database& db);
  miOptions optionsCopy_{};  // the options with the overrides applied
  std::mutex statsLock_;  // render threads add their ray counts to stats_ after each row
};

}  // namespace sandray::render
