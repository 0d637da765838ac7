#include "octree/leaf_boundary.h"

#include <algorithm>
#include <string>

#include "base/check.h"
#include "octree/morton.h"

namespace oc {

namespace {

std::string mib(uint64_t bytes) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f MiB", double(bytes) / 1048576.0);
  return b;
}

}  // namespace

BoundaryMesh leaf_boundary(const std::vector<uint64_t>& leaf_codes, const OctreeHeader& header,
                           uint64_t max_bytes) {
  if (header.depth > uint32_t(kMaxOctreeDepth)) throw Error("leaf_boundary: octree too deep");
  const uint32_t n = 1u << header.depth;  // cells per axis; corners run 0 .. n (21 bits)
  // The octree's codes are sorted and unique already (no copy); anything else is copied first.
  std::vector<uint64_t> copy;
  const std::vector<uint64_t>* cells_in = &leaf_codes;
  if (!std::is_sorted(leaf_codes.begin(), leaf_codes.end()) ||
      std::adjacent_find(leaf_codes.begin(), leaf_codes.end()) != leaf_codes.end()) {
    copy = leaf_codes;
    std::sort(copy.begin(), copy.end());
    copy.erase(std::unique(copy.begin(), copy.end()), copy.end());
    cells_in = &copy;
  }
  const std::vector<uint64_t>& cells = *cells_in;
  auto filled = [&](int64_t x, int64_t y, int64_t z) {
    if (x < 0 || y < 0 || z < 0 || x >= int64_t(n) || y >= int64_t(n) || z >= int64_t(n))
      return false;
    return std::binary_search(cells.begin(), cells.end(),
                              morton_encode(uint32_t(x), uint32_t(y), uint32_t(z)));
  };
  // Pass 0 counts the quads (nothing allocated), pass 1 writes their corner keys, four per quad,
  // in output order.
  std::vector<uint64_t> quad_keys;
  for (int pass = 0; pass < 2; ++pass) {
    uint64_t quads = 0;
    for (const uint64_t code : cells) {
      uint32_t c[3];
      morton_decode(code, c[0], c[1], c[2]);
      if (c[0] >= n || c[1] >= n || c[2] >= n)
        throw Error("leaf_boundary: a leaf code lies outside the grid");
      for (int a = 0; a < 3; ++a) {
        const int u = (a + 1) % 3, v = (a + 2) % 3;  // e_u x e_v = e_a (right-handed, cyclic)
        for (int side = 0; side < 2; ++side) {       // 0: the -a face, 1: the +a face
          int64_t nb[3] = {c[0], c[1], c[2]};
          nb[a] += side ? 1 : -1;
          if (filled(nb[0], nb[1], nb[2])) continue;
          ++quads;
          if (pass == 0) continue;
          uint32_t p[4][3];
          for (auto& q : p)
            for (int k = 0; k < 3; ++k) q[k] = c[k];
          for (auto& q : p) q[a] += uint32_t(side);
          // Counter-clockwise seen from outside: +a face p0, p0 + e_u, p0 + e_u + e_v, p0 + e_v
          // (normal (e_u x e_v) = +a); the -a face in the reverse turn.
          const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
          for (int i = 0; i < 4; ++i) {
            const int j = side ? i : (4 - i) % 4;
            p[i][u] += uint32_t(du[j]);
            p[i][v] += uint32_t(dv[j]);
            quad_keys.push_back(boundary_corner_key(p[i][0], p[i][1], p[i][2]));
          }
        }
      }
    }
    if (pass == 0) {
      if (quads > uint64_t(UINT32_MAX) || quads * kBoundaryQuadBytes > max_bytes)
        throw Error("the leaves' boundary (" + std::to_string(quads) + " quads) needs " +
                    mib(quads * kBoundaryQuadBytes) + " or more, over the " + mib(max_bytes) +
                    " the memory budget leaves (a coarser --res, or more --max-memory-mb)");
      quad_keys.reserve(size_t(quads) * 4);
    }
  }
  BoundaryMesh mesh;
  mesh.corner_keys = quad_keys;
  std::sort(mesh.corner_keys.begin(), mesh.corner_keys.end());
  mesh.corner_keys.erase(std::unique(mesh.corner_keys.begin(), mesh.corner_keys.end()),
                         mesh.corner_keys.end());
  mesh.corner_keys.shrink_to_fit();
  const uint64_t vertices = mesh.corner_keys.size();
  if (vertices > uint64_t(UINT32_MAX)) throw Error("leaf_boundary: too many vertices");
  if (uint64_t(quad_keys.size() / 4) * kBoundaryQuadBytes + vertices * 32 > max_bytes)
    throw Error("the leaves' boundary (" + std::to_string(quad_keys.size() / 4) + " quads, " +
                std::to_string(vertices) + " vertices) needs more than the " + mib(max_bytes) +
                " the memory budget leaves (a coarser --res, or more --max-memory-mb)");
  mesh.vertices.reserve(mesh.corner_keys.size());
  const double r = header.resolution;
  const uint64_t mask = (uint64_t(1) << 21) - 1;
  for (const uint64_t k : mesh.corner_keys)
    mesh.vertices.push_back(Vec3d(header.root_min.x + double(k & mask) * r,
                                  header.root_min.y + double((k >> 21) & mask) * r,
                                  header.root_min.z + double((k >> 42) & mask) * r));
  mesh.quads.resize(quad_keys.size() / 4);
  for (size_t i = 0; i < quad_keys.size(); ++i) {
    const auto it =
        std::lower_bound(mesh.corner_keys.begin(), mesh.corner_keys.end(), quad_keys[i]);
    mesh.quads[i / 4][i % 4] = uint32_t(it - mesh.corner_keys.begin());
  }
  return mesh;
}

bool write_boundary_obj(std::FILE* out, const BoundaryMesh& mesh, const OctreeHeader& header,
                        uint32_t leaf_count) {
  bool ok =
      std::fprintf(out,
                   "# octocloud leaf boundary: %u leaves, resolution %.17g, %zu vertices, "
                   "%zu quads (outward, closed; edges shared by leaves touching only along "
                   "them are non-manifold)\n",
                   leaf_count, header.resolution, mesh.vertices.size(), mesh.quads.size()) > 0;
  for (const Vec3d& p : mesh.vertices)
    ok = ok && std::fprintf(out, "v %.17g %.17g %.17g\n", p.x, p.y, p.z) > 0;
  for (const auto& q : mesh.quads)
    ok = ok && std::fprintf(out, "f %u %u %u %u\n", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1) > 0;
  return ok;
}

}  // namespace oc
