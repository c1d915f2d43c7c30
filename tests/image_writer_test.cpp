// Image output through the image file (OpenEXR, PNG) and OpenImageIO modules, read back with OpenImageIO. A
// separate test binary: OpenImageIO costs 0.3 s to load, which every discovered test would pay.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <half.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>

#include "render/image_encoding.h"
#include "render/image_files_module.h"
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
  for (const char* path : {"/nonexistent-folder/d.exr", "/nonexistent-folder/d.png"}) {
    s.path = path;
    EXPECT_FALSE(writeImage(gradient(), s, error));
    EXPECT_EQ(error.rfind("cannot write \"" + s.path + "\": ", 0), 0u) << error;
    EXPECT_GT(error.size(), s.path.size() + 17) << "no reason given: " << error;
  }
  s.dataType = "rgbx";
  EXPECT_FALSE(writeImage(gradient(), s, error));
  EXPECT_EQ(error.rfind("unknown output data type \"rgbx\"", 0), 0u);
  // mental ray's frame buffers that are not rendered yet say so.
  s.path = temporaryPath("n.exr");
  s.dataType = "n";
  EXPECT_FALSE(writeImage(gradient(), s, error));
  EXPECT_EQ(error.rfind("output data type \"n\" is not built yet (sandray writes rgb, ", 0), 0u) << error;
  s.dataType = "z";  // a colour image is no depth buffer
  EXPECT_FALSE(writeImage(gradient(), s, error));
  EXPECT_EQ(error, "output data type z needs a depth buffer");
  EXPECT_NE(access(s.path.c_str(), F_OK), 0);
}

// A target the written file cannot replace (a folder) is an error that names why, and the
// temporary file beside it is removed.
TEST(ImageWriter, ATargetThatCannotBeReplacedLeavesNoTemporaryFile) {
  OutputSettings s;
  s.path = temporaryPath("folder.exr");
  ASSERT_EQ(mkdir(s.path.c_str(), 0700), 0);
  std::string error;
  EXPECT_FALSE(writeImage(gradient(), s, error));
  EXPECT_EQ(error.rfind("cannot write \"" + s.path + "\": cannot rename the temporary file into place: ", 0), 0u) << error;
  const std::string folder = s.path.substr(0, s.path.rfind('/') + 1), name = s.path.substr(folder.size());
  const std::string temporary = folder + "." + name + ".tmp" + std::to_string(::getpid()) + ".exr";
  EXPECT_NE(access(temporary.c_str(), F_OK), 0);
  rmdir(s.path.c_str());
}

// `a`, `a_16`, `a_h`, `a_fp`: the colour image's alpha alone, one channel named A.
TEST(ImageWriter, AlphaTypesWriteTheAlphaChannelAlone) {
  ImageBuffer b = gradient();
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) b.pixels[(size_t(y) * b.width + x) * 4 + 3] = 0.25f * x + (y == 0 ? 0.5f : 0.0f);
  for (const char* type : {"a", "a_16", "a_h", "a_fp"}) {
    OutputSettings s;
    s.dataType = type;
    s.path = temporaryPath(std::string(type) + ".exr");
    s.gamma = 2.2f;  // for colour only
    std::string error;
    ASSERT_TRUE(writeImage(b, s, error)) << type << ": " << error;
    int w, h, c;
    std::vector<float> px = readBack(s.path, w, h, c);
    ASSERT_EQ(c, 1) << type;
    auto in = OIIO::ImageInput::open(s.path);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().channelnames[0], "A") << type;
    in->close();
    const double step = std::string(type) == "a" ? 1.0 / 255 : std::string(type) == "a_16" ? 1.0 / 65535 : 1e-3;
    // File row 2 is raster row 0 (alpha 0.5 more); the bottom-right pixel's 1.25 clips in integer types only.
    EXPECT_NEAR(px[size_t(2) * 4 + 1], 0.75f, step) << type;
    EXPECT_NEAR(px[size_t(2) * 4 + 3], std::string(type) == "a" || std::string(type) == "a_16" ? 1.0f : 1.25f, step)
        << type;
    EXPECT_NEAR(px[2], 0.5f, step) << type;
    std::remove(s.path.c_str());
  }
}

// OpenEXR has no 8- or 16-bit integers: those types and the half ones are stored as half,
// the float ones and depth as float, under the channel names the data type gives.
TEST(ImageWriter, ExrStoresEachDataTypeAsHalfOrFloat) {
  struct Case {
    const char* type;
    OIIO::TypeDesc::BASETYPE stored;
    std::vector<std::string> channels;
  };
  const Case cases[] = {{"rgba", OIIO::TypeDesc::HALF, {"R", "G", "B", "A"}},
                        {"rgb_16", OIIO::TypeDesc::HALF, {"R", "G", "B"}},
                        {"rgba_h", OIIO::TypeDesc::HALF, {"R", "G", "B", "A"}},
                        {"rgb_fp", OIIO::TypeDesc::FLOAT, {"R", "G", "B"}},
                        {"a_h", OIIO::TypeDesc::HALF, {"A"}},
                        {"z", OIIO::TypeDesc::FLOAT, {"Z"}}};
  for (const Case& c : cases) {
    ImageBuffer b = gradient();
    if (std::string(c.type) == "z") {
      b.channels = 1;
      b.pixels.assign(size_t(b.width) * b.height, 0.0f);
      for (size_t i = 0; i < b.pixels.size(); ++i) b.pixels[i] = 1000.0f + float(i) / 3;
    }
    OutputSettings s;
    s.dataType = c.type;
    s.path = temporaryPath(std::string(c.type) + "_types.exr");
    std::string error;
    ASSERT_TRUE(writeImage(b, s, error)) << c.type << ": " << error;
    auto in = OIIO::ImageInput::open(s.path);
    ASSERT_TRUE(in) << c.type;
    EXPECT_EQ(in->spec().format.basetype, c.stored) << c.type;
    EXPECT_EQ(in->spec().channelnames, c.channels) << c.type;
    EXPECT_EQ(in->spec().get_string_attribute("compression"), "zip") << c.type;
    std::vector<float> px(size_t(b.width) * b.height * c.channels.size());
    ASSERT_TRUE(in->read_image(0, 0, 0, int(c.channels.size()), OIIO::TypeDesc::FLOAT, px.data())) << c.type;
    in->close();
    // The file's top-left pixel is raster (0, 2).
    if (std::string(c.type) == "z") {
      EXPECT_FLOAT_EQ(px[0], 1000.0f + 8.0f / 3) << c.type;
    } else if (c.channels.size() > 1) {
      const double step = c.stored == OIIO::TypeDesc::FLOAT ? 0 : 1e-3;
      EXPECT_NEAR(px[1], 2.0f / 3.0f, step) << c.type;
      EXPECT_NEAR(px[2], std::string(c.type) == "rgb_16" || std::string(c.type) == "rgba" ? 1.0f : 2.5f, step)
          << c.type;  // clipped in the integer types only
    }
    std::remove(s.path.c_str());
  }
}

// PNG holds unpremultiplied colour: premultiplied colour is divided by alpha before it is
// rounded (read back here as stored, without OpenImageIO's re-premultiplication), and 16-bit
// samples keep their precision (PNG's byte order is big-endian).
TEST(ImageWriter, PngStoresUnpremultipliedColourAndSixteenBits) {
  ImageBuffer b = gradient();
  float* bottomLeft = &b.pixels[0];
  bottomLeft[0] = 0.25f, bottomLeft[1] = 0.1f, bottomLeft[2] = 0.0f, bottomLeft[3] = 0.5f;
  // At a low alpha, dividing after rounding would be off by many levels (0.002 / 0.02 rounded
  // first: 1/255 / 5/255 = 0.2, not 0.1).
  float* faint = &b.pixels[size_t(2) * 4];  // raster (2, 0)
  faint[0] = 0.002f, faint[1] = 0.0f, faint[2] = 0.0f, faint[3] = 0.02f;
  for (const char* type : {"rgba", "rgba_16"}) {
    OutputSettings s;
    s.dataType = type;
    s.path = temporaryPath(std::string(type) + "_straight.png");
    std::string error;
    ASSERT_TRUE(writeImage(b, s, error)) << type << ": " << error;
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(s.path, &config);
    ASSERT_TRUE(in) << type;
    const bool sixteen = std::string(type) == "rgba_16";
    EXPECT_EQ(in->spec().format.basetype, sixteen ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8) << type;
    std::vector<float> px(size_t(b.width) * b.height * 4);
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data())) << type;
    in->close();
    const double step = (sixteen ? 0.5 / 65535 : 0.5 / 255) + 1e-6;  // rounding to the nearest level
    const float* stored = &px[size_t(2) * 4 * 4];  // the file's last row is raster row 0
    EXPECT_NEAR(stored[0], 0.5, step) << type;
    EXPECT_NEAR(stored[1], 0.2, step) << type;
    EXPECT_NEAR(stored[3], 0.5, step) << type;
    EXPECT_NEAR(px[size_t(2) * 4 * 4 + 4], 0.25, step) << type;  // raster (1, 0), opaque: x / 4
    EXPECT_NEAR(px[size_t(2) * 4 * 4 + 8], 0.1, step) << type;   // raster (2, 0), faint
    std::remove(s.path.c_str());
  }
}

// A PNG that cannot be written in full says why (here the device is full), where libpng
// alone would say only "Write Error".
TEST(ImageWriter, APngWriteThatFailsSaysWhy) {
  EncodedImage e;
  std::string error;
  OutputSettings s;
  ASSERT_TRUE(encodeImage(gradient(), s, e, error)) << error;
  const ImageFilesModule* files = imageFilesModule(error);
  ASSERT_TRUE(files) << error;
  const std::string full = "/dev/full";
  if (access(full.c_str(), W_OK) != 0) GTEST_SKIP() << "no /dev/full";
  EXPECT_FALSE(files->writePng(&e, &full, &error));
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
}

// Half channels hold exactly Imath's conversion of each value (the writer converts eight at a
// time where the processor can): rounding to nearest even (ties both ways), denormals, overflow
// to infinity, infinities, a quiet NaN and the sign of zero.
TEST(ImageWriter, HalfExrHoldsImathsConversionOfEveryValue) {
  const float specials[] = {0.0f, -0.0f, 1.0f / 3, -2.5f, 65504.0f, 65519.0f, 65520.0f, 1e-7f, 6.0e-8f, 3.0e-8f,
                            1.00048828125f, 1.000732421875f, 1.00146484375f, std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(), 1e30f};
  ImageBuffer b;
  b.width = 7;  // 28 values: more than the eight a conversion step takes, and not a multiple of it
  b.height = 1;
  for (int i = 0; i < b.width * 4; ++i) b.pixels.push_back(specials[i % std::size(specials)] * (i < 16 ? 1.0f : 0.75f));
  OutputSettings s;
  s.dataType = "rgba_h";
  s.path = temporaryPath("halves.exr");
  std::string error;
  ASSERT_TRUE(writeImage(b, s, error)) << error;
  auto in = OIIO::ImageInput::open(s.path);
  ASSERT_TRUE(in);
  std::vector<half> stored(b.pixels.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::HALF, stored.data()));
  in->close();
  for (size_t i = 0; i < stored.size(); ++i)
    EXPECT_EQ(stored[i].bits(), half(b.pixels[i]).bits()) << "value " << i << ": " << b.pixels[i];
  std::remove(s.path.c_str());
}

// What every writer is handed: the data type's channels, names and sample type, rows from
// the top, premultiplication as the options say.
TEST(ImageWriter, EncodingPicksChannelsAndFlipsRows) {
  OutputSettings s;
  s.dataType = "rgb_16";
  s.premultiply = false;
  EncodedImage e;
  std::string error;
  ImageBuffer b = gradient();
  b.pixels[1] = 0.2f;  // raster (0, 0): alpha 0.5, colour (0, 0.2, 2.5) premultiplied
  b.pixels[3] = 0.5f;
  ASSERT_TRUE(encodeImage(b, s, e, error)) << error;
  EXPECT_EQ(e.channels, 3);
  EXPECT_EQ(e.type, SampleType::UInt16);
  EXPECT_EQ(e.channelNames, (std::vector<std::string>{"R", "G", "B"}));
  EXPECT_EQ(e.alphaChannel, -1);
  EXPECT_FALSE(e.associatedAlpha);
  ASSERT_EQ(e.pixels.size(), size_t(4 * 3 * 3));
  const float* bottomLeft = &e.pixels[size_t(2) * 4 * 3];
  EXPECT_FLOAT_EQ(bottomLeft[1], 0.4f);  // 0.2 / 0.5 un-premultiplied
  EXPECT_FLOAT_EQ(bottomLeft[2], 1.0f);  // 2.5 / 0.5, then clipped
  s.dataType = "a_fp";
  ASSERT_TRUE(encodeImage(b, s, e, error)) << error;
  EXPECT_EQ(e.channelNames, (std::vector<std::string>{"A"}));
  EXPECT_EQ(e.alphaChannel, 0);
  EXPECT_FLOAT_EQ(e.pixels[size_t(2) * 4], 0.5f);
  b.pixels.pop_back();
  EXPECT_FALSE(encodeImage(b, s, e, error));
  EXPECT_EQ(error, "the image buffer does not match its size");
}

TEST(ImageWriter, FileTypesMapToFormats) {
  EXPECT_EQ(formatForFileType("tif"), "tiff");
  EXPECT_EQ(formatForFileType("exr"), "openexr");
  EXPECT_EQ(formatForFileType("ppm"), "pnm");
  EXPECT_EQ(formatForFileType("doc"), "");
}

}  // namespace
}  // namespace sandray::render
