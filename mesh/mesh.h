// Triangle mesh as loaded from a file, in the file's own units (host memory).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "base/vec3.h"
#include "mesh/input_limits.h"

namespace oc {

struct Mesh {
  std::vector<Vec3> positions;                     // vertex positions, file units
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into positions, polygons fanned
  std::string source;                              // path it came from, for messages
};

// Loads an OBJ, a PLY (ascii, binary little or big endian) or a gzip-compressed PLY (.ply.gz),
// all parsed by the project's own readers. Throws oc::Error with one clear line naming the file
// on any bad input: missing, empty, truncated or garbage files, not a regular file (a FIFO or a
// device is refused at once), non-finite coordinates, out-of-range indices, no triangles, or a
// read or mesh larger than `limits` allow (refused before allocating for declared counts).
Mesh load_mesh(const std::string& path, const ReadLimits& limits = default_read_limits());

// Bytes a mesh holds (positions and triangles), as the limits count them.
inline uint64_t mesh_bytes(const Mesh& m) {
  return uint64_t(m.positions.size()) * sizeof(Vec3) + uint64_t(m.triangles.size()) * 12u;
}

// What a mesh about to be built into an octree costs the memory budget: the mesh and the double
// copy of its positions the build makes, as read_limits_for_budget counts a vertex.
inline uint64_t mesh_budget_bytes(const Mesh& m) {
  return mesh_bytes(m) + uint64_t(m.positions.size()) * kNormalisedCopyBytesPerVertex;
}

// Checks a mesh loaded by any means: finite coordinates, indices in range, at least one
// triangle. Throws oc::Error naming mesh.source.
void validate_mesh(const Mesh& mesh);

}  // namespace oc
