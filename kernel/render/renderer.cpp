#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <optional>
#include <system_error>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "base/cache_line_allocator.h"
#include "base/files.h"
#include "base/stack_depth.h"
#include "render/pixel_filter.h"
#include "render/ray_math.h"
#include "render/progress_bar.h"
#include "render/sample_pattern.h"
#include "render/unbuilt_features.h"
#include "shader.h"

namespace sandray::render {
namespace {

const mi::Statement* find(const mi::Element& e, const char* keyword) { return mi::lastStatement(e, keyword); }

}  // namespace

thread_local RayCounters tCounters;
thread_local const char* tSampleStack = nullptr;
thread_local float* tLensSampleDepth = nullptr;

namespace {
thread_local int tThreadIndex = -1;
short shadingThread() {
  return static_cast<short>(tThreadIndex >= 0 ? tThreadIndex : std::max(0, tbb::this_task_arena::current_thread_index()));
}
}  // namespace

void Renderer::setThreadIndex(int index) { tThreadIndex = index; }

Renderer::Renderer(plugins::ShaderHost& shaders) : shaders_(shaders) {}
// Registers the renderer's services with the shader host while it shades.
struct ServicesRegistration {
  ServicesRegistration(plugins::ShaderHost& host, plugins::RenderServices* services) : host_(host) {
    host_.setRenderServices(services);
  }
  ~ServicesRegistration() { host_.setRenderServices(nullptr); }
  plugins::ShaderHost& host_;
};

Renderer::~Renderer() = default;

bool Renderer::sample(float x, float y, float values[]) {
  tSampleStack = stackPosition();
  tCounters.thread = shadingThread();
  Ray ray = eyeCamera_->primaryRay(x, y);
  ++tCounters.eyeRays;
  miColor color{0, 0, 0, 0};
  values[4] = 0;
  if (lens_.empty()) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = rayHitFor(ray, kEyeRays);
    rtcIntersect1(scene_->top(), &context, &rh);
    return eyeSample(ray, rh, x, y, values);
  }
  // Lens shaders see the eye ray and trace what they choose with mi_trace_eye; the sample's
  // depth is that of the first such ray's hit.
  miState ls;
  startState(ls, miRAY_EYE, ray);
  ls.raster_x = x;
  ls.raster_y = y;
  ls.volume = cameraVolume_;
  tLensSampleDepth = &values[4];
  const bool answered = shaders_.run(lens_, &color, &ls) && finiteSample(color, values);  // nothing: black, alpha 0
  tLensSampleDepth = nullptr;
  return answered;
}

bool Renderer::eyeSample(const Ray& ray, RTCRayHit& rh, float x, float y, float values[]) {
  miColor color{0, 0, 0, 0};
  bool answered = shadeHit(ray, rh, eyeRay(x, y), &color) && finiteSample(color, values);
  // The depth of what the eye sees first, along the camera's view axis.
  values[4] = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar * dot(ray.direction, viewAxis_) : 0.0f;
  return answered;
}

namespace {
// A sandbox worker's band: counted row by row, for the host's deadline.
thread_local std::atomic<uint32_t>* tRowsDone = nullptr;
}  // namespace

uint64_t Renderer::renderRows(const SamplingSettings& sampling, int first, int last, float* rgba, float* depth,
                              std::atomic<uint32_t>* rowsDone) {
  tRowsDone = rowsDone;
  const uint64_t taken = sampleWindowRows(sampling, *this, first, last, rgba, depth);
  tRowsDone = nullptr;
  return taken;
}

void Renderer::batchDone() {
  if (tRowsDone) tRowsDone->fetch_add(1, std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> hold(statsLock_);
    stats_.eyeRays += tCounters.eyeRays;
    stats_.hits += tCounters.hits;
    stats_.shaderCalls += tCounters.shaderCalls;
    stats_.badSamples += tCounters.badSamples;
    stats_.lightSamples += tCounters.lightSamples;
    stats_.shadowRays += tCounters.shadowRays;
    stats_.secondaryRays += tCounters.secondaryRays;
    stats_.raysCut += tCounters.raysCut;
  }
  const short thread = tCounters.thread;
  tCounters = RayCounters{};
  tCounters.thread = thread;
}

void Renderer::sampleMany(int count, const float* xy, float* values, uint8_t* answered) {
  if (!lens_.empty()) return SampleSource::sampleMany(count, xy, values, answered);
  tSampleStack = stackPosition();
  tCounters.thread = shadingThread();
  // Eye rays of neighbouring samples are coherent: Embree traces them together as packets.
  thread_local PerThreadVector<RTCRayHit> hits;
  thread_local PerThreadVector<Ray> rays;
  // Grown, never shrunk: a resize that grows value-initializes the new elements, and the
  // batches' sizes go up and down (adaptive sampling), so shrinking made every larger batch
  // zero its rays again.
  if (hits.size() < size_t(count)) hits.resize(size_t(count)), rays.resize(size_t(count));
  for (int k = 0; k < count; ++k) {
    eyeCamera_->primaryRay(xy[2 * k], xy[2 * k + 1], rays[k]);
    hits[k] = rayHitFor(rays[k], kEyeRays);
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(scene_->top(), &context, hits.data(), static_cast<unsigned>(count), sizeof(RTCRayHit));
  tCounters.eyeRays += uint64_t(count);
  for (int k = 0; k < count; ++k)
    answered[k] = eyeSample(rays[k], hits[k], xy[2 * k], xy[2 * k + 1], values + kSampleValues * k);
}

bool Renderer::finiteSample(const miColor& color, float rgba[4]) {
  const float col[4] = {color.r, color.g, color.b, color.a};
  for (float f : col)
    if (!std::isfinite(f)) {
      ++tCounters.badSamples;
      return false;
    }
  std::copy(col, col + 4, rgba);
  return true;
}

void Renderer::bindShaders(const db::Database& db) {
  auto bindMaterial = [&](db::Tag tag) {
    if (!tag || materials_.count(tag)) return;
    BoundMaterial bound;
    const db::StoredElement* m = db.get(tag);
    if (m && !shaders_.bind(m->element.shaders, bound.shaders)) bound.shaders.clear();
    // Its `volume` list, met by rays that refract into it.
    if (const mi::Statement* volume = m ? find(m->element, "volume") : nullptr) bound.volume = bindVolume(volume->shaders);
    if (const mi::Statement* env = m ? find(m->element, "environment") : nullptr)
      if (!shaders_.bind(env->shaders, bound.environment)) bound.environment.clear();
    materials_.emplace(tag, std::move(bound));
  };
  for (const SceneInstance& si : scene_->instances()) {
    bindMaterial(si.material);
    for (db::Tag t : si.mesh->materials) bindMaterial(t);
  }
  // Shadow shaders: the material's `shadow` list (an `opaque` material has none that counts).
  hasShadowShaders_ = false;
  for (const auto& [tag, material] : materials_) {
    const db::StoredElement* m = db.get(tag);
    if (!m) continue;
    const mi::Statement* shadow = find(m->element, "shadow");
    if (!shadow || shadow->shaders.empty() || find(m->element, "opaque")) continue;
    plugins::BoundList bound;
    if (!shaders_.bind(shadow->shaders, bound)) continue;
    shadowShaders_[tag] = std::move(bound);
    hasShadowShaders_ = true;
  }
  for (const SceneLight& l : scene_->lights()) {
    if (lightShaders_.count(l.light)) continue;
    plugins::BoundList list;
    const db::StoredElement* e = db.get(l.light);
    if (e && !shaders_.bind(e->element.shaders, list)) list.clear();
    lightShaders_.emplace(l.light, std::move(list));
  }
}

miTag Renderer::bindVolume(const mi::ShaderList& shaders) {
  plugins::BoundList bound;
  if (shaders.empty() || (options_ && options_->no_volume) || !shaders_.bind(shaders, bound)) return 0;
  volumes_.push_back(std::move(bound));
  return kVolumeTagBase + static_cast<miTag>(volumes_.size() - 1);
}

const Renderer::BoundMaterial* Renderer::boundMaterial(db::Tag material) const {
  auto it = materials_.find(material);
  return it == materials_.end() ? nullptr : &it->second;
}

bool Renderer::setUpView(const db::StoredElement& cameraInstance, const db::StoredElement& options,
                         const SourceLocation& at, Messages& messages) {
  auto* cam = static_cast<miCamera*>(shaders_.views().camera(cameraInstance.tag));
  auto* opt = static_cast<miOptions*>(shaders_.views().options(options.tag));
  if (!cam || !opt) {
    messages.error(Module::Render, at, "render: the camera or the options cannot be read");
    return false;
  }
  optionsCopy_ = *opt;
  opt = &optionsCopy_;
  if (overrides_.samples) {
    opt->min_samples = overrides_.minSamples;
    opt->max_samples = overrides_.maxSamples;
  }
  if (overrides_.contrast)
    opt->contrast = miColor{overrides_.contrastValues[0], overrides_.contrastValues[1], overrides_.contrastValues[2],
                            overrides_.contrastValues[3]};
  if (overrides_.jitter) opt->jitter = overrides_.jitterAmount;
  if (overrides_.traceDepth) {
    opt->reflection_depth = overrides_.reflectionDepth;
    opt->refraction_depth = overrides_.refractionDepth;
    opt->trace_depth = overrides_.traceDepthSum;
  }
  if (overrides_.taskSize >= 0) opt->task_size = overrides_.taskSize;
  CameraSettings cs;
  cs.orthographic = cam->orthographic != 0;
  cs.focal = cam->focal;
  cs.aperture = cam->aperture;
  cs.aspect = cam->aspect;
  cs.xResolution = cam->x_resolution;
  cs.yResolution = cam->y_resolution;
  cs.xOffset = cam->x_offset;
  cs.yOffset = cam->y_offset;
  cs.windowXl = std::max(0, cam->window.xl);
  cs.windowYl = std::max(0, cam->window.yl);
  cs.windowXh = std::min(cam->x_resolution, cam->window.xh);
  cs.windowYh = std::min(cam->y_resolution, cam->window.yh);
  if (overrides_.xResolution > 0) {
    cs.xResolution = overrides_.xResolution;
    cs.yResolution = overrides_.yResolution;
    cs.windowXl = cs.windowYl = 0;
    cs.windowXh = cs.xResolution;
    cs.windowYh = cs.yResolution;
  }
  if (overrides_.window) {
    cs.windowXl = std::min(overrides_.windowXl, cs.xResolution);
    cs.windowYl = std::min(overrides_.windowYl, cs.yResolution);
    cs.windowXh = std::min(overrides_.windowXh, cs.xResolution);
    cs.windowYh = std::min(overrides_.windowYh, cs.yResolution);
  }
  cs.clipNear = cam->clip.min;
  cs.clipFar = cam->clip.max;
  if (const mi::Statement* t = find(cameraInstance.element, "transform"))
    if (t->args.size() == 16)
      for (size_t i = 0; i < 16; ++i) cs.worldToCamera[i] = static_cast<float>(t->args[i].number);
  // A pixel's size for the texture filter: its angle (perspective) or its width (orthographic).
  pixelSpread_ = cs.orthographic ? 0.0f : cs.aperture / float(std::max(1, cs.xResolution)) / std::max(1e-6f, cs.focal);
  pixelWidth_ = cs.orthographic ? cs.aperture / float(std::max(1, cs.xResolution)) : 0.0f;
  const char* problem = nullptr;
  if (!cameraModel_.configure(cs, &problem)) {
    messages.error(Module::Render, at, std::string("render: ") + problem);
    return false;
  }
  cameraSettings_ = cs;
  cameraInstance_ = cameraInstance.tag;
  camera_ = cam;
  options_ = opt;
  viewAxis_ = cameraModel_.viewAxis();
  return true;
}

void Renderer::prepareShading(const db::Database& db, const db::StoredElement& cameraInstance, Messages& messages) {
  // Materials and lights may have changed since the last render; the host rebinds only what did.
  materials_.clear();
  lightShaders_.clear();
  shadowShaders_.clear();
  volumes_.clear();
  cameraVolume_ = 0;
  db_ = &db;
  messages_ = &messages;
  textureShaders_.clear();
  textureFailed_.clear();
  resolveTextureFiles(db);
  environment_.clear();
  lens_.clear();
  if (const db::StoredElement* cameraElement = db.find(cameraInstance.element.item)) {
    if (const mi::Statement* env = find(cameraElement->element, "environment"))
      if (!shaders_.bind(env->shaders, environment_)) environment_.clear();
    if (const mi::Statement* lens = find(cameraElement->element, "lens"); lens && !options_->no_lens)
      if (!shaders_.bind(lens->shaders, lens_)) lens_.clear();
    if (const mi::Statement* volume = find(cameraElement->element, "volume")) cameraVolume_ = bindVolume(volume->shaders);
  }
  culling_ = options_->face == 'f' || options_->face == 'b';
  for (const SceneInstance& si : scene_->instances()) culling_ = culling_ || si.face == 'f' || si.face == 'b';
  bindShaders(db);
}

bool Renderer::reachesSandboxedShaders(const db::Database& db) {
  auto reaches = [&](const plugins::BoundList& list) { return shaders_.reachesSandboxed(list); };
  if (reaches(environment_) || reaches(lens_)) return true;
  for (const auto& [tag, m] : materials_)
    if (reaches(m.shaders) || reaches(m.environment)) return true;
  for (const auto& maps : {&lightShaders_, &shadowShaders_})
    for (const auto& [tag, list] : *maps)
      if (reaches(list)) return true;
  for (const plugins::BoundList& v : volumes_)
    if (reaches(v)) return true;
  // Texture shaders bind on first lookup; their declarations tell where their code is.
  bool any = false;
  db.forEach([&](const db::StoredElement& e) {
    if (any || e.element.kind != mi::ElementKind::Texture || e.element.shaders.empty()) return;
    plugins::BoundList list;
    any = shaders_.bind(e.element.shaders, list) && reaches(list);
  });
  return any;
}

bool Renderer::render(const db::Database& db, const db::StoredElement& root, const db::StoredElement& cameraInstance,
                      const db::StoredElement& options, const SourceLocation& at, Messages& messages) {
  try {
    return renderFrame(db, root, cameraInstance, options, at, messages);
  } catch (const std::bad_alloc&) {
    // Whatever ran out (a BVH, the sampler's lattice, a texture), the session goes on; the
    // next render compiles the scene afresh rather than trust a half-built one.
    scene_.reset();
    image_.pixels = {};
    depth_.pixels = {};
    messages.error(Module::Render, at, "render: out of memory; nothing is written");
    return false;
  }
}

bool Renderer::renderFrame(const db::Database& db, const db::StoredElement& root, const db::StoredElement& cameraInstance,
                           const db::StoredElement& options, const SourceLocation& at, Messages& messages) {
  stats_ = RenderStatistics{};
  if (!setUpView(cameraInstance, options, at, messages)) return false;
  const CameraSettings& cs = cameraSettings_;
  const miOptions* opt = options_;
  if (!scene_) scene_ = std::make_unique<RenderScene>(messages, shaders_.views());
  auto compileStart = std::chrono::steady_clock::now();
  stats_.readSeconds = std::chrono::duration<double>(compileStart - lastRenderEnd_).count();
  if (!scene_->compile(db, root)) return false;
  stats_.meshesBuilt = scene_->meshesBuilt();
  stats_.triangles = scene_->triangles();
  prepareShading(db, cameraInstance, messages);
  const db::StoredElement* cameraElement = db.find(cameraInstance.element.item);
  RenderedScene rendered;
  rendered.options = &options.element;
  rendered.settings = options_;
  rendered.camera = cameraElement ? &cameraElement->element : nullptr;
  rendered.scene = scene_.get();
  for (const auto& [tag, material] : materials_) rendered.materials.push_back(tag);
  reportUnbuiltFeatures(db, rendered, messages);
  // A scene that reaches code of a sandboxed library is shaded in sandbox workers, which
  // build their own BVHs; any other is shaded here, and no worker starts.
  const bool sandboxedRender = sandbox_ && reachesSandboxedShaders(db);
  if (!sandboxedRender) scene_->prepareTracing();
  stats_.compileSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - compileStart).count();
  stats_.bvhSeconds = scene_->bvhSeconds();
  ServicesRegistration services(shaders_, this);

  image_.width = cs.xResolution;
  image_.height = cs.yResolution;
  image_.channels = 4;
  const std::vector<RenderOutput> outputs = outputsOf(cameraElement ? cameraElement->element : cameraInstance.element);
  // The depth buffer only when an output asks for it.
  const bool wantDepth = std::any_of(outputs.begin(), outputs.end(), [](const RenderOutput& o) { return o.wantsDepth(); });
  depth_.width = wantDepth ? image_.width : 0;
  depth_.height = wantDepth ? image_.height : 0;
  depth_.channels = 1;
  const size_t pixelCount = size_t(image_.width) * image_.height;
  try {
    image_.pixels.assign(pixelCount * 4, 0.0f);
    depth_.pixels.assign(wantDepth ? pixelCount : 0, 0.0f);
  } catch (const std::bad_alloc&) {
    image_.pixels = {};
    const double gib = double(pixelCount) * (wantDepth ? 5 : 4) * sizeof(float) / double(1 << 30);
    char size[32];
    std::snprintf(size, sizeof size, "%.1f", gib);
    messages.error(Module::Render, at,
                   "render: not enough memory for the " + std::to_string(image_.width) + " x " +
                       std::to_string(image_.height) + " image (" + size + " GiB of float pixels); nothing is rendered");
    return false;
  }
  SamplingSettings sampling;
  sampling.minLevel = opt->min_samples;
  sampling.maxLevel = std::max(opt->min_samples, opt->max_samples);
  const float contrast[4] = {opt->contrast.r, opt->contrast.g, opt->contrast.b, opt->contrast.a};
  std::copy(contrast, contrast + 4, sampling.contrast);
  sampling.jitter = opt->jitter;
  // sandray's own contrast growth: the command line's, else the options'.
  if (overrides_.contrastGrowth) {
    sampling.contrastGrowth = overrides_.contrastGrowthFactor;
  } else if (const mi::Statement* g = find(options.element, "contrast growth"); g && !g->args.empty()) {
    const double growth = g->args[0].number;
    if (growth >= 1 && std::isfinite(growth))
      sampling.contrastGrowth = static_cast<float>(growth);
    else
      messages.warning(Module::Render, g->location,
                       "contrast growth takes a number of at least 1 (1: mental ray's rule): 1 is used");
  }
  sampling.x0 = cs.windowXl;
  sampling.y0 = cs.windowYl;
  sampling.x1 = cs.windowXh;
  sampling.y1 = cs.windowYh;
  if (sampling.maxLevel > kMaxSampleLevel || sampling.minLevel < kMinSampleLevel)
    messages.warning(Module::Render, at,
                     "samples " + std::to_string(sampling.minLevel) + " " + std::to_string(sampling.maxLevel) +
                         " is outside sandray's range " + std::to_string(kMinSampleLevel) + " .. " +
                         std::to_string(kMaxSampleLevel) + " (256 samples per pixel): clamped");
  // The pixel filter: `filter type [width [height]]`, mental ray's default widths.
  if (!overrides_.filterName.empty()) {
    sampling.filter = PixelFilter::named(overrides_.filterName, nullptr);
    if (overrides_.filterWidth > 0) sampling.filter.width = overrides_.filterWidth;
    if (overrides_.filterHeight > 0) sampling.filter.height = overrides_.filterHeight;
  } else if (const mi::Statement* f = find(options.element, "filter"); f && !f->args.empty()) {
    bool known = false;
    sampling.filter = PixelFilter::named(f->args[0].text, &known);
    if (f->args.size() > 1) sampling.filter.width = sampling.filter.height = static_cast<float>(f->args[1].number);
    if (f->args.size() > 2) sampling.filter.height = static_cast<float>(f->args[2].number);
  }
  for (float* size : {&sampling.filter.width, &sampling.filter.height})
    if (!(*size > 0 && *size <= PixelFilter::kMaxSize)) {
      const float to = *size > PixelFilter::kMaxSize ? PixelFilter::kMaxSize : 1;
      char said[96];
      std::snprintf(said, sizeof said, "the filter's %s %g is outside 0 .. %g pixels: %g is used",
                    size == &sampling.filter.width ? "width" : "height", double(*size), double(PixelFilter::kMaxSize),
                    double(to));
      messages.warning(Module::Render, at, said);
      *size = to;
    }
  // Every sample is keyed by its position: the image does not depend on the number of threads.
  const int threads = threads_ > 0 ? threads_ : tbb::this_task_arena::max_concurrency();
  // TBB gives an arena no more threads than the machine's concurrency unless told otherwise
  // (it warns and ignores the rest): `-threads` beyond the cores is the user's to ask for, but
  // a sandboxed render's second render thread per shading thread comes only where cores allow
  // (measured, docs/benchmarks.md#sandbox: slower when the host's threads outnumber the cores).
  const int allowed = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  std::optional<tbb::global_control> asked;
  if (threads > allowed) asked.emplace(tbb::global_control::max_allowed_parallelism, size_t(threads));
  tbb::task_arena arena(sandboxedRender ? std::max(threads, std::min(threads * kRenderThreadsPerShadingThread, allowed))
                                        : threads);
  std::unique_ptr<SandboxedShading> sandboxed;
  if (sandboxedRender) {
    SandboxedFrame frame;
    frame.database = &db;
    frame.arena = &scene_->arena();
    frame.cameraInstance = cameraInstance.element.name;
    frame.options = options.element.name;
    frame.overrides = overrides_;
    frame.sampling = sampling;
    frame.wantDepth = wantDepth;
    frame.threads = threads;
    frame.renderThreads = arena.max_concurrency();
    frame.triangles = stats_.triangles;
    frame.taskSize = std::max(0, opt->task_size);
    frame.at = at;
    for (const auto& [tag, file] : textureFiles_) frame.textureFiles[tag] = canonicalPath(file.path);
    auto startWorkers = std::chrono::steady_clock::now();
    // The host of a sandboxed render builds no BVH, so TBB has not started its threads yet:
    // they start while the worker does, not as the render phase begins (2 ms of TBB's own
    // start-up and 1.5 ms more until its first thread runs, measured on the benchmark scene).
    std::optional<std::thread> startingThreads;
    try {
      startingThreads.emplace([&arena] { arena.enqueue([] {}); });
    } catch (const std::system_error&) {
      // No thread to spare: TBB starts its threads as the render begins instead.
    }
    sandboxed = sandbox_->begin(frame, messages);
    if (startingThreads) startingThreads->join();
    if (!sandboxed) return false;
    stats_.sandboxed = true;
    stats_.workerStartSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - startWorkers).count();
  }
  if (!sandboxed && !textureFiles_.empty()) textures_.prepare();
  // The progress bar is for people watching a terminal; logs and pipes get none.
  ProgressBar progress(std::max(0, cs.windowYh - cs.windowYl), messages.level() >= 3 && isatty(fileno(stderr)));
  eyeCamera_ = &cameraModel_;
  auto renderStart = std::chrono::steady_clock::now();
  arena.execute([&] {
    float* depth = wantDepth ? depth_.pixels.data() : nullptr;
    if (sandboxed)
      sandboxed->render(image_.pixels.data(), depth, image_.width, &progress);
    else
      sampleImage(sampling, *this, image_.pixels.data(), depth, image_.width, &progress);
  });
  eyeCamera_ = nullptr;
  reportTexturesFailedWithoutAReason();
  progress.finish();
  stats_.renderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - renderStart).count();
  if (sandboxed && !sandboxed->finish(stats_, messages)) {
    messages.error(Module::Sandbox, at, "render: the sandbox workers could not shade the image; nothing is written");
    return false;
  }
  if (stats_.degraded) ++degradedRenders_;
  if (stats_.raysCut)
    messages.warning(Module::Render, at,
                     std::to_string(stats_.raysCut) +
                         " rays were not traced: their ray trees grew deeper than a render thread's stack holds "
                         "(about 900 levels of reflection or refraction); lower the trace depth");
  if (stats_.badSamples) {
    std::string from;
    for (const plugins::ShaderHost::NonFinite& n : shaders_.takeNonFiniteResults())
      from += (from.empty() ? "; shaders that returned such colours: " : ", ") + n.shader + " (" +
              std::to_string(n.count) + ")";
    messages.warning(Module::Render, at,
                     std::to_string(stats_.badSamples) + " samples were NaN or infinite and were replaced by black" + from);
  }
  messages.info(Module::Render, at,
                "rendered " + std::to_string(image_.width) + "x" + std::to_string(image_.height) + ": " +
                    std::to_string(stats_.eyeRays) + " eye rays, " + std::to_string(stats_.hits) + " hits, " +
                    std::to_string(stats_.triangles) + " triangles (" + std::to_string(stats_.meshesBuilt) +
                    " meshes built)" + (stats_.sandboxed ? ", shaded in sandbox workers" : ""));
  auto outputStart = std::chrono::steady_clock::now();
  const bool ok = writeOutputs(outputs, cameraInstance, options, at, messages);
  lastRenderEnd_ = std::chrono::steady_clock::now();
  stats_.outputSeconds = std::chrono::duration<double>(lastRenderEnd_ - outputStart).count();
  reportStatistics(messages, at);
  return ok;
}

bool Renderer::attachScene(const std::string& arenaName, uint64_t rootHandle, Messages& messages) {
  scene_ = std::make_unique<RenderScene>(messages, shaders_.views());
  return scene_->attach(arenaName, rootHandle);
}

bool Renderer::prepareWorker(const db::Database& db, const db::StoredElement& cameraInstance,
                             const db::StoredElement& options, Messages& messages) {
  stats_ = RenderStatistics{};
  if (!scene_ || !setUpView(cameraInstance, options, cameraInstance.element.location, messages)) return false;
  prepareShading(db, cameraInstance, messages);
  eyeCamera_ = &cameraModel_;
  workerServices_ = std::make_unique<ServicesRegistration>(shaders_, static_cast<plugins::RenderServices*>(this));
  return true;
}

// At verbosity 4 and up: rays by type, shader calls, time per phase, peak memory.
void Renderer::reportStatistics(Messages& messages, const SourceLocation& at) const {
  if (!messages.prints(Severity::Progress)) return;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);  // ru_maxrss is in KiB on Linux
  char text[512];
  std::snprintf(text, sizeof text,
                "statistics: %llu eye rays, %llu shadow rays, %llu secondary rays, %llu light samples, "
                "%llu shader calls; %.3f s reading the scene, %.3f s compiling, %.3f s building BVHs, %.3f s rendering, "
                "%.3f s writing output; peak memory %.1f MiB",
                static_cast<unsigned long long>(stats_.eyeRays), static_cast<unsigned long long>(stats_.shadowRays),
                static_cast<unsigned long long>(stats_.secondaryRays),
                static_cast<unsigned long long>(stats_.lightSamples),
                static_cast<unsigned long long>(stats_.shaderCalls), stats_.readSeconds,
                std::max(0.0, stats_.compileSeconds - stats_.bvhSeconds), stats_.bvhSeconds, stats_.renderSeconds,
                stats_.outputSeconds, usage.ru_maxrss / 1024.0);
  std::string line = text;
  if (stats_.sandboxed) {
    char sandbox[96];
    std::snprintf(sandbox, sizeof sandbox, "; %.3f s starting sandbox workers", stats_.workerStartSeconds);
    line += sandbox;
  }
  messages.report(Severity::Progress, Module::Render, at, line);
}

}  // namespace sandray::render
