// Volume model (a float grid, mesh/density_grid.h) -> sparse octree with a density a leaf.
// Host only.
//
// Placement: as a mesh's, world = (file - center) * scale with the box of the voxels above the
// cutoff centred at the origin and its largest side 1; with BuildOptions::keep_units, world = file
// (center 0, scale 1). The grid's voxel size in world units is voxel_world.
//
// Resolution: at the grid's own voxel size (resolution_from_grid, or a resolution within 1e-6 of
// it, relative) every voxel above the cutoff is one leaf with its value as the density, and the
// root is placed so that its cells are the voxels: its minimum corner is the centred root's,
// -2^(depth-1) r per axis, moved by less than one voxel (by nothing when the voxel faces already
// lie on those cell planes, as in a grid octocloud exported: octree/grid_export.h). A coarser
// resolution keeps the centred root (as a mesh's) and gives each leaf the box-filtered density:
// the sum over voxels of value times the volume of voxel and leaf in common, over the leaf's
// volume (voxels at or under the cutoff count as 0); a leaf exists where a voxel above the cutoff
// shares more than 1e-9 of a voxel's volume with it (rounding at shared faces is not an overlap).
// A finer resolution than the voxel size is refused, naming it.
//
// Interpolation::Linear (BuildOptions::interpolation) then reads those leaf densities as values
// at the leaf centres and blends them trilinearly, as OpenVDB's, NanoVDB's and Cycles' samplers
// do: each leaf of the built octree is the cell between 8 neighbouring centres (the root moves
// by half a leaf, and grows a level if it must), a leaf wherever one of its 8 corners is a voxel,
// with the 8 corner values (Octree::density_corners, 0 where there is no voxel) and their mean
// as its density. Up to 8 times the leaves, and 9 floats a leaf instead of 1.
#pragma once

#include <cstdint>

#include "mesh/mesh.h"
#include "octree/build.h"

namespace oc {

struct GridFrame {
  Vec3d center{};            // file units
  double scale = 1.0;        // world = (file - center) * scale
  double voxel_world = 1.0;  // the voxel edge in world units
  int32_t lo[3] = {0, 0, 0},
          hi[3] = {0, 0, 0};  // index box of the voxels above the cutoff, [lo, hi]
  uint64_t voxels = 0;        // voxels above the cutoff
};

// Throws oc::Error when no voxel is above the cutoff.
GridFrame grid_frame(const Mesh& mesh, double density_cutoff, bool keep_units);

// The leaf edge build_octree_from_grid uses for these options (world units): the voxel size
// for resolution_from_grid or a resolution within 1e-6 of it; throws for a finer one.
double grid_resolution(const GridFrame& f, const BuildOptions& opt);

// Estimated leaves and peak bytes of the build at leaf edge r (world units, >= the voxel size).
// Linear interpolation counts the cells between voxel centres.
OctreeEstimate estimate_grid_octree(const GridFrame& f, double r,
                                    Interpolation interpolation = Interpolation::Box);

Octree build_octree_from_grid(const Mesh& mesh, const BuildOptions& opt);

}  // namespace oc
