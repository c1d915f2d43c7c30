// Output shaders' access to the render's frame buffers: mi_output_image_open and the
// mi_img_* pixel calls on the colour (r g b a) and depth buffers. Pixel (0, 0) is the lower
// left. A pixel outside the image reads as zero and is not written; a call on a buffer of
// the other kind (a colour of the depth buffer) says so once and does nothing.

#include "first_time.h"
#include "plugins/output_image.h"
#include "plugins/shader_host.h"
#include "shader.h"

namespace {

// Where pixel (x, y) of `img` starts, or null outside it (or without an image).
float* at(const miImg_image* img, int x, int y) {
  if (!img || !img->pixels || x < 0 || y < 0 || x >= img->width || y >= img->height) return nullptr;
  return img->pixels + (size_t(y) * size_t(img->width) + size_t(x)) * size_t(img->channels);
}

bool holds(const miImg_image* img, int channels, const char* function) {
  if (!img || img->channels == channels) return true;
  if (sandray::api::firstTime(function))
    mi_warning("%s on a %s frame buffer: it holds %s; the call does nothing", function,
               img->channels == 4 ? "colour" : "depth", img->channels == 4 ? "colours" : "one value a pixel");
  return false;
}

// The value of pixel (x, y) of a one-value-a-pixel buffer.
void putValue(miImg_image* img, float value, int x, int y, const char* function) {
  if (!holds(img, 1, function)) return;
  if (float* p = at(img, x, y)) *p = value;
}
void getValue(const miImg_image* img, float* value, int x, int y, const char* function) {
  if (!value) return;
  *value = 0;
  if (!holds(img, 1, function)) return;
  if (const float* p = at(img, x, y)) *value = *p;
}

}  // namespace

extern "C" {

miImg_image* mi_output_image_open(miState* state, miUint idx) {
  (void)state;
  sandray::plugins::ShaderHost* host = sandray::plugins::ShaderHost::active();
  sandray::plugins::RenderServices* services = host ? host->renderServices() : nullptr;
  miImg_image* img = services ? services->outputImage(idx) : nullptr;
  if (!img && sandray::api::firstTime("mi_output_image_open"))
    mi_warning("mi_output_image_open: frame buffer %u is not rendered (sandray renders the colour buffer, %d, and the "
               "depth buffer, %d, when an output asks for z); the call returns null",
               idx, miRC_IMAGE_RGBA, miRC_IMAGE_Z);
  return img;
}

void mi_output_image_close(miState* state, miUint idx) {
  (void)state;
  (void)idx;  // the buffers stay the renderer's: nothing to release
}

int mi_img_get_width(const miImg_image* img) { return img ? img->width : 0; }
int mi_img_get_height(const miImg_image* img) { return img ? img->height : 0; }

void mi_img_put_color(miImg_image* img, const miColor* c, int x, int y) {
  if (!c || !holds(img, 4, "mi_img_put_color")) return;
  if (float* p = at(img, x, y)) p[0] = c->r, p[1] = c->g, p[2] = c->b, p[3] = c->a;
}

void mi_img_get_color(const miImg_image* img, miColor* c, int x, int y) {
  if (!c) return;
  *c = miColor{0, 0, 0, 0};
  if (!holds(img, 4, "mi_img_get_color")) return;
  if (const float* p = at(img, x, y)) *c = miColor{p[0], p[1], p[2], p[3]};
}

// Depth and scalar images are one value a pixel.
void mi_img_put_depth(miImg_image* img, float d, int x, int y) { putValue(img, d, x, y, "mi_img_put_depth"); }
void mi_img_get_depth(const miImg_image* img, float* d, int x, int y) { getValue(img, d, x, y, "mi_img_get_depth"); }
void mi_img_put_scalar(miImg_image* img, float s, int x, int y) { putValue(img, s, x, y, "mi_img_put_scalar"); }
void mi_img_get_scalar(const miImg_image* img, float* s, int x, int y) { getValue(img, s, x, y, "mi_img_get_scalar"); }

}  // extern "C"
