// The OpenEXR writer of the image file module (image_files_module.h).
#include "render/image_files_module.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfThreading.h>
#include <half.h>

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "base/huge_page_allocator.h"
#include "render/image_files/half_conversion.h"

namespace sandray::render {
namespace {

// Zip compression is most of a large image's writing time, and OpenEXR compresses scan-line
// blocks in parallel only once its global pool has threads.
void startCompressionThreads() {
  static std::once_flag once;
  std::call_once(once, [] { Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency()))); });
}

// The half samples of an image, every one written by floatsToHalves: a vector would zero them
// all first. In huge pages, for PixelVector's reason (image_writer.h).
struct HalfBuffer {
  explicit HalfBuffer(size_t n) : count(n), data(n ? HugePageAllocator<half>().allocate(n) : nullptr) {}
  ~HalfBuffer() {
    if (data) HugePageAllocator<half>().deallocate(data, count);
  }
  HalfBuffer(const HalfBuffer&) = delete;
  HalfBuffer& operator=(const HalfBuffer&) = delete;
  size_t count;
  half* data;
};

bool writeExr(const EncodedImage& image, const std::string& path, std::string& error) {
  const bool floats = image.type == SampleType::Float;
  const Imf::PixelType pixelType = floats ? Imf::FLOAT : Imf::HALF;
  const size_t count = image.pixels.size();
  if (count != size_t(image.width) * image.height * image.channels || int(image.channelNames.size()) != image.channels) {
    error = "the encoded image does not match its size";
    return false;
  }
  const size_t sampleBytes = floats ? sizeof(float) : sizeof(half);
  const size_t xStride = sampleBytes * image.channels, yStride = xStride * image.width;
  try {
    HalfBuffer halves(floats ? 0 : count);
    if (!floats) floatsToHalves(image.pixels.data(), halves.data, count);
    char* base = floats ? reinterpret_cast<char*>(const_cast<float*>(image.pixels.data()))
                        : reinterpret_cast<char*>(halves.data);
    startCompressionThreads();
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    // OpenImageIO's level (and OpenEXR 3.1's default), which sandray's files had before: level
    // 6 made the benchmark scene's 1920 x 1440 float image 0.3% smaller in about the same time.
    header.zipCompressionLevel() = 4;
    Imf::FrameBuffer frame;
    for (int c = 0; c < image.channels; ++c) {
      const char* name = image.channelNames[c].c_str();
      header.channels().insert(name, Imf::Channel(pixelType));
      frame.insert(name, Imf::Slice(pixelType, base + c * sampleBytes, xStride, yStride));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  return true;
}

}  // namespace
}  // namespace sandray::render

extern "C" SANDRAY_IMAGE_FILES_EXPORT bool sandray_write_exr(const sandray::render::EncodedImage* image,
                                                             const std::string* path, std::string* error) {
  return sandray::render::writeExr(*image, *path, *error);
}
