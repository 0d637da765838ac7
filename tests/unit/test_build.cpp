// Builder: coverage of every triangle, no empty leaf, counts equal to a brute-force
// voxelisation, solid fill closed on closed meshes, node layout, budget and bad options.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <set>
#include <unordered_set>

#include "base/check.h"
#include "octree/build.h"
#include "octree/morton.h"
#include "octree/tri_box.h"
#include "test_helpers.h"

namespace oc {
namespace {

BuildOptions opts(double r, Fill f = Fill::Shell) {
  BuildOptions o;
  o.resolution = r;
  o.fill = f;
  return o;
}

// Brute force: every cell of the grid against every triangle.
std::set<uint64_t> brute_shell(const Mesh& m, const Octree& t) {
  const NormalizedMesh nm = normalize_mesh(m);
  const uint32_t n = 1u << t.header.depth;
  const double r = t.header.resolution;
  std::set<uint64_t> cells;
  for (uint32_t z = 0; z < n; ++z)
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x) {
        // Cell units: cell (x, y, z) is the box [x, x+1] x [y, y+1] x [z, z+1].
        const Vec3d c(x + 0.5, y + 0.5, z + 0.5);
        for (const auto& tri : m.triangles) {
          const Vec3d a = (nm.positions[tri[0]] - t.header.root_min) * (1.0 / r),
                      b = (nm.positions[tri[1]] - t.header.root_min) * (1.0 / r),
                      d = (nm.positions[tri[2]] - t.header.root_min) * (1.0 / r);
          if (tri_box_overlap(c, Vec3d(0.5), a, b, d)) {
            cells.insert(morton_encode(x, y, z));
            break;
          }
        }
      }
  return cells;
}

size_t brute_node_count(const std::set<uint64_t>& leaves, uint32_t depth) {
  size_t total = 0;
  std::set<uint64_t> level = leaves;
  for (uint32_t l = depth; l > 0; --l) {
    std::set<uint64_t> up;
    for (uint64_t c : level) up.insert(c >> 3);
    total += up.size();
    level = up;
  }
  return total;
}

TEST(Builder, MatchesBruteForceVoxelisation) {
  const Mesh sphere = test::make_sphere(12, 16);
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  const Mesh box = test::make_box(Vec3(-1, -0.5f, -0.25f), Vec3(1, 0.5f, 0.25f));
  for (const auto& [mesh, r] : std::vector<std::pair<const Mesh*, double>>{{&sphere, 0.1},
                                                                           {&sphere, 0.26},
                                                                           {&bunny, 0.1},
                                                                           {&box, 0.125},
                                                                           {&box, 1.0},
                                                                           {&sphere, 0.07}}) {
    const Octree t = build_octree(*mesh, opts(r));
    const std::set<uint64_t> expect = brute_shell(*mesh, t);
    const std::set<uint64_t> got(t.leaf_codes.begin(), t.leaf_codes.end());
    EXPECT_EQ(got.size(), t.leaf_codes.size()) << "duplicate leaves";
    EXPECT_EQ(got, expect) << mesh->source << " r=" << r;
    EXPECT_EQ(t.header.leaf_count, expect.size());
    EXPECT_EQ(t.header.node_count, brute_node_count(expect, t.header.depth))
        << mesh->source << " r=" << r;
  }
}

TEST(Builder, EveryTriangleIsCoveredAndNoLeafIsEmpty) {
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  for (double r : {0.02, 0.05, 0.3}) {
    const Octree t = build_octree(bunny, opts(r));
    const NormalizedMesh nm = normalize_mesh(bunny);
    std::unordered_set<uint64_t> leaves(t.leaf_codes.begin(), t.leaf_codes.end());
    const uint32_t n = 1u << t.header.depth;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    // Points on every triangle: each lies in a leaf (one of the cells whose closed box holds it).
    for (const auto& tri : bunny.triangles) {
      for (int s = 0; s < 6; ++s) {
        double a = u(rng), b = u(rng);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        if (s < 3) a = (s == 1), b = (s == 2);  // the vertices themselves
        const Vec3d p = nm.positions[tri[0]] * (1 - a - b) + nm.positions[tri[1]] * a +
                        nm.positions[tri[2]] * b;
        const Vec3d q = (p - t.header.root_min) * (1.0 / r);
        bool found = false;
        for (int c = 0; c < 8 && !found; ++c) {
          int64_t idx[3];
          for (int k = 0; k < 3; ++k) {
            // On (or within rounding of) a cell face, the point lies in both closed cells.
            const double fl = std::floor(q[k]), fr = q[k] - fl;
            const int64_t alt = fr < 1e-9 ? -1 : (fr > 1 - 1e-9 ? 1 : 0);
            idx[k] = int64_t(fl) + ((c >> k & 1) ? alt : 0);
            idx[k] = std::clamp<int64_t>(idx[k], 0, n - 1);
          }
          found =
              leaves.count(morton_encode(uint32_t(idx[0]), uint32_t(idx[1]), uint32_t(idx[2]))) > 0;
        }
        ASSERT_TRUE(found) << "r=" << r << " a point of a triangle lies in no leaf";
      }
    }
    // No empty leaf: each overlaps some triangle (in cell units, as the builder tests).
    auto cell_units = [&](const Vec3d& p) { return (p - t.header.root_min) * (1.0 / r); };
    for (uint32_t i = 0; i < t.header.leaf_count; ++i) {
      uint32_t x, y, z;
      morton_decode(t.leaf_codes[i], x, y, z);
      bool any = false;
      for (const auto& tri : bunny.triangles)
        if (tri_box_overlap(Vec3d(x + 0.5, y + 0.5, z + 0.5), Vec3d(0.5),
                            cell_units(nm.positions[tri[0]]), cell_units(nm.positions[tri[1]]),
                            cell_units(nm.positions[tri[2]]))) {
          any = true;
          break;
        }
      ASSERT_TRUE(any) << "leaf " << i << " overlaps no triangle (r=" << r << ")";
    }
  }
}

// Point in a closed polyhedron by parity along +x (double; a slightly tilted ray avoids edges).
bool inside_mesh(const NormalizedMesh& nm, const Vec3d& p) {
  const Vec3d d = normalize(Vec3d(1.0, 1e-4 * std::sqrt(2.0), 1e-4 * std::sqrt(3.0)));
  int crossings = 0;
  for (const auto& tri : *nm.triangles) {
    const Vec3d a = nm.positions[tri[0]], b = nm.positions[tri[1]], c = nm.positions[tri[2]];
    const Vec3d e1 = b - a, e2 = c - a, h = cross(d, e2);
    const double det = dot(e1, h);
    if (std::fabs(det) < 1e-300) continue;
    const Vec3d s = p - a;
    const double uu = dot(s, h) / det;
    if (uu < 0 || uu > 1) continue;
    const Vec3d q = cross(s, e1);
    const double vv = dot(d, q) / det;
    if (vv < 0 || uu + vv > 1) continue;
    if (dot(e2, q) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

TEST(Builder, SolidFillIsClosedOnClosedMeshes) {
  const Mesh sphere = test::make_sphere(20, 28);
  const Mesh box = test::make_box(Vec3(-1, -0.6f, -0.3f), Vec3(1, 0.6f, 0.3f));
  for (const auto& [mesh, r] : std::vector<std::pair<const Mesh*, double>>{
           {&sphere, 1.0 / 32}, {&sphere, 0.07}, {&box, 0.05}}) {
    const Octree shell = build_octree(*mesh, opts(r, Fill::Shell));
    const Octree solid = build_octree(*mesh, opts(r, Fill::Solid));
    const NormalizedMesh nm = normalize_mesh(*mesh);
    std::unordered_set<uint64_t> s(solid.leaf_codes.begin(), solid.leaf_codes.end());
    std::unordered_set<uint64_t> sh(shell.leaf_codes.begin(), shell.leaf_codes.end());
    for (uint64_t c : shell.leaf_codes) ASSERT_TRUE(s.count(c)) << "solid must contain the shell";
    const uint32_t n = 1u << solid.header.depth;
    size_t interior = 0;
    for (uint32_t z = 0; z < n; ++z)
      for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
          const uint64_t code = morton_encode(x, y, z);
          const Vec3d c = leaf_grid(solid.header).cell_center(x, y, z);
          const bool in = inside_mesh(nm, c);
          if (in) {
            ++interior;
            ASSERT_TRUE(s.count(code))
                << mesh->source << " r=" << r << ": inside cell missing from the solid fill";
          } else if (!sh.count(code)) {
            ASSERT_FALSE(s.count(code))
                << mesh->source << " r=" << r << ": outside cell in the solid fill";
          }
        }
    EXPECT_GT(interior, 0u);
    EXPECT_GT(solid.header.leaf_count, shell.header.leaf_count);
  }
}

TEST(Builder, SolidFillToleratesTheOpenBunny) {
  // The npm bunny has holes in its base; the majority vote must still fill its body.
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  const Octree shell = build_octree(bunny, opts(0.02, Fill::Shell));
  const Octree solid = build_octree(bunny, opts(0.02, Fill::Solid));
  EXPECT_GT(solid.header.leaf_count, shell.header.leaf_count * 2);
  // The body's centre is inside.
  std::unordered_set<uint64_t> s(solid.leaf_codes.begin(), solid.leaf_codes.end());
  const NormalizedMesh nm = normalize_mesh(bunny);
  const Vec3d q = (Vec3d(0.0, -0.15, 0.0) - solid.header.root_min) * (1.0 / 0.02);
  EXPECT_TRUE(s.count(morton_encode(uint32_t(q.x), uint32_t(q.y), uint32_t(q.z))));
  // Nothing far outside the model's box.
  for (uint32_t i = 0; i < solid.header.leaf_count; ++i) {
    Vec3d lo, hi;
    solid.leaf_box(i, lo, hi);
    EXPECT_LE(std::fabs(lo.x), 0.52);
    EXPECT_LE(std::fabs(hi.y), 0.52);
  }
}

TEST(Builder, NodeLayoutIsFlatContiguousAndMortonOrdered) {
  static_assert(sizeof(OctreeNode) == 8);
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  const Octree t = build_octree(bunny, opts(0.02));
  ASSERT_EQ(t.header.depth, 6u);  // 0.02 * 64 = 1.28 >= 1 > 0.64
  EXPECT_DOUBLE_EQ(t.header.root_size, 0.02 * 64);
  EXPECT_EQ(t.bytes(), t.nodes.size() * 8);
  // Walk the tree: every node has children, child ranges tile the next level in order.
  std::vector<uint64_t> level_codes = {0};
  size_t begin = 0;
  for (uint32_t l = 0; l < t.header.depth; ++l) {
    std::vector<uint64_t> next;
    size_t expect_first = 0;
    for (size_t i = 0; i < level_codes.size(); ++i) {
      const OctreeNode& n = t.nodes[begin + i];
      ASSERT_NE(n.child_mask, 0) << "empty node";
      const size_t base = (l + 1 == t.header.depth) ? 0 : begin + level_codes.size();
      ASSERT_EQ(n.first_child, base + expect_first) << "children not contiguous";
      for (int c = 0; c < 8; ++c)
        if (n.child_mask >> c & 1) next.push_back(level_codes[i] << 3 | uint64_t(c));
      expect_first += size_t(__builtin_popcount(n.child_mask));
    }
    begin += level_codes.size();
    level_codes = next;
  }
  EXPECT_EQ(begin, t.nodes.size());
  EXPECT_EQ(level_codes, t.leaf_codes);  // leaves in Morton order, numbered as the tree says
}

TEST(Builder, DepthFollowsResolution) {
  const Mesh sphere = test::make_sphere(8, 8);
  EXPECT_EQ(build_octree(sphere, opts(1.0)).header.depth, 0u);
  EXPECT_EQ(build_octree(sphere, opts(1.0)).header.leaf_count, 1u);
  EXPECT_EQ(build_octree(sphere, opts(2.5)).header.depth, 0u);
  EXPECT_EQ(build_octree(sphere, opts(0.5)).header.depth, 1u);
  EXPECT_EQ(build_octree(sphere, opts(0.3)).header.depth, 2u);
  EXPECT_EQ(build_octree(sphere, opts(0.03)).header.depth, 6u);   // 1.92
  EXPECT_EQ(build_octree(sphere, opts(0.015)).header.depth, 7u);  // 1.92
  EXPECT_EQ(depth_for_resolution(0.005), 8u);                     // 1.28
}

TEST(Builder, RefusesBadResolutions) {
  const Mesh sphere = test::make_sphere(8, 8);
  for (double r : {0.0, -1.0, double(NAN), double(INFINITY), 1e-9}) {
    try {
      build_octree(sphere, opts(r));
      FAIL() << "resolution " << r << " accepted";
    } catch (const Error& e) {
      EXPECT_TRUE(std::string(e.what()).find("resolution") != std::string::npos) << e.what();
    }
  }
}

TEST(Builder, RefusesOverBudgetBeforeAllocating) {
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  BuildOptions o = opts(1e-5, Fill::Solid);  // would be ~10^14 leaves
  o.max_octree_mb = 4096;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    build_octree(bunny, o);
    FAIL() << "accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("estimated"), std::string::npos) << m;
    EXPECT_NE(m.find("MiB"), std::string::npos) << m;
    EXPECT_NE(m.find("budget"), std::string::npos) << m;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  // A small budget refuses an ordinary resolution too, and a generous one accepts it.
  o = opts(0.02);
  o.max_octree_mb = 0.01;
  EXPECT_THROW(build_octree(bunny, o), Error);
  o.max_octree_mb = 64;
  EXPECT_NO_THROW(build_octree(bunny, o));
}

TEST(Builder, CanBeCancelled) {
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  std::atomic<bool> cancel{true};
  BuildOptions o = opts(0.01);
  o.cancel = &cancel;
  try {
    build_octree(bunny, o);
    FAIL() << "not cancelled";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cancelled"), std::string::npos) << e.what();
  }
}

// Geometry exactly on a cell face: at resolutions that are not powers of two too, the cells on
// both sides of the face see it (closed cells), so flat models and box faces are never lost.
TEST(Builder, GeometryOnCellFacesIsKeptAtAnyResolution) {
  Mesh quad;
  quad.source = "quad";
  quad.positions = {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  for (double r : {0.1, 0.05, 0.03, 0.02, 0.125}) {
    const Octree t = build_octree(quad, opts(r));
    const uint32_t n = uint32_t(std::ceil(1.0 / r - 1e-9));  // cells across the quad
    EXPECT_GE(t.header.leaf_count, n * n) << "r=" << r;
  }
  // A cube at resolutions whose grid puts its faces on (or within rounding of) cell faces: every
  // point of every face lies in a leaf.
  const Mesh box = test::make_box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  for (double r : {0.1, 0.03, 0.125, 0.25}) {
    const Octree t = build_octree(box, opts(r));
    std::unordered_set<uint64_t> leaves(t.leaf_codes.begin(), t.leaf_codes.end());
    const int n = 1 << t.header.depth;
    auto covered = [&](const Vec3d& p) {
      const Vec3d q = (p - t.header.root_min) * (1.0 / r);
      for (int c = 0; c < 8; ++c) {
        int64_t idx[3];
        for (int k = 0; k < 3; ++k) {
          const double fl = std::floor(q[k]), fr = q[k] - fl;
          const int64_t alt = fr < 1e-9 ? -1 : (fr > 1 - 1e-9 ? 1 : 0);
          idx[k] = std::clamp<int64_t>(int64_t(fl) + ((c >> k & 1) ? alt : 0), 0, n - 1);
        }
        if (leaves.count(morton_encode(uint32_t(idx[0]), uint32_t(idx[1]), uint32_t(idx[2]))))
          return true;
      }
      return false;
    };
    for (int k = 0; k < 3; ++k)
      for (double side : {-0.5, 0.5})
        for (int i = 0; i <= 40; ++i)
          for (int j = 0; j <= 40; ++j) {
            Vec3d p;
            p[k] = side;
            p[(k + 1) % 3] = -0.5 + i / 40.0;
            p[(k + 2) % 3] = -0.5 + j / 40.0;
            ASSERT_TRUE(covered(p))
                << "r=" << r << " face point (" << p.x << ", " << p.y << ", " << p.z << ")";
          }
  }
}

// Work follows the cells near a triangle, not its bounding box: a long sliver and a zero-area
// triangle along the model's diagonal build fast at fine resolutions, and are covered.
TEST(Builder, SliversAndDegenerateTrianglesBuildFastAndAreCovered) {
  Mesh m;
  m.source = "slivers";
  m.positions = {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(1, 1, 1.001f), Vec3(0.5f, 0.5f, 0.5f)};
  m.triangles = {{0, 1, 2}, {0, 1, 3}};  // a sliver, and a zero-area triangle on the diagonal
  const auto t0 = std::chrono::steady_clock::now();
  const Octree t = build_octree(m, opts(0.0005));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(secs, 5.0);
  // The diagonal crosses about 3 cells per unit step of 2000 steps per axis: thousands of
  // leaves, not the 8e9 cells of its bounding box.
  EXPECT_GT(t.header.leaf_count, 2000u);
  EXPECT_LT(t.header.leaf_count, 40000u);
}

// The header's leaf box (the traversal's clip, octree/build.h leaf_clip_box) holds every leaf
// cell, and is at most one cell wider than the leaves' exact box on each side: on the bunny,
// a sphere and a box whose faces lie on cell planes (vertices on planes), both fills, several
// depths.
TEST(Builder, LeafBoxHoldsEveryLeafAndIsTight) {
  struct Model {
    const char* name;
    Mesh mesh;
  };
  std::vector<Model> models;
  models.push_back({"bunny", load_mesh(test::asset("bunny.obj"))});
  models.push_back({"sphere", test::make_sphere(24, 48)});
  models.push_back({"box on planes", test::make_box(Vec3(-0.25f), Vec3(0.25f))});
  for (const Model& m : models)
    for (Fill fill : {Fill::Shell, Fill::Solid})
      for (double r : {0.25, 0.125, 0.05, 0.02}) {
        BuildOptions o;
        o.resolution = r;
        o.fill = fill;
        const Octree t = build_octree(m.mesh, o);
        const CellBox &b = t.header.leaf_box, e = t.leaf_cells_box();
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(b.lo[k], e.lo[k]) << m.name << " r=" << r << " axis " << k;
          EXPECT_GE(b.hi[k], e.hi[k]) << m.name << " r=" << r << " axis " << k;
          EXPECT_LE(e.lo[k] - b.lo[k], 1u) << m.name << " r=" << r << " axis " << k;
          EXPECT_LE(b.hi[k] - e.hi[k], 1u) << m.name << " r=" << r << " axis " << k;
          EXPECT_LE(b.hi[k], 1u << t.header.depth);
        }
      }
}

}  // namespace
}  // namespace oc
