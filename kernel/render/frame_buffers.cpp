#include "render/frame_buffers.h"

#include "render/image_writer.h"

namespace sandray::render {
namespace {

// One `framebuffer "name" attribute value ...` statement onto its buffer.
void apply(const mi::Statement& s, FrameBuffer& fb) {
  for (size_t k = 1; k + 1 < s.args.size(); k += 2) {
    const std::string& attribute = s.args[k].text;
    const mi::Value& value = s.args[k + 1];
    if (attribute == "datatype") {
      fb.dataType = withoutInterpolation(value.text);
    } else if (attribute == "filename") {
      fb.fileName = value.text;
    } else if (attribute == "filetype") {
      fb.fileType = value.text;
    } else if (attribute == "primary") {
      fb.primary = mi::switchesOn(value);
    } else if (attribute == "user") {
      fb.user = mi::switchesOn(value);
    } else if (attribute == "premultiplied") {
      fb.premultiplied = mi::switchesOn(value);
    }
  }
}

}  // namespace

std::vector<FrameBuffer> frameBuffersOf(const mi::Element& camera) {
  std::vector<FrameBuffer> buffers;
  for (const mi::Statement& s : camera.statements) {
    if (s.keyword != "framebuffer" || s.args.empty()) continue;
    const std::string& name = s.args[0].text;
    FrameBuffer* fb = nullptr;
    for (FrameBuffer& b : buffers)
      if (b.name == name) fb = &b;
    if (!fb) {
      buffers.emplace_back();
      fb = &buffers.back();
      fb->name = name;
      fb->at = s.location;
    }
    apply(s, *fb);
  }
  return buffers;
}

}  // namespace sandray::render
