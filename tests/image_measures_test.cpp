// The image helpers of scripts/bench accuracy (bench/accuracy/image_measures.h) that its
// anti-aliasing reference is made with: block averages and writing an image back.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "image_measures.h"

namespace sandray::accuracy {
namespace {

Image ramp(int width, int height, int channels) {
  Image image{width, height, channels, {}};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < channels; ++c) image.pixels.push_back(float(x + 10 * y + 100 * c));
  return image;
}

TEST(ImageMeasures, AverageBlocksAveragesEachChannelOverItsBlock) {
  Image half = averageBlocks(ramp(4, 6, 2), 2);
  ASSERT_EQ(half.width, 2);
  ASSERT_EQ(half.height, 3);
  ASSERT_EQ(half.channels, 2);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 2; ++x) {
      // The block's x are 2x and 2x+1, its y 2y and 2y+1: the mean adds 0.5 and 5.
      EXPECT_FLOAT_EQ(half.at(x, y)[0], float(2 * x + 0.5 + 10 * (2 * y) + 5));
      EXPECT_FLOAT_EQ(half.at(x, y)[1], float(2 * x + 0.5 + 10 * (2 * y) + 5 + 100));
    }
  Image same = averageBlocks(ramp(3, 2, 1), 1);
  EXPECT_EQ(same.pixels, ramp(3, 2, 1).pixels);
}

TEST(ImageMeasures, AverageBlocksRefusesASizeThatIsNotAMultiple) {
  EXPECT_THROW(averageBlocks(ramp(5, 4, 1), 2), std::invalid_argument);
  EXPECT_THROW(averageBlocks(ramp(4, 3, 1), 2), std::invalid_argument);
  EXPECT_THROW(averageBlocks(ramp(4, 4, 1), 0), std::invalid_argument);
}

TEST(ImageMeasures, AWrittenImageReadsBackExactly) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("image_measures_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  Image image = ramp(5, 3, 4);
  image.pixels[7] = 0.123456789f;
  std::string error;
  ASSERT_TRUE(writeImage(image, (dir / "a.exr").string(), &error)) << error;
  Image back = readImage((dir / "a.exr").string(), &error);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.channels, 4);
  EXPECT_EQ(back.pixels, image.pixels);
  Difference same = difference((dir / "a.exr").string(), (dir / "a.exr").string());
  EXPECT_TRUE(same.comparable);
  EXPECT_EQ(same.rmse, 0);
  Image other = image;
  other.pixels[0] += 3;  // red of the first pixel: one of 15 pixels' 45 r, g and b
  ASSERT_TRUE(writeImage(other, (dir / "b.exr").string(), &error)) << error;
  Difference d = difference((dir / "b.exr").string(), (dir / "a.exr").string());
  EXPECT_TRUE(d.comparable);
  EXPECT_NEAR(d.rmse, std::sqrt(9.0 / 45), 1e-6);
  EXPECT_FLOAT_EQ(float(d.maxError), 3);
  EXPECT_FALSE(difference((dir / "b.exr").string(), (dir / "missing.exr").string()).comparable);
  EXPECT_FALSE(writeImage(image, (dir / "missing" / "a.exr").string(), &error));
  EXPECT_FALSE(error.empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sandray::accuracy
