// What `octocloud render` (and the viewer's start state) is asked to do, parsed from a scene
// file and command-line flags. Host only.
#pragma once

#include <optional>
#include <string>

#include "octree/build.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace oc {

struct RenderJob {
  std::string model;  // mesh file
  BuildOptions build;
  Scene scene;
  Camera camera;
  FrameSettings frame;
  uint32_t spp = 16;
  Backend backend = Backend::Auto;
  std::string out;    // image path (.png, .pfm)
  std::string stats;  // optional JSON path
  float exposure = 1.0f;
  double max_memory_mb = 0;         // total budget (mesh, octree, light cache, images); 0: default
  double checkpoint_seconds = 0;    // write the accumulation this often during a render (0: never)
  bool light_cache_forced = false;  // --light-cache on: keep the cache even where it costs more
};

// Reads a scene file (JSON) into job; relative model paths are relative to the scene file. Sets
// job.build.coverage when the scene's medium needs it (needs_coverage).
// Throws oc::Error with the file name and the offending key.
// A FIFO, a device or a file over 16 MiB is refused at once; numbers beyond the float range
// (1e39) are refused, not turned into infinities.
void load_scene_file(const std::string& path, RenderJob& job);
// The same from text already read; `path` names it in messages and anchors relative models.
void load_scene_text(const std::string& text, const std::string& path, RenderJob& job);

// Writes job as a scene file (JSON, every key load_scene_text reads): the model as an absolute
// path, the resolution as the double it is (shortest text that reads back to it), floats as the
// shortest decimal that reads back to the same float; load_scene_text(scene_json(job)) gives the
// same build, scene, camera, frame (size, seed, jitter, AOV), spp and exposure. Not written: the
// backend, output paths and budgets (command-line matters).
std::string scene_json(const RenderJob& job);
// The equivalent command: `exe render --scene SCENE --spp N --out OUT`, paths shell-quoted.
std::string render_command(const std::string& exe, const std::string& scene_path, uint32_t spp,
                           const std::string& out);

// A decimal number parsed with strtod (the whole text; "nan" reads as NaN): --res and the
// viewer's resolution field read the same double from the same text. Throws oc::Error.
double parse_decimal(const std::string& flag, const std::string& text);
// The shortest %.Ng (N <= 17) that strtod reads back to v exactly ("0.02", not 0.0200000000000).
std::string decimal_text(double v);

// v rounded to `digits` significant decimal digits, as the double that decimal reads as
// (0.0199999996 -> 0.02): what the viewer's resolution slider sets, so a command line repeats it.
double round_to_digits(double v, int digits);

// "x,y,z" -> Vec3, "WxH" -> width, height; throw oc::Error naming the flag on bad input.
Vec3 parse_vec3(const std::string& flag, const std::string& text);
void parse_size(const std::string& text, int& width, int& height);

// Checks the camera is usable (eye != target, up not parallel to the view, 0 < fov < 180) and
// that the scene's numbers are in range. Throws oc::Error.
void validate_job(const RenderJob& job);

}  // namespace oc
