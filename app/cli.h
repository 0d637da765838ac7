// Command-line front end shared by `octocloud render`, `export-leaves` and `view`.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/render_job.h"

namespace oc {

// Raw flag values; a flag that was not given leaves the scene file's (or the default) value.
struct RenderFlags {
  std::string scene, model, fill, eye, target, up, size, backend, light_cache, aov, out, stats;
  std::string medium, albedo, density, emission;  // the physical medium's flags
  std::string tile, spp_range;  // render only: one part of a split render (app/render_part.h)
  std::string res;              // --res, read by parse_decimal (strtod), as the viewer does
  std::string grid;             // --grid NAME: a volume model's grid
  std::string interpolation;    // --interpolation box|linear
  double density_cutoff = 0;
  CLI::Option* o_cutoff = nullptr;
  bool keep_units = false;
  long long light_cache_samples = 0;
  CLI::Option* o_lcs = nullptr;
  double alpha = 0, threshold = 0, fov = 0, max_octree_mb = 0, exposure = 0;
  double sigma_t = 0, g = 0;
  long long max_volume_bounces = 0;
  CLI::Option *o_sigma_t = nullptr, *o_g = nullptr, *o_mvb = nullptr;
  double max_memory_mb = 0, checkpoint = 0;
  CLI::Option *o_mm = nullptr, *o_checkpoint = nullptr;
  long long spp = 0;
  long long seed = 0;
  long long turntable = 0;  // render only: --turntable N frames about the target
  CLI::Option* o_turntable = nullptr;
  bool no_jitter = false;
  CLI::Option *o_res = nullptr, *o_alpha = nullptr, *o_threshold = nullptr, *o_fov = nullptr,
              *o_spp = nullptr, *o_seed = nullptr, *o_mb = nullptr, *o_exposure = nullptr;
};

// Adds the flags common to render and view.
void add_render_flags(CLI::App& cmd, RenderFlags& f);
// Scene file first (--scene, else `default_scene`, else when that is empty the built-in default
// scene), then flags over it; validates. Throws oc::Error.
RenderJob make_job(const RenderFlags& f, const std::string& default_scene = "");

int run_render(const RenderFlags& f);

// `octocloud merge --out X parts...`: parts of one render (app/render_part.h) into one image.
struct MergeFlags {
  std::string out;
  std::vector<std::string> parts;
  bool partial = false;      // allow a band of rows short of the whole image (one tile's ranges)
  double max_memory_mb = 0;  // the merge's memory budget (0: the default, half the machine's)
  CLI::Option* o_mm = nullptr;
};
int run_merge(const MergeFlags& f);

struct ExportFlags {
  std::string model, fill = "shell", out;
  std::string density = "one";  // a .vdb/.nvdb's values: one a leaf, or the coverage
  std::string grid;             // a volume model's grid
  double density_cutoff = 0;
  bool keep_units = false;
  CLI::Option* o_res = nullptr;
  double res = 0.02, max_octree_mb = 4096, max_memory_mb = 0;
  bool boundary = false;  // .obj only: the union's closed boundary instead of one box per leaf
  CLI::Option* o_mm = nullptr;
};

// --max-memory-mb's value when given (checked: a positive finite number), else the default
// (half the machine's memory).
double memory_budget_flag(double value, const CLI::Option* given);
// Lowers options.max_octree_mb to what the total budget leaves after `used_bytes` (the mesh,
// the normalised copy the build makes) and `frame_bytes` (image buffers), and words the refusal
// to say which budget did not fit. Throws when nothing is left.
void fit_octree_budget(BuildOptions& options, double max_memory_mb, uint64_t used_bytes,
                       uint64_t frame_bytes);
void add_export_flags(CLI::App& cmd, ExportFlags& f);
int run_export(const ExportFlags& f);

// The assets folder, found relative to the executable: $OCTOCLOUD_ASSETS, else
// <bin>/../share/octocloud/assets (installed), else <bin>/../assets (a build folder in the
// checkout); "" when none holds bunny.obj.
std::string asset_dir();
std::string executable_dir();
// Where the bundled bunny scene would be (relative models resolve against it).
std::string default_bunny_scene();
// The default scene's values, built into the binary (assets/scenes/bunny.json at build time),
// with the model the bundled bunny when asset_dir() finds it (else no model).
void apply_default_scene(RenderJob& job);

// Flags only the viewer has.
struct ViewFlags {
  long long frames = 0;        // render this many frames, then exit (automation)
  std::string screenshot;      // save the last frame here on exit
  std::string screenshot_dir;  // where P / F12 / the button save screenshots
  bool with_panel = false;     // screenshots include the panel
};
using ViewerMain = int (*)(const RenderJob& job, const ViewFlags& flags);

// Top-level entry: parses argv, runs the subcommand, turns oc::Error into one line on stderr
// and exit code 1 (2 for command-line usage errors). `viewer` is null in builds without one.
int run_cli(int argc, char** argv, ViewerMain viewer);

}  // namespace oc
