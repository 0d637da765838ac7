// The field tables (base/field_table.h) of what a scene file holds beyond the render's own
// settings (render/scene_fields.h): the octree build's options and the job's. Host code.
#pragma once

#include "app/render_job.h"
#include "base/field_table.h"
#include "render/scene_fields.h"

namespace oc {

// clang-format off
constexpr Field<BuildOptions> kBuildFields[] = {
  // Checked by depth_for_resolution (octree/build.h), which also names the finest that fits.
  Field<BuildOptions>("resolution", &BuildOptions::resolution,
                      "leaf edge: smaller gives a finer cloud and a larger octree")
      .with_unit("world units"),
  Field<BuildOptions>("fill", enum_access<&BuildOptions::fill, kFillNames>(),
                      "shell: leaves the surface crosses; solid: also the leaves inside"),
  Field<BuildOptions>("coverage", &BuildOptions::coverage,
                      "build each leaf's solid fraction (set when the medium needs it)")
      .flagged(kFieldNotInFile),
  Field<BuildOptions>("density_cutoff", &BuildOptions::density_cutoff,
                      "volume models (.vdb, .nvdb): voxels with a density above this become leaves"),
  Field<BuildOptions>("keep_units", &BuildOptions::keep_units,
                      "volume models: keep the file's world units (no centring or scaling)"),
  Field<BuildOptions>("interpolation", enum_access<&BuildOptions::interpolation, kInterpolationNames>(),
                      "volume models: box, the density constant in each leaf; linear, blended "
                      "between voxel centres (trilinear, as Blender and NanoVDB read a grid)"),
  Field<BuildOptions>("resolution_from_grid", &BuildOptions::resolution_from_grid,
                      "volume models: leaves of the grid's own voxel size (a scene without a "
                      "resolution, or the default scene with --model)")
      .flagged(kFieldNotInFile),
  Field<BuildOptions>("max_octree_mb", &BuildOptions::max_octree_mb,
                      "refuse resolutions whose octree needs more")
      .with_unit("MiB").flagged(kFieldNotInFile),
};

constexpr Field<RenderJob> kJobFields[] = {
  Field<RenderJob>("spp", &RenderJob::spp, "samples per pixel").in(1, 1e8),
  Field<RenderJob>("exposure", &RenderJob::exposure, "multiplies radiance before tone mapping")
      .in(0, kUnbounded, kFieldLoOpen).ui(0.05f, 20.0f, kFieldLogUi),
  Field<RenderJob>("cloud.keep_light_cache", &RenderJob::light_cache_forced,
                   "keep the light cache even where shadow rays cost less"),
};
// clang-format on

// BuildOptions' other five fields are the build's hooks (budget_note, cancel, progress,
// on_estimate) and the grid's name (a string: the scene file's "grid" key, app/scene_io.cpp).
static_assert(covers_every_field(kBuildFields, 5), "BuildOptions: a field has no row");
// RenderJob's other ten: the model (a path, relative to the scene file), the four structs with
// tables of their own (build, scene, camera, frame) and the command line's (backend, out, stats,
// max_memory_mb, checkpoint_seconds).
static_assert(covers_every_field(kJobFields, 10), "RenderJob: a field has no row");

// Calls visit(table, part) for each table of the scene file with the part of `job` it
// describes (RenderJob or const RenderJob).
template <class Job, class Visit>
void for_each_job_table(Job& job, Visit&& visit) {
  visit(kJobFields, job);
  visit(kBuildFields, job.build);
  visit(kSceneFields, job.scene);
  visit(kCameraFields, job.camera);
  visit(kFrameFields, job.frame);
}

}  // namespace oc
