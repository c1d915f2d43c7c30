// What mi_output_image_open gives an output shader: one of the render's frame buffers as
// the renderer holds it (float values, row 0 at the bottom), to read and change in place.
// Opaque to shaders: shader.h only declares the struct.
#pragma once

struct miImg_image {
  float* pixels = nullptr;
  int width = 0, height = 0;
  int channels = 0;  // 4: r g b a (miRC_IMAGE_RGBA), 1: depth (miRC_IMAGE_Z)
};
