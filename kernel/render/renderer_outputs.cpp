// The camera's `output` statements after the render, in order, as mental ray runs them: a
// file output writes the frame buffers as they are at that point, an output shader changes
// them in place (mi_output_image_open, mi_img_*), so "file, shader, file" writes the image
// before and after the shader.
#include <algorithm>
#include <optional>

#include "render/frame_buffers.h"
#include "render/renderer.h"

namespace sandray::render {
namespace {

// The data types an output shader's statement names ("rgba", "+z", "-rgb,z" ...): each
// comma-separated list split, without the interpolation prefixes.
std::vector<std::string> dataTypes(const mi::Statement& s) {
  std::vector<std::string> types;
  for (const mi::Value& v : s.args) {
    if (v.kind != mi::Value::Kind::String) continue;
    for (size_t from = 0; from <= v.text.size();) {
      size_t comma = v.text.find(',', from);
      if (comma == std::string::npos) comma = v.text.size();
      std::string type = withoutInterpolation(v.text.substr(from, comma - from));
      if (!type.empty()) types.push_back(type);
      from = comma + 1;
    }
  }
  return types;
}

}  // namespace

bool RenderOutput::wantsDepth() const {
  if (!shader) return settings.dataType == "z";
  const std::vector<std::string> types = dataTypes(*shader);
  return std::find(types.begin(), types.end(), "z") != types.end();
}

std::vector<RenderOutput> Renderer::outputsOf(const mi::Element& camera) const {
  // The options' premultiply, gamma, dither, desaturate and colorclip, for every file.
  auto withOptions = [&](OutputSettings settings) {
    if (!options_) return settings;
    settings.premultiply = !options_->nopremult;
    settings.gamma = options_->gamma > 0 ? options_->gamma : 1;
    settings.dither = options_->dither != 0;
    settings.desaturate = options_->desaturate != 0;
    settings.colorClip = options_->colorclip == 1   ? OutputSettings::ColorClip::Alpha
                         : options_->colorclip == 2 ? OutputSettings::ColorClip::Raw
                                                    : OutputSettings::ColorClip::Rgb;
    return settings;
  };
  std::vector<RenderOutput> out;
  std::optional<OutputSettings> firstFile;  // for -o: the scene's first file's settings
  int index = 0;
  for (const mi::Statement& s : camera.statements) {
    if (s.keyword != "output") continue;
    RenderOutput o;
    o.index = index++;
    if (!s.shaders.empty()) {
      o.shader = &s;
      out.push_back(o);
      continue;
    }
    // [data type] [file type] file name
    std::vector<std::string> strings;
    for (const mi::Value& v : s.args)
      if (v.kind == mi::Value::Kind::String) strings.push_back(v.text);
    if (strings.size() < 2) continue;
    o.settings.dataType = withoutInterpolation(strings[0]);
    o.settings.path = strings.back();
    if (strings.size() >= 3) o.settings.fileType = strings[1];
    o.settings = withOptions(o.settings);
    if (!firstFile) firstFile = o.settings;
    out.push_back(o);
  }
  // The frame buffers sandray renders, after the output statements (mental ray writes them
  // once output shading is done).
  for (const FrameBuffer& fb : frameBuffersOf(camera)) {
    if (!fb.rendered() || fb.fileName.empty()) continue;
    RenderOutput o;
    o.index = -1;
    o.settings = withOptions(OutputSettings{});
    o.settings.dataType = fb.isDepth() ? "z" : fb.dataType;
    o.settings.path = fb.fileName;
    o.settings.fileType = fb.fileType;
    o.settings.premultiply = o.settings.premultiply && fb.premultiplied;
    if (!firstFile) firstFile = o.settings;
    out.push_back(o);
  }
  if (!overrides_.outputPath.empty()) {
    // The command line's file instead of the scene's, after the output shaders.
    out.erase(std::remove_if(out.begin(), out.end(), [](const RenderOutput& o) { return !o.shader; }), out.end());
    RenderOutput o;
    o.settings = firstFile.value_or(OutputSettings{});
    o.settings.path = overrides_.outputPath;
    o.settings.fileType = overrides_.outputType;
    out.push_back(o);
  }
  return out;
}

bool Renderer::writeOutputs(const std::vector<RenderOutput>& outputs, const db::StoredElement& cameraInstance,
                            const db::StoredElement& options, const SourceLocation& at, Messages& messages) {
  if (std::none_of(outputs.begin(), outputs.end(), [](const RenderOutput& o) { return !o.shader; }))
    messages.warning(Module::Render, at, "the camera has no output statement: the image is not written");
  colorImage_ = miImg_image{image_.pixels.data(), image_.width, image_.height, 4};
  depthImage_ = miImg_image{depth_.pixels.data(), depth_.width, depth_.height, 1};
  bool ok = true;
  for (const RenderOutput& o : outputs) {
    if (o.shader) {
      ok = runOutputShader(o, cameraInstance, options, at, messages) && ok;
      continue;
    }
    std::string error;
    if (!writeImage(o.settings.dataType == "z" ? depth_ : image_, o.settings, error)) {
      messages.error(Module::Image, at, error);
      ok = false;
    } else {
      messages.info(Module::Image, at, "wrote " + o.settings.path);
    }
  }
  colorImage_ = depthImage_ = miImg_image{};
  return ok;
}

bool Renderer::runOutputShader(const RenderOutput& o, const db::StoredElement& cameraInstance,
                               const db::StoredElement& options, const SourceLocation& at, Messages& messages) {
  const mi::Statement& output = *o.shader;
  plugins::BoundList list;
  if (!shaders_.bind(output.shaders, list)) return false;  // the binding said why
  if (shaders_.reachesSandboxed(list)) {
    // A worker of its own runs it on a copy of the frame buffers; a failure leaves them as they were.
    if (sandbox_)
      sandbox_->runOutputShader(*db_, cameraInstance.element.name, options.element.name, o.index, image_,
                                depth_.pixels.empty() ? nullptr : &depth_, output.location, messages);
    else
      messages.warning(Module::Render, output.location,
                       "an output shader of a sandboxed library cannot run without the sandbox: the images are "
                       "written without it");
    return true;
  }
  ++stats_.shaderCalls;
  callOutputShader(shaders_, list, const_cast<miOptions*>(options_), camera_, cameraInstance_,
                   output.location.known() ? output.location : at, messages);
  return true;
}

void callOutputShader(plugins::ShaderHost& shaders, const plugins::BoundList& list, miOptions* options,
                      miCamera* camera, db::Tag cameraInstance, const SourceLocation& at, Messages& messages) {
  miState state{};
  state.type = miRAY_OUTPUT;
  state.options = options;
  state.camera = camera;
  state.camera_inst = cameraInstance;
  miColor unused{0, 0, 0, 0};
  // What an output shader returns says only whether it worked; mental ray goes on either way.
  if (!shaders.run(list, &unused, &state)) messages.warning(Module::Render, at, "an output shader returned failure");
}

miImg_image* Renderer::outputImage(unsigned index) {
  if (index == miRC_IMAGE_RGBA && colorImage_.pixels) return &colorImage_;
  if (index == miRC_IMAGE_Z && depthImage_.pixels) return &depthImage_;
  return nullptr;
}

}  // namespace sandray::render
