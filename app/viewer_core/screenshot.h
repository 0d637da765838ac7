// Screenshots: names, the default folder and the PNG (GL-free; reading the window's back buffer is
// app/viewer/read_back.h). A screenshot is
// the window as drawn before the panel (the path-traced image and, when on, the wireframe
// overlay) or after it (with the panel). Pixels are RGBA8, rows top to bottom, host memory.
#pragma once

#include <cstdint>
#include <ctime>
#include <string>
#include <vector>

namespace oc {

// octocloud-YYYYmmdd-HHMMSS-<spp>spp[-<note>].png (or another extension: .pfm, .exr, .json),
// local time. note: appended after the spp when not empty ("shadow-rays": lit by shadow rays
// while the light cache was being made).
std::string screenshot_file_name(std::time_t when, uint32_t spp, const std::string& ext = ".png",
                                 const std::string& note = "");
// dir / name, or dir / name-2.png, -3 ... when that file exists already (two screenshots in the
// same second at the same spp). An empty dir is the current folder.
std::string unique_screenshot_path(const std::string& dir, const std::string& name);

// Makes sure dir is a writable folder, creating it (and its parents) when missing; returns true
// when it was created. Throws oc::Error naming it when it is not a folder or cannot be made.
bool prepare_screenshot_dir(const std::string& dir);

// Writes a PNG; throws oc::Error with the path when the place is not writable.
void save_screenshot(const std::string& path, const std::vector<uint8_t>& rgba, int width,
                     int height);

}  // namespace oc
