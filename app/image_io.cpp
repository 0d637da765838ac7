#include "app/image_io.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "app/atomic_file.h"
#include "base/check.h"
#include "base/file_extension.h"
#include "mesh/input_limits.h"
#include "render/film.h"

namespace oc {

void write_png_rgba(const std::string& path, const uint8_t* rgba, int width, int height) {
  // Encoded in memory (stb's file writer ignores write errors), then written atomically.
  std::vector<unsigned char> png;
  auto append = [](void* ctx, void* data, int size) {
    auto* out = static_cast<std::vector<unsigned char>*>(ctx);
    out->insert(out->end(), static_cast<unsigned char*>(data),
                static_cast<unsigned char*>(data) + size);
  };
  if (!stbi_write_png_to_func(append, &png, width, height, 4, rgba, width * 4))
    throw Error(printable_path(path) + ": PNG encoding failed");
  write_file_atomic(path, png.data(), png.size());
}

void write_pfm(const std::string& path, const std::vector<float>& rgb, int width, int height) {
  AtomicFile f(path);
  char header[64];
  const int n = std::snprintf(header, sizeof header, "PF\n%d %d\n-1.0\n", width, height);
  f.write(header, size_t(n));
  for (int j = height - 1; j >= 0; --j)
    f.write(rgb.data() + size_t(j) * size_t(width) * 3, sizeof(float) * size_t(width) * 3);
  f.commit();
}

namespace {

// Opens a PFM through the input layer (a regular file only: a FIFO or /dev/zero is refused at
// once) and reads its header: sizes checked, the pixels' bytes there before any allocation.
// Leaves the stream at the first pixel; big_endian from the scale's sign.
std::unique_ptr<FILE, int (*)(FILE*)> open_pfm(const std::string& path, int& width, int& height,
                                               bool& big_endian) {
  const std::string name = printable_path(path);
  uint64_t size = 0;
  const int fd = open_regular_file(path, &size);
  std::unique_ptr<FILE, int (*)(FILE*)> f(::fdopen(fd, "rb"), &std::fclose);
  if (!f) {
    ::close(fd);
    throw Error(name + ": cannot open");
  }
  char magic[3] = {0, 0, 0};
  double scale = 0.0;
  if (std::fscanf(f.get(), "%2s %d %d %lf", magic, &width, &height, &scale) != 4 ||
      std::strcmp(magic, "PF") != 0 || width < 1 || height < 1 || width > 65536 || height > 65536 ||
      !std::isfinite(scale) || scale == 0.0)
    throw Error(name + ": not a colour PFM");
  std::fgetc(f.get());  // the single whitespace after the scale
  const long data = std::ftell(f.get());
  if (data < 0 || size < uint64_t(data) ||
      size - uint64_t(data) < uint64_t(width) * uint64_t(height) * 3u * sizeof(float))
    throw Error(name + ": truncated PFM");
  big_endian = scale > 0.0;
  return f;
}

}  // namespace

void read_pfm_size(const std::string& path, int& width, int& height) {
  bool big_endian = false;
  open_pfm(path, width, height, big_endian);
}

std::vector<float> read_pfm(const std::string& path, int& width, int& height) {
  bool big_endian = false;
  auto f = open_pfm(path, width, height, big_endian);
  std::vector<float> rgb(size_t(width) * size_t(height) * 3);
  for (int j = height - 1; j >= 0; --j)
    if (std::fread(rgb.data() + size_t(j) * size_t(width) * 3, sizeof(float), size_t(width) * 3,
                   f.get()) != size_t(width) * 3)
      throw Error(printable_path(path) + ": truncated PFM");
  if (big_endian) {
    for (float& v : rgb) {
      uint32_t u;
      std::memcpy(&u, &v, 4);
      u = __builtin_bswap32(u);
      std::memcpy(&v, &u, 4);
    }
  }
  return rgb;
}

std::vector<uint8_t> linear_to_srgb8(const std::vector<float>& rgb, float scale) {
  const size_t n = rgb.size() / 3;
  std::vector<uint8_t> out(n * 4);
  for (size_t p = 0; p < n; ++p) {
    for (int c = 0; c < 3; ++c)
      out[4 * p + c] = uint8_t(srgb_encode(rgb[3 * p + c] * scale) * 255.0f + 0.5f);
    out[4 * p + 3] = 255;
  }
  return out;
}

double relative_mse(const std::vector<float>& x, const std::vector<float>& ref) {
  OC_CHECK_EQ(x.size(), ref.size());
  double s = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double d = double(x[i]) - double(ref[i]);
    s += d * d / (double(ref[i]) * double(ref[i]) + 0.01);
  }
  return x.empty() ? 0.0 : s / double(x.size());
}

ImageFormat image_format_of(const std::string& path) {
  if (has_extension(path, ".png")) return ImageFormat::Png;
  if (has_extension(path, ".pfm")) return ImageFormat::Pfm;
  if (has_extension(path, ".exr")) return ImageFormat::Exr;
  return ImageFormat::Unknown;
}

bool is_linear_image(ImageFormat f) {
  return f == ImageFormat::Pfm || f == ImageFormat::Exr;
}

void write_image(const std::string& path, const std::vector<float>& rgb, int width, int height,
                 float png_scale) {
  switch (image_format_of(path)) {
    case ImageFormat::Png: {
      const auto rgba = linear_to_srgb8(rgb, png_scale);
      write_png_rgba(path, rgba.data(), width, height);
      break;
    }
    case ImageFormat::Pfm:
      write_pfm(path, rgb, width, height);
      break;
    case ImageFormat::Exr:
      write_exr(path, rgb, width, height);
      break;
    default:
      throw Error(printable_path(path) + ": unsupported image format (use .png, .pfm or .exr)");
  }
}

void read_image_size(const std::string& path, int& width, int& height) {
  switch (image_format_of(path)) {
    case ImageFormat::Pfm:
      return read_pfm_size(path, width, height);
    case ImageFormat::Exr:
      return read_exr_size(path, width, height);
    default:
      throw Error(printable_path(path) + ": unsupported image format (use .pfm or .exr)");
  }
}

std::vector<float> read_image(const std::string& path, int& width, int& height) {
  switch (image_format_of(path)) {
    case ImageFormat::Pfm:
      return read_pfm(path, width, height);
    case ImageFormat::Exr:
      return read_exr(path, width, height);
    case ImageFormat::Png:
      throw Error(printable_path(path) +
                  ": a PNG is tone-mapped 8-bit and cannot be read back as linear values (use "
                  ".pfm or .exr)");
    default:
      throw Error(printable_path(path) + ": unsupported image format (use .pfm or .exr)");
  }
}

float png_scale_for(Aov aov, float exposure, const std::vector<float>& rgb) {
  if (aov == Aov::Count || aov == Aov::OpticalDepth) {
    const float m = rgb.empty() ? 0.0f : *std::max_element(rgb.begin(), rgb.end());
    return m > 0.0f ? 1.0f / m : 1.0f;
  }
  if (aov == Aov::Transmittance) return 1.0f;
  return exposure;
}

}  // namespace oc
