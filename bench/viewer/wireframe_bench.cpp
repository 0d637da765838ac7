// Frame time of the octree wireframe overlay on the machine's GL (Mesa llvmpipe under Xvfb on the
// development machine): the bunny's octree at a resolution with over 10^5 leaves, drawn over a
// cleared 1280x720 framebuffer with the scene's camera, for 10^5 leaf boxes, every level, and the
// readable level the viewer draws by default. Each frame ends with glFinish, so the time is the
// GL's work. Prints one line per case: boxes, median and mean ms per frame over the frames.
//   xvfb-run -a -s "-screen 0 1280x800x24" build/bench/oc_wireframe_bench [RESOLUTION] [FRAMES]
#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/viewer/window.h"
#include "app/viewer/wireframe.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "base/check.h"
#include "mesh/mesh.h"
#include "octree/build.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  double median_ms = 0, mean_ms = 0;
};

Timing time_frames(oc::Wireframe& wire, const oc::Camera& cam, int w, int h,
                   const oc::WireframeStyle& style, const oc::WireRange& range, float fade_near,
                   float fade_far, int frames) {
  std::vector<double> ms;
  for (int f = 0; f < frames + 2; ++f) {  // two warm-up frames
    const Clock::time_point t0 = Clock::now();
    glViewport(0, 0, w, h);
    glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    wire.draw(cam, w, h, style, range, fade_near, fade_far);
    glFinish();
    if (f >= 2) ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  Timing t;
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  t.median_ms = sorted[sorted.size() / 2];
  for (double v : ms) t.mean_ms += v / double(ms.size());
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const double resolution = argc > 1 ? std::atof(argv[1]) : 0.0055;
    const int frames = argc > 2 ? std::atoi(argv[2]) : 20;
    const int w = 1280, h = 720;
    oc::Window window(w, h, "oc_wireframe_bench");
    glfwSwapInterval(0);
    const oc::Mesh mesh = oc::load_mesh(std::string(OC_ASSET_DIR) + "/bunny.obj");
    oc::BuildOptions o;
    o.resolution = resolution;
    const oc::Octree tree = oc::build_octree(mesh, o);
    const oc::WireframeBoxes boxes = oc::make_wireframe_boxes(tree, 4u << 20);
    oc::Wireframe wire;
    wire.upload(boxes);
    oc::Camera cam;
    cam.eye = oc::Vec3(0.0f, 0.25f, 2.3f);
    cam.target = oc::Vec3(0.0f, -0.08f, 0.0f);
    cam.up = oc::Vec3(0.0f, 1.0f, 0.0f);
    cam.fov_y_deg = 38.0f;
    const oc::Vec3d centre = (boxes.bounds_lo + boxes.bounds_hi) * 0.5;
    const double d = oc::length(centre - oc::Vec3d(cam.eye));
    const double radius = 0.5 * oc::length(boxes.bounds_hi - boxes.bounds_lo);
    const float fade_near = float(d - radius), fade_far = float(d + radius);
    const GLubyte* renderer = glGetString(GL_RENDERER);
    std::printf("GL: %s; bunny r = %g: %zu leaves, %zu boxes with inner levels; %dx%d, %d frames\n",
                renderer ? reinterpret_cast<const char*>(renderer) : "?", resolution,
                boxes.leaf_boxes, boxes.boxes.size(), w, h, frames);
    oc::WireframeStyle style;
    struct Case {
      const char* name;
      oc::WireRange range;
      bool fade;
    };
    const size_t n5 = std::min<size_t>(100000, boxes.leaf_boxes);
    const oc::WireRange readable = oc::wire_range(boxes, style, d, cam.fov_y_deg, h);
    const Case cases[] = {
        {"1e5 leaf boxes, depth fade", oc::WireRange{0, n5, int(boxes.depth)}, true},
        {"1e5 leaf boxes, no fade", oc::WireRange{0, n5, int(boxes.depth)}, false},
        {"all levels", oc::WireRange{0, boxes.boxes.size(), -1}, true},
        {"readable level (the default)", readable, true},
    };
    for (const Case& c : cases) {
      style.depth_fade = c.fade;
      const Timing t = time_frames(wire, cam, w, h, style, c.range, fade_near, fade_far, frames);
      std::printf("%-30s level %3d: %8zu boxes  median %7.2f ms  mean %7.2f ms per frame\n", c.name,
                  c.range.level, c.range.count, t.median_ms, t.mean_ms);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oc_wireframe_bench: %s\n", e.what());
    return 1;
  }
}
