// The wireframe's split path (app/viewer/wireframe.h: boxes small on screen as one point each,
// the others as 12 lines) lights the pixels the former path (every box as 12 instanced GL_LINES)
// lights: the bunny's octree at r = 0.0055 (leaves of about 2.5 pixels: rectangle outlines) and
// r = 0.02 (about 9 pixels: points drawing the 12 projected edges), every k-th leaf (apart on
// screen, so that a box drawn one pixel off shows) and every level (both paths and the boundary
// between them), drawn opaque into a viewport offset inside the window as
// the viewer's image is. Runs under Xvfb (Mesa llvmpipe): gui_tests.cmake.
#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>
#include <string>
#include <vector>

#include "app/viewer/window.h"
#include "app/viewer/wireframe.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "mesh/mesh.h"
#include "octree/build.h"

namespace {

constexpr int kWindowW = 1280, kWindowH = 720;
constexpr int kX = 96, kY = 40, kW = 1024, kH = 640;  // the viewport, GL window pixels
// Lit in both over lit in either, at least. Measured 2026-12-17 (llvmpipe): every 40th leaf at
// r = 0.0055 (rectangle outlines of 2-3 pixels against 12 lines: the corners differ) 0.80, every
// 8th at r = 0.02 0.98, every level 0.998-1.0; with the points drawn one pixel off, 0.50 and 0.63.
constexpr double kMinOverlap = 0.75;

// Lit pixels of the viewport after one draw (true where any channel is over 64 of 255).
std::vector<bool> draw_mask(oc::Wireframe& wire, const oc::WireframeBoxes& boxes, bool split,
                            const oc::Camera& cam, const oc::WireRange& range) {
  oc::WireframeStyle style;
  style.depth_fade = false;
  style.opacity = 1.0f;
  style.color[0] = style.color[1] = style.color[2] = 1.0f;
  glViewport(0, 0, kWindowW, kWindowH);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glViewport(kX, kY, kW, kH);
  if (split)
    wire.draw(boxes, cam, kW, kH, style, range, 0.0f, 0.0f);
  else
    wire.draw_instanced_lines(cam, kW, kH, style, range, 0.0f, 0.0f);
  glFinish();
  std::vector<unsigned char> rgba(size_t(kWindowW) * kWindowH * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, kWindowW, kWindowH, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  std::vector<bool> mask(size_t(kWindowW) * kWindowH);
  size_t outside = 0;
  for (int y = 0; y < kWindowH; ++y)
    for (int x = 0; x < kWindowW; ++x) {
      const unsigned char* p = &rgba[(size_t(y) * kWindowW + x) * 4];
      const bool lit = p[0] > 64 || p[1] > 64 || p[2] > 64;
      mask[size_t(y) * kWindowW + x] = lit;
      if (lit && (x < kX || x >= kX + kW || y < kY || y >= kY + kH)) ++outside;
    }
  if (outside > 0) std::printf("  %zu lit pixels outside the viewport\n", outside);
  return mask;
}

// Pixels lit in both over pixels lit in either.
double overlap(const std::vector<bool>& a, const std::vector<bool>& b) {
  size_t both = 0, either = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    both += a[i] && b[i];
    either += a[i] || b[i];
  }
  return either ? double(both) / double(either) : 0.0;
}

size_t count(const std::vector<bool>& m) {
  size_t n = 0;
  for (bool b : m) n += b;
  return n;
}

// The fraction of a's lit pixels with a lit pixel of b at most `reach` pixels away (each axis).
double near_fraction(const std::vector<bool>& a, const std::vector<bool>& b, int reach) {
  size_t lit = 0, near = 0;
  for (int y = 0; y < kWindowH; ++y)
    for (int x = 0; x < kWindowW; ++x) {
      if (!a[size_t(y) * kWindowW + x]) continue;
      ++lit;
      bool found = false;
      for (int dy = -reach; dy <= reach && !found; ++dy)
        for (int dx = -reach; dx <= reach && !found; ++dx) {
          const int u = x + dx, v = y + dy;
          found = u >= 0 && v >= 0 && u < kWindowW && v < kWindowH && b[size_t(v) * kWindowW + u];
        }
      near += found;
    }
  return lit ? double(near) / double(lit) : 0.0;
}

// Draws boxes.boxes (all of them) both ways and compares; prints the figures.
bool check(double r, const char* name, const oc::WireframeBoxes& boxes, const oc::Camera& cam) {
  oc::Wireframe wire;
  wire.upload(boxes);
  const oc::WireRange range{0, boxes.boxes.size(), -1};
  const std::vector<bool> lines = draw_mask(wire, boxes, false, cam, range);
  const std::vector<bool> split = draw_mask(wire, boxes, true, cam, range);
  const size_t n_lines = count(lines), n_split = count(split);
  const double ratio = double(n_split) / double(std::max<size_t>(1, n_lines));
  const double split_near = near_fraction(split, lines, 1);
  const double lines_near = near_fraction(lines, split, 1);
  const double same = overlap(lines, split);
  const bool ok = n_lines > 5000 && ratio > 0.9 && ratio < 1.1 && split_near >= 0.98 &&
                  lines_near >= 0.98 && same >= kMinOverlap &&
                  wire.last_outlines() + wire.last_points() > 0;
  std::printf(
      "r = %g, %s: %zu boxes (%zu outlines, %zu points, %zu lines); lit pixels: lines %zu, "
      "split %zu (ratio %.3f); within 1 px of the other: split %.4f, lines %.4f; the same "
      "pixels: %.3f: %s\n",
      r, name, range.count, wire.last_outlines(), wire.last_points(), wire.last_edges(), n_lines,
      n_split, ratio, split_near, lines_near, same, ok ? "ok" : "FAILED");
  return ok;
}

}  // namespace

int main() {
  try {
    oc::Window window(kWindowW, kWindowH, "oc_wireframe_paths_test");
    const oc::Mesh mesh = oc::load_mesh(std::string(OC_ASSET_DIR) + "/bunny.obj");
    oc::Camera cam;
    cam.eye = oc::Vec3(0.0f, 0.25f, 2.3f);
    cam.target = oc::Vec3(0.0f, -0.08f, 0.0f);
    cam.fov_y_deg = 38.0f;
    int failures = 0;
    for (double r : {0.0055, 0.02}) {
      oc::BuildOptions o;
      o.resolution = r;
      const oc::WireframeBoxes all = oc::make_wireframe_boxes(oc::build_octree(mesh, o), 1u << 22);
      // Every k-th leaf: boxes mostly apart on screen, so that each one's pixels count.
      oc::WireframeBoxes sparse = all;
      sparse.boxes.clear();
      const size_t k = r < 0.01 ? 40 : 8;
      for (size_t i = 0; i < all.leaf_boxes; i += k) sparse.boxes.push_back(all.boxes[i]);
      sparse.leaf_boxes = sparse.boxes.size();
      failures += !check(r, "every k-th leaf", sparse, cam);
      failures += !check(r, "every level", all, cam);
    }
    if (failures > 0) {
      std::fprintf(stderr, "oc_wireframe_paths_test: %d case(s) failed\n", failures);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oc_wireframe_paths_test: %s\n", e.what());
    return 1;
  }
}
