// `octocloud export-leaves`: every leaf box in world coordinates, as CSV or as an OBJ mesh, or
// (--boundary, OBJ only) the closed outward boundary of the leaves' union (octree/leaf_boundary.h).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/atomic_file.h"
#include "app/cli.h"
#include "app/grid_export.h"
#include "base/check.h"
#include "base/file_extension.h"
#include "octree/leaf_boundary.h"

namespace oc {

void add_export_flags(CLI::App& cmd, ExportFlags& f) {
  cmd.add_option("--model", f.model, "mesh (.obj, .ply, .ply.gz) or volume (.vdb, .nvdb) file")
      ->required();
  f.o_res = cmd.add_option("--res", f.res,
                           "leaf edge in normalised model units (default 0.02; a volume: its "
                           "voxel size)");
  cmd.add_option("--grid", f.grid, "a volume's grid (default 'density', else the only float grid)");
  cmd.add_option("--density-cutoff", f.density_cutoff,
                 "a volume's voxels above this density become leaves (default 0)");
  cmd.add_flag("--keep-units", f.keep_units, "a volume in its file's world units");
  cmd.add_option("--density", f.density,
                 "with .vdb / .nvdb: each leaf's value, one (1) or coverage (the fraction of the "
                 "leaf inside the mesh); a volume writes its own density");
  cmd.add_option("--fill", f.fill, "shell | solid");
  cmd.add_option("--max-octree-mb", f.max_octree_mb, "octree memory budget (MiB)");
  f.o_mm = cmd.add_option("--max-memory-mb", f.max_memory_mb,
                          "memory budget for mesh and octree (MiB; default half the machine's)");
  cmd.add_option("--out", f.out,
                 "output .csv (min_x,min_y,min_z,max_x,max_y,max_z), .obj, or a float grid "
                 "'density' in .vdb (OpenVDB) or .nvdb (NanoVDB), one voxel a leaf")
      ->required();
  cmd.add_flag("--boundary", f.boundary,
               "with .obj: only the faces between a filled and an empty leaf cell, outward, "
               "vertices shared (a closed mesh of the leaves' union)");
}

int run_export(const ExportFlags& f) {
  const bool csv = has_extension(f.out, ".csv");
  const bool obj = has_extension(f.out, ".obj");
  const bool vdb = has_extension(f.out, ".vdb"), nvdb = has_extension(f.out, ".nvdb");
  if (!csv && !obj && !vdb && !nvdb)
    throw Error(f.out + ": export-leaves writes .csv, .obj, .vdb or .nvdb");
  if (f.density != "one" && f.density != "coverage")
    throw Error("--density expects one or coverage, got '" + f.density + "'");
  if (f.density == "coverage" && !vdb && !nvdb)
    throw Error("--density coverage writes a value a leaf: give a .vdb or .nvdb output");
  if (!std::isfinite(f.density_cutoff)) throw Error("--density-cutoff must be a finite number");
  if (f.boundary && !obj)
    throw Error(f.out +
                ": --boundary writes a mesh: give an .obj output (a .csv lists leaf boxes)");
  if (!(f.max_octree_mb > 0.0) || !std::isfinite(f.max_octree_mb))
    throw Error("--max-octree-mb must be a positive number");
  BuildOptions opt;
  opt.resolution = f.res;
  opt.fill = parse_fill(f.fill);
  opt.max_octree_mb = f.max_octree_mb;
  opt.coverage = f.density == "coverage";
  opt.grid_name = f.grid;
  opt.density_cutoff = f.density_cutoff;
  opt.keep_units = f.keep_units;
  opt.resolution_from_grid = !(f.o_res && f.o_res->count());
  depth_for_resolution(opt.resolution);
  check_writable(f.out);
  RemoveTemporariesOnSignal signals;  // an interrupted export leaves no temporary behind
  const double max_memory_mb = memory_budget_flag(f.max_memory_mb, f.o_mm);
  const Mesh mesh =
      load_mesh(f.model, read_limits_for_budget(max_memory_mb), GridSelection{f.grid});
  if (mesh.grid) opt.coverage = false;  // a volume writes its own density
  fit_octree_budget(opt, max_memory_mb, mesh_budget_bytes(mesh), 0);
  const Octree tree = build_octree(mesh, opt);
  if (vdb || nvdb) {
    const std::vector<float> values =
        export_values(tree, opt.coverage ? ExportDensity::Coverage : ExportDensity::One);
    if (vdb)
      write_leaves_openvdb(f.out, tree, values);
    else
      write_leaves_nanovdb(f.out, tree, values);
    std::cerr << "exported " << tree.header.leaf_count << " leaves (depth " << tree.header.depth
              << ") as the float grid 'density' (voxel size " << tree.header.resolution
              << ", octocloud's world frame, marked so; --model it for the same octree) to "
              << f.out << "\n";
    return 0;
  }
  if (f.boundary) {
    // What --max-memory-mb leaves after the mesh and the octree (nodes, codes, bricks).
    const double used = double(mesh_bytes(mesh)) + double(tree.nodes.size() * sizeof(OctreeNode)) +
                        double(tree.leaf_codes.size() * sizeof(uint64_t)) +
                        double(tree.bricks.size() * sizeof(OctreeBrick));
    const double left = max_memory_mb * 1048576.0 - used;
    const BoundaryMesh boundary = leaf_boundary(tree, left > 0 ? uint64_t(left) : 0);
    AtomicFile out(f.out);  // renamed into place only when complete; commit() reports write errors
    write_boundary_obj(out.get(), boundary, tree.header, tree.header.leaf_count);
    out.commit();
    std::cerr << "exported the boundary of " << tree.header.leaf_count << " leaves (depth "
              << tree.header.depth << "): " << boundary.vertices.size() << " vertices, "
              << boundary.quads.size() << " quads, to " << f.out << "\n";
    return 0;
  }
  AtomicFile out(f.out);  // renamed into place only when complete
  if (obj)
    std::fprintf(out.get(), "# octocloud leaves: %u boxes, resolution %.17g\n",
                 tree.header.leaf_count, tree.header.resolution);
  for (uint32_t i = 0; i < tree.header.leaf_count; ++i) {
    Vec3d lo, hi;
    tree.leaf_box(i, lo, hi);
    if (csv) {
      std::fprintf(out.get(), "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", lo.x, lo.y, lo.z, hi.x, hi.y,
                   hi.z);
    } else {
      for (int v = 0; v < 8; ++v)
        std::fprintf(out.get(), "v %.9g %.9g %.9g\n", (v & 1) ? hi.x : lo.x, (v & 2) ? hi.y : lo.y,
                     (v & 4) ? hi.z : lo.z);
      // Six quads, outward facing, 1-based indices.
      static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                      {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
      const unsigned long long base = 8ull * i + 1;
      for (const auto& q : faces)
        std::fprintf(out.get(), "f %llu %llu %llu %llu\n", base + q[0], base + q[1], base + q[2],
                     base + q[3]);
    }
  }
  out.commit();
  std::cerr << "exported " << tree.header.leaf_count << " leaves (depth " << tree.header.depth
            << ") to " << f.out << "\n";
  return 0;
}

}  // namespace oc
