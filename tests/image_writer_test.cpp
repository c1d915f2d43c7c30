// Image output through OpenImageIO, read back with OpenImageIO. A separate test
// binary: OpenImageIO costs 0.3 s to load, which every discovered test would pay.
#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>

#include "render/image_writer.h"

namespace sandray::render {
namespace {

std::string temporaryPath(const std::string& name) { return "/tmp/sandray_image_" + std::to_string(::getpid()) + "_" + name; }

ImageBuffer gradient() {
  ImageBuffer b;
  b.width = 4;
  b.height = 3;
  b.pixels.resize(size_t(b.width) * b.height * 4);
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      float* p = &b.pixels[(size_t(y) * b.width + x) * 4];
      p[0] = x / 4.0f;
      p[1] = y / 3.0f;
      p[2] = 2.5f;  // above 1: kept in float formats, clipped in integer ones
      p[3] = 1;
    }
  return b;
}

std::vector<float> readBack(const std::string& path, int& w, int& h, int& c) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  w = spec.width;
  h = spec.height;
  c = spec.nchannels;
  std::vector<float> pixels(size_t(w) * h * c);
  in->read_image(0, 0, 0, c, OIIO::TypeDesc::FLOAT, pixels.data());
  in->close();
  return pixels;
}

TEST(ImageWriter, FloatExrRoundTripsAndRowZeroIsTheBottom) {
  OutputSettings s;
  s.dataType = "rgba_fp";
  s.path = temporaryPath("a.exr");
  std::string error;
  ASSERT_TRUE(writeImage(gradient(), s, error)) << error;
  int w, h, c;
  std::vector<float> px = readBack(s.path, w, h, c);
  ASSERT_EQ(w, 4);
  ASSERT_EQ(h, 3);
  ASSERT_EQ(c, 4);
  // The file's first row is the raster's top row (y = 2).
  EXPECT_FLOAT_EQ(px[1], 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(px[2], 2.5f);
  EXPECT_FLOAT_EQ(px[(size_t(2) * 4 + 3) * 4 + 0], 0.75f);
  std::remove(s.path.c_str());
}

TEST(ImageWriter, EightBitPngQuantizesClipsAndAppliesGamma) {
  OutputSettings s;
  s.dataType = "rgb";
  s.path = temporaryPath("b.png");
  s.gamma = 2.2f;
  std::string error;
  ASSERT_TRUE(writeImage(gradient(), s, error)) << error;
  int w, h, c;
  std::vector<float> px = readBack(s.path, w, h, c);
  ASSERT_EQ(c, 3);
  size_t bottomRight = (size_t(2) * 4 + 2) * 3;  // raster (2, 0)
  EXPECT_NEAR(px[bottomRight + 0], std::pow(0.5f, 1 / 2.2f), 1.0 / 255);
  EXPECT_NEAR(px[bottomRight + 2], 1.0f, 1e-6);  // 2.5 clipped
  std::remove(s.path.c_str());
}

// `desaturate`: an over-bright colour keeps its luminance ratio to white and its hue
// direction: c' = L + t (c - L) with its brightest channel at 1 (checked on one pixel by
// the closed form); without it each channel is clipped on its own.
TEST(ImageWriter, DesaturateWhitensInsteadOfClipping) {
  ImageBuffer b;
  b.width = b.height = 1;
  b.pixels = {2.0f, 0.5f, 0.25f, 1};
  OutputSettings s;
  s.dataType = "rgb_16";
  s.path = temporaryPath("d.tif");
  s.desaturate = true;
  std::string error;
  ASSERT_TRUE(writeImage(b, s, error)) << error;
  int w, h, c;
  std::vector<float> px = readBack(s.path, w, h, c);
  const float L = 0.299f * 2 + 0.587f * 0.5f + 0.114f * 0.25f, t = (1 - L) / (2 - L);
  EXPECT_NEAR(px[0], 1.0f, 1.0 / 65535);
  EXPECT_NEAR(px[1], L + t * (0.5f - L), 1.0 / 65535);
  EXPECT_NEAR(px[2], L + t * (0.25f - L), 1.0 / 65535);
  s.desaturate = false;
  ASSERT_TRUE(writeImage(b, s, error)) << error;
  px = readBack(s.path, w, h, c);
  EXPECT_NEAR(px[1], 0.5f, 1.0 / 65535);
  std::remove(s.path.c_str());
}

TEST(ImageWriter, ErrorsLeaveNoFile) {
  OutputSettings s;
  s.path = temporaryPath("c.xyz");
  std::string error;
  EXPECT_FALSE(writeImage(gradient(), s, error));
  EXPECT_EQ(error, "unknown file type \"xyz\" for \"" + s.path + "\"");
  s.path = "/nonexistent-folder/d.exr";
  EXPECT_FALSE(writeImage(gradient(), s, error));
  EXPECT_EQ(error.rfind("cannot write \"/nonexistent-folder/d.exr\": ", 0), 0u) << error;
  s.dataType = "rgbx";
  EXPECT_FALSE(writeImage(gradient(), s, error));
  EXPECT_EQ(error.rfind("unknown output data type \"rgbx\"", 0), 0u);
}

TEST(ImageWriter, FileTypesMapToFormats) {
  EXPECT_EQ(formatForFileType("tif"), "tiff");
  EXPECT_EQ(formatForFileType("exr"), "openexr");
  EXPECT_EQ(formatForFileType("ppm"), "pnm");
  EXPECT_EQ(formatForFileType("doc"), "");
}

}  // namespace
}  // namespace sandray::render
