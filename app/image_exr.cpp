// OpenEXR output: linear RGB as 32-bit float channels R, G, B (unclamped, no tone map), rows top
// to bottom as OpenEXR stores them, ZIP compression. Encoded in memory, then written atomically.
// Without OpenEXR at build time both functions throw "this build has no OpenEXR".
#include "app/image_io.h"
#include "base/check.h"
#include "mesh/input_limits.h"

#if defined(OC_HAVE_OPENEXR)
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <unistd.h>

#include <cstring>
#include <exception>
#include <memory>

#include "app/atomic_file.h"
#endif

namespace oc {

#if defined(OC_HAVE_OPENEXR)
namespace {

class MemoryStream final : public Imf::OStream {
 public:
  MemoryStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    if (pos_ + size_t(n) > data_.size()) data_.resize(pos_ + size_t(n));
    std::memcpy(data_.data() + pos_, c, size_t(n));
    pos_ += size_t(n);
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = size_t(pos); }
  const std::vector<char>& data() const { return data_; }

 private:
  std::vector<char> data_;
  size_t pos_ = 0;
};

Imf::FrameBuffer rgb_slices(float* rgb, int width) {
  Imf::FrameBuffer fb;
  const size_t xs = 3 * sizeof(float), ys = xs * size_t(width);
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c)
    fb.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb + c), xs, ys));
  return fb;
}

}  // namespace

bool have_openexr() {
  return true;
}

void write_exr(const std::string& path, const std::vector<float>& rgb, int width, int height) {
  OC_CHECK_EQ(rgb.size(), size_t(width) * size_t(height) * 3);
  MemoryStream out;
  try {
    Imf::Header header(width, height);
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(out, header);
    std::vector<float> copy = rgb;  // the slices take a non-const pointer
    file.setFrameBuffer(rgb_slices(copy.data(), width));
    file.writePixels(height);
  } catch (const std::exception& e) {
    throw Error(printable_path(path) + ": OpenEXR encoding failed: " + e.what());
  }
  write_file_atomic(path, out.data().data(), out.data().size());
}

namespace {

// An EXR through the input layer (a regular file only), its data window's size checked before
// anything is allocated; the caller reads on from `file`. Throws oc::Error.
Imath::Box2i open_exr(const std::string& path, std::unique_ptr<Imf::InputFile>& file, int& width,
                      int& height) {
  uint64_t size = 0;
  ::close(open_regular_file(path, &size));
  try {
    file = std::make_unique<Imf::InputFile>(path.c_str());
  } catch (const std::exception& e) {
    throw Error(printable_path(path) + ": cannot read OpenEXR: " + e.what());
  }
  const Imath::Box2i dw = file->header().dataWindow();
  const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
  if (w < 1 || h < 1 || w > 65536 || h > 65536)
    throw Error(printable_path(path) + ": OpenEXR data window of " + std::to_string(w) + "x" +
                std::to_string(h) + " pixels (at most 65536 a side)");
  width = int(w);
  height = int(h);
  return dw;
}

}  // namespace

void read_exr_size(const std::string& path, int& width, int& height) {
  std::unique_ptr<Imf::InputFile> file;
  open_exr(path, file, width, height);
}

std::vector<float> read_exr(const std::string& path, int& width, int& height) {
  std::unique_ptr<Imf::InputFile> f;
  const Imath::Box2i dw = open_exr(path, f, width, height);  // one header read
  try {
    Imf::InputFile& file = *f;
    std::vector<float> rgb(size_t(width) * size_t(height) * 3);
    // The slices are addressed from the data window's origin.
    float* base = rgb.data() - 3 * (size_t(dw.min.x) + size_t(dw.min.y) * size_t(width));
    file.setFrameBuffer(rgb_slices(base, width));
    file.readPixels(dw.min.y, dw.max.y);
    return rgb;
  } catch (const std::exception& e) {
    throw Error(printable_path(path) + ": cannot read OpenEXR: " + e.what());
  }
}

#else

bool have_openexr() {
  return false;
}

void write_exr(const std::string& path, const std::vector<float>&, int, int) {
  throw Error(printable_path(path) +
              ": this build has no OpenEXR (install libopenexr-dev and "
              "rebuild), use .pfm for linear output");
}

void read_exr_size(const std::string& path, int&, int&) {
  throw Error(printable_path(path) + ": this build has no OpenEXR");
}

std::vector<float> read_exr(const std::string& path, int&, int&) {
  throw Error(printable_path(path) + ": this build has no OpenEXR");
}

#endif

}  // namespace oc
