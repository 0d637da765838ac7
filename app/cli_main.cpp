#include <iostream>

#include "app/cli.h"
#include "app/image_io.h"
#include "app/settings_json.h"
#include "base/check.h"

namespace oc {

namespace {
// An error is one line on stderr, whatever bytes a file name or a key brought in.
std::string one_line(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return s;
}
}  // namespace

int run_cli(int argc, char** argv, ViewerMain viewer) {
  CLI::App app{"octocloud: triangle meshes rendered as clouds through a sparse octree"};
  // clang-format off
  app.footer(
      "Environment (experiments and tests; the defaults are the measured best):\n"
      "  OC_OCTREE_BUILD=gpu|cpu   with --backend cuda, build the octree on the GPU (the default)\n"
      "                            or with the CPU builder (the reference)\n"
      "  OC_CUDA_BLOCK=N           CUDA threads per block (a multiple of 32, 32..1024; default 64)\n"
      "  OC_CUDA_PIXELS=rows       CUDA render kernels take pixels in rows instead of 8x4 tiles\n"
      "  OC_CUDA_DESIGN=D          how CUDA beauty passes run: megakernel (one pixel a thread),\n"
      "                            regenerate (persistent threads that start a new path where\n"
      "                            one ends) or wavefront (stream compaction); unset: regenerate\n"
      "                            for the physical medium, megakernel for the opacity model\n"
      "  OC_CUDA_REGEN_REGS=N      register cap of the regenerating kernels (64, 80, 96 or 128,\n"
      "                            the default)\n"
      "  OC_CUDA_PASS_REGS=N       register cap of the opacity model's megakernel (96 or 128;\n"
      "                            64, the default, is the build's OC_CUDA_MAXRREG)\n"
      "  OCTOCLOUD_ASSETS=DIR      where the bundled models and scenes are\n"
      "  XDG_STATE_HOME=DIR        where the viewer keeps its recent models");
  // clang-format on
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "print the version and what this build has (CUDA, viewer)");
  RenderFlags render_flags;
  CLI::App* render = app.add_subcommand("render", "render headless to an image");
  add_render_flags(*render, render_flags);
  render->add_option("--out", render_flags.out,
                     "output image (.png tone-mapped sRGB, .pfm or .exr linear); with "
                     "--turntable a pattern (frames/%04d.png) or a .mp4 (through ffmpeg)");
  render_flags.o_turntable = render->add_option(
      "--turntable", render_flags.turntable,
      "render N frames orbiting the camera about the target (up axis, same distance and "
      "elevation)");
  render->add_option("--tile", render_flags.tile,
                     "I/N: render only tile I (0 .. N-1) of N horizontal bands of whole rows; "
                     "writes OUT.json beside the image for `octocloud merge`");
  render->add_option("--spp-range", render_flags.spp_range,
                     "A:B: render only samples A .. B-1 of the progressive sequence (--spp, when "
                     "given, is the whole render's count, B <= it); writes OUT.json for merge");

  MergeFlags merge_flags;
  CLI::App* merge = app.add_subcommand(
      "merge", "combine the parts of a --tile / --spp-range render into the whole image");
  merge
      ->add_option("--out", merge_flags.out, "merged image (.pfm or .exr linear, .png tone-mapped)")
      ->required();
  merge->add_option("parts", merge_flags.parts, "part images (each with its IMAGE.json)")
      ->required();
  merge->add_flag("--partial", merge_flags.partial,
                  "allow parts that cover a band of rows only (e.g. one tile's sample ranges)");
  merge_flags.o_mm = merge->add_option("--max-memory-mb", merge_flags.max_memory_mb,
                                       "memory budget for the merged image and one part at a time "
                                       "(MiB; default half the machine's)");

  ExportFlags export_flags;
  CLI::App* exp = app.add_subcommand("export-leaves", "write every leaf box in world coordinates");
  add_export_flags(*exp, export_flags);

  CLI::App* keys = app.add_subcommand(
      "scene-keys", "list every scene-file key: meaning, unit, range, default (a Markdown table)");

  RenderFlags view_flags;
  ViewFlags view_only;
  CLI::App* view = app.add_subcommand("view", "open the interactive viewer");
  add_render_flags(*view, view_flags);
  view->add_option("--frames", view_only.frames, "render N frames, then exit");
  view->add_option("--screenshot", view_only.screenshot, "save the last frame to this PNG on exit");
  view->add_option("--screenshot-dir", view_only.screenshot_dir, "folder for P / F12 screenshots");
  view->add_flag("--screenshot-panel", view_only.with_panel, "screenshots include the panel");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "octocloud: " << e.what() << " (see octocloud --help)\n";
    return 2;
  }
  if (version) {
#if defined(OC_HAVE_CUDA)
    const char* cuda = "yes";
#else
    const char* cuda = "no";
#endif
    std::cout << "octocloud 0.1\ncuda: " << cuda << "\nviewer: " << (viewer ? "yes" : "no")
              << "\nopenexr: " << (have_openexr() ? "yes" : "no") << "\n";
    return 0;
  }
  if (app.get_subcommands().empty()) {
    std::cerr << "octocloud: give a command: render, merge, export-leaves, scene-keys or view (see "
                 "octocloud "
                 "--help)\n";
    return 2;
  }
  try {
    if (render->parsed()) return run_render(render_flags);
    if (exp->parsed()) return run_export(export_flags);
    if (merge->parsed()) return run_merge(merge_flags);
    if (keys->parsed()) {
      RenderJob defaults;
      apply_default_scene(defaults);
      std::cout << scene_keys_markdown(defaults);
      return 0;
    }
    if (view->parsed()) {
      if (!viewer) {
        std::cerr
            << "octocloud: this build has no viewer (configured with -DOC_WITH_VIEWER=OFF, or "
               "GLFW, ImGui or glad were not found at build time); use `octocloud render --out "
               "FILE.png`\n";
        return 1;
      }
      if (view_only.frames < 0) throw Error("--frames must be >= 0");
      RenderJob job = make_job(view_flags);
      return viewer(job, view_only);
    }
  } catch (const Error& e) {
    std::cerr << "octocloud: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "octocloud: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "octocloud: " << one_line(e.what()) << "\n";
    return 1;
  }
  return 2;
}

}  // namespace oc
