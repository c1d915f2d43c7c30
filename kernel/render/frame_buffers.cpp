#include "render/frame_buffers.h"

namespace sandray::render {
namespace {

bool on(const mi::Value& v) {
  if (v.kind == mi::Value::Kind::Boolean) return v.boolean;
  if (v.isNumber()) return v.number != 0;
  return v.text == "on" || v.text == "true";
}

// One `framebuffer "name" attribute value ...` statement onto its buffer.
void apply(const mi::Statement& s, FrameBuffer& fb) {
  for (size_t k = 1; k + 1 < s.args.size(); k += 2) {
    const std::string& attribute = s.args[k].text;
    const mi::Value& value = s.args[k + 1];
    if (attribute == "datatype") {
      fb.dataType = value.text;
      if (!fb.dataType.empty() && (fb.dataType[0] == '+' || fb.dataType[0] == '-')) fb.dataType.erase(0, 1);
    } else if (attribute == "filename") {
      fb.fileName = value.text;
    } else if (attribute == "filetype") {
      fb.fileType = value.text;
    } else if (attribute == "primary") {
      fb.primary = on(value);
    } else if (attribute == "user") {
      fb.user = on(value);
    } else if (attribute == "premultiplied") {
      fb.premultiplied = on(value);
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
