// The closed boundary of the union of an octree's leaves, as a quad mesh (export-leaves
// --boundary): one quad for every face between a filled and an empty cell at the leaf level
// (cells outside the root cube are empty), oriented outward (counter-clockwise seen from the
// empty side, so the normal points from the filled cell into the empty one), vertices shared:
// every grid corner used by a quad is one vertex. Host only.
//
// Two leaves that touch only along an edge (or only at a corner) keep that edge (corner) as one
// shared vertex pair (vertex): the edge is then used by four quads, two in each direction, and the
// mesh is closed and consistently oriented but not a 2-manifold there. Renderers that decide
// inside/outside by counting crossings (Cycles volumes, any ray-parity test) see the same volume
// either way; OBJ readers take shared vertices as they are.
//
// Memory: the quads' corners are collected as 63-bit keys (x | y << 21 | z << 42, grid corner
// coordinates), a copy sorted and deduplicated; a quad's vertex is found by binary search. Peak is
// about 8 keys + 4 indices (80 bytes) per boundary quad and 32 bytes a vertex, independent of the
// grid's size. Neighbours
// are found by binary search in the sorted leaf codes (no hash of the grid). Deterministic: the
// vertices are in key order (z, then y, then x), the quads in leaf order (Morton), then -x, +x, -y,
// +y, -z, +z.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "base/vec3.h"
#include "octree/octree.h"

namespace oc {

struct BoundaryMesh {
  std::vector<Vec3d> vertices;                 // world coordinates: root_min + corner * resolution
  std::vector<std::array<uint32_t, 4>> quads;  // 0-based vertex indices, outward (right-handed)
  std::vector<uint64_t> corner_keys;           // per vertex: x | y << 21 | z << 42 (grid corners)
};

inline uint64_t boundary_corner_key(uint32_t x, uint32_t y, uint32_t z) {
  return uint64_t(x) | uint64_t(y) << 21 | uint64_t(z) << 42;
}

// `leaf_codes`: Morton codes of the filled cells (any order, duplicates allowed) of the grid of
// 2^header.depth cells per axis. The quads are counted first: when the mesh would take more than
// `max_bytes` (kBoundaryQuadBytes a quad, then 32 bytes a vertex once their number is known),
// oc::Error is thrown before it is allocated. Throws oc::Error for a code outside the grid.
constexpr uint64_t kBoundaryQuadBytes = 80;  // 4 keys, their sorted copy, 4 indices
BoundaryMesh leaf_boundary(const std::vector<uint64_t>& leaf_codes, const OctreeHeader& header,
                           uint64_t max_bytes = UINT64_MAX);
inline BoundaryMesh leaf_boundary(const Octree& tree, uint64_t max_bytes = UINT64_MAX) {
  return leaf_boundary(tree.leaf_codes, tree.header, max_bytes);
}

// OBJ text: a comment line, `v x y z` (%.17g) per vertex, `f a b c d` (1-based) per quad.
// Returns false when a write fails (the caller reports errno).
bool write_boundary_obj(std::FILE* out, const BoundaryMesh& mesh, const OctreeHeader& header,
                        uint32_t leaf_count);

}  // namespace oc
