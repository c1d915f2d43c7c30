// A camera's `framebuffer` statements (mental ray 3.10 and later): each names a buffer and
// sets some of its attributes; a later statement of the same name changes the same buffer.
// sandray renders two of them: the primary buffer (`primary on`), which is the colour image,
// and a depth buffer (`datatype "z"`, not `user`). Both are written after the output
// statements when they have a `filename`, like a file output of their data type (the file
// type from `filetype`, else from the file name). User buffers, which shaders fill through
// mi_fb_put, and the other data types are not rendered yet (unbuilt_features.h says so).
#pragma once

#include <string>
#include <vector>

#include "mi/scene_ast.h"

namespace sandray::render {

struct FrameBuffer {
  std::string name;
  std::string dataType = "rgba";
  std::string fileName, fileType;
  bool primary = false;
  bool user = false;
  bool premultiplied = true;
  SourceLocation at;  // its first statement

  bool isDepth() const { return !user && dataType == "z"; }
  bool rendered() const { return primary || isDepth(); }
};

// The camera's frame buffers in the order their names first appear.
std::vector<FrameBuffer> frameBuffersOf(const mi::Element& camera);

}  // namespace sandray::render
