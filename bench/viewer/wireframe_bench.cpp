// Frame time of the octree wireframe overlay on the machine's GL (Mesa llvmpipe under Xvfb on the
// development machine): the bunny's octree at a resolution with over 10^5 leaves, drawn over a
// cleared 1280x720 framebuffer with the scene's camera, for 10^5 leaf boxes, every level, and the
// readable level the viewer draws by default. Each case is drawn three ways in the same run, so
// they share the machine's load: "instanced" (12 GL_LINES per box, one GL instance a box: the
// former path), "edges" (12 lines per box in one non-instanced draw) and "split" (the viewer's
// path: boxes under 12 pixels as one point each, the others as 12 lines; app/viewer/wireframe.h).
// Each frame ends with glFinish, so the time is the GL's work, including the split's CPU pass and
// index upload. Prints one line per case and way: boxes (as points / as edges), median and mean ms
// per frame. With a folder, writes each case's last frame as PNG there (to look at).
//   xvfb-run -a -s "-screen 0 1280x800x24" build/bench/oc_wireframe_bench [RESOLUTION] [FRAMES]
//       [PNG_FOLDER]
#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/image_io.h"
#include "app/viewer/read_back.h"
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

enum class Way { Instanced, Edges, Split };
const char* const kWayNames[] = {"instanced", "edges", "split"};

// One frame of `way`: clear, draw, glFinish; returns its milliseconds.
double draw_frame(oc::Wireframe& wire, const oc::WireframeBoxes& boxes, Way way,
                  const oc::Camera& cam, int w, int h, oc::WireframeStyle style,
                  const oc::WireRange& range, float fade_near, float fade_far) {
  if (way != Way::Split) style.max_outline_px = style.max_point_px = 0.0;
  const Clock::time_point t0 = Clock::now();
  glViewport(0, 0, w, h);
  glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (way == Way::Instanced)
    wire.draw_instanced_lines(cam, w, h, style, range, fade_near, fade_far);
  else
    wire.draw(boxes, cam, w, h, style, range, fade_near, fade_far);
  glFinish();
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Timing timing_of(std::vector<double> ms) {
  Timing t;
  for (double v : ms) t.mean_ms += v / double(ms.size());
  std::sort(ms.begin(), ms.end());
  t.median_ms = ms[ms.size() / 2];
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const double resolution = argc > 1 ? std::atof(argv[1]) : 0.0055;
    const int frames = argc > 2 ? std::atoi(argv[2]) : 20;
    const std::string png_folder = argc > 3 ? argv[3] : "";
    if (!(resolution > 0.0) || frames < 1) {
      std::fprintf(stderr,
                   "usage: oc_wireframe_bench [RESOLUTION > 0] [FRAMES >= 1] [PNG_FOLDER]\n");
      return 1;
    }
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
    const Way ways[] = {Way::Instanced, Way::Edges, Way::Split};
    int case_index = 0;
    for (const Case& c : cases) {
      style.depth_fade = c.fade;
      // The ways take turns frame by frame (after two warm-up frames each), so a change in the
      // machine's load hits all three alike.
      std::vector<double> ms[3];
      size_t outlines = 0, points = 0;
      for (int f = 0; f < frames + 2; ++f)
        for (int k = 0; k < 3; ++k) {
          const double t =
              draw_frame(wire, boxes, ways[k], cam, w, h, style, c.range, fade_near, fade_far);
          if (f >= 2) ms[k].push_back(t);
          if (ways[k] == Way::Split) {
            outlines = wire.last_outlines();
            points = wire.last_points();
          }
          if (f == frames + 1 && !png_folder.empty()) {
            std::vector<uint8_t> rgba = oc::read_back_buffer(0, 0, w, h);
            for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;  // opaque, as shown
            oc::write_png_rgba(png_folder + "/wire-r" + std::to_string(resolution) + "-case" +
                                   std::to_string(case_index) + "-" + kWayNames[k] + ".png",
                               rgba.data(), w, h);
          }
        }
      for (int k = 0; k < 3; ++k) {
        const Timing t = timing_of(ms[k]);
        const bool split = ways[k] == Way::Split;
        const size_t o = split ? outlines : 0, p = split ? points : 0;
        std::printf(
            "%-28s level %2d: %-9s %6zu boxes (%6zu outlines, %6zu points, %6zu lines)"
            "  median %7.2f ms  mean %7.2f ms per frame\n",
            c.name, c.range.level, kWayNames[k], c.range.count, o, p, c.range.count - o - p,
            t.median_ms, t.mean_ms);
      }
      std::fflush(stdout);
      ++case_index;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oc_wireframe_bench: %s\n", e.what());
    return 1;
  }
}
