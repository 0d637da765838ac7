// Image files. Pixels are RGB floats or RGBA8, rows top to bottom in memory (host).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/scene.h"

namespace oc {

// 8-bit PNG from RGBA8 (alpha written as is).
void write_png_rgba(const std::string& path, const uint8_t* rgba, int width, int height);
// Linear RGB floats to a PFM ("PF", little endian, rows bottom to top as the format says).
void write_pfm(const std::string& path, const std::vector<float>& rgb, int width, int height);
// Reads a colour PFM back (rows returned top to bottom). Throws oc::Error.
std::vector<float> read_pfm(const std::string& path, int& width, int& height);
// The size of a PFM from its header (its pixels' bytes checked to be there), nothing allocated.
void read_pfm_size(const std::string& path, int& width, int& height);
// Linear RGB floats to OpenEXR (float R, G, B channels, unclamped; app/image_exr.cpp). Throws
// oc::Error, also "this build has no OpenEXR" where it was not found at build time.
void write_exr(const std::string& path, const std::vector<float>& rgb, int width, int height);
// Reads R, G, B of an OpenEXR file as floats, rows top to bottom (tests). Throws oc::Error.
std::vector<float> read_exr(const std::string& path, int& width, int& height);
void read_exr_size(const std::string& path, int& width, int& height);  // from its header
bool have_openexr();  // whether this build writes .exr
// Linear RGB to sRGB-encoded RGBA8 (values clamped to [0, 1] after multiplying by scale).
std::vector<uint8_t> linear_to_srgb8(const std::vector<float>& rgb, float scale);
// The error measure of docs/method.md, section 6: mean over pixels and channels of
// (x - ref)^2 / (ref^2 + 0.01), x and ref of equal size (linear RGB floats).
double relative_mse(const std::vector<float>& x, const std::vector<float>& ref);
// The image format a path names, by its extension in any case (.png, .pfm, .exr).
enum class ImageFormat { Png, Pfm, Exr, Unknown };
ImageFormat image_format_of(const std::string& path);

// Whether a format holds linear floats as rendered (what `octocloud merge` can add up).
bool is_linear_image(ImageFormat f);

// Writes by extension: .png (tone-mapped sRGB 8-bit), .pfm or .exr (linear). Throws oc::Error for
// other extensions or unwritable paths.
void write_image(const std::string& path, const std::vector<float>& rgb, int width, int height,
                 float png_scale);
// Reads a linear image back by extension (.pfm), RGB floats, rows top to bottom. Throws
// oc::Error for formats that cannot be read back and for bad files.
std::vector<float> read_image(const std::string& path, int& width, int& height);
// A linear image's size from its header alone (.pfm, .exr), before its pixels are allocated.
void read_image_size(const std::string& path, int& width, int& height);

// The scale a PNG of an image gets: the exposure for the beauty, 1 for transmittance, and for
// counts and optical depths 1 / the image's largest value (grey, the largest white).
float png_scale_for(Aov aov, float exposure, const std::vector<float>& rgb);

}  // namespace oc
