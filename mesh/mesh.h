// Triangle mesh as loaded from a file, in the file's own units (host memory).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/vec3.h"
#include "mesh/density_grid.h"
#include "mesh/input_limits.h"

namespace oc {

struct Mesh {
  std::vector<Vec3> positions;                     // vertex positions, file units
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into positions, polygons fanned
  std::string source;                              // path it came from, for messages
  // A volume model (.vdb, .nvdb): the grid the octree is built from (octree/build_grid.cpp);
  // positions and triangles are then empty. Null for a triangle mesh.
  std::shared_ptr<const DensityGrid> grid;
  bool is_volume() const { return grid != nullptr; }
};

// Loads an OBJ, a PLY (ascii, binary little or big endian) or a gzip-compressed PLY (.ply.gz),
// all parsed by the project's own readers. Throws oc::Error with one clear line naming the file
// on any bad input: missing, empty, truncated or garbage files, not a regular file (a FIFO or a
// device is refused at once), non-finite coordinates, out-of-range indices, no triangles, or a
// read or mesh larger than `limits` allow (refused before allocating for declared counts).
// A .vdb (OpenVDB) or .nvdb (NanoVDB) file loads its float grid (`select` picks which) as a volume
// model (Mesh::grid, mesh/density_grid.h).
Mesh load_mesh(const std::string& path, const ReadLimits& limits = default_read_limits(),
               const GridSelection& select = {});

// Whether a path names a volume file (.vdb or .nvdb), by its extension.
bool is_volume_path(const std::string& path);

// Bytes a mesh holds (positions and triangles), as the limits count them.
inline uint64_t mesh_bytes(const Mesh& m) {
  return uint64_t(m.positions.size()) * sizeof(Vec3) + uint64_t(m.triangles.size()) * 12u +
         (m.grid ? density_grid_bytes(m.grid->voxels.size()) : 0);
}

// What a mesh about to be built into an octree costs the memory budget: the mesh and the double
// copy of its positions the build makes, as read_limits_for_budget counts a vertex.
inline uint64_t mesh_budget_bytes(const Mesh& m) {
  return mesh_bytes(m) + uint64_t(m.positions.size()) * kNormalisedCopyBytesPerVertex;
}

// Checks a mesh loaded by any means: finite coordinates, indices in range, at least one
// triangle (a volume model: at least one voxel, as many values). Throws oc::Error naming
// mesh.source.
void validate_mesh(const Mesh& mesh);

}  // namespace oc
