// export-leaves --boundary (octree/leaf_boundary.h): on hand-made leaf sets and the bunny, the
// mesh is closed and consistently oriented (every edge used as often in each direction: once for
// a manifold edge, twice where two leaves touch only along it), every quad separates a filled
// from an empty cell with its normal pointing into the empty one, the signed volume by the
// divergence theorem is leaf_count * r^3, the quad count is the count of filled/empty neighbour
// pairs, and the output is deterministic (also through the real binary's OBJ file).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "base/check.h"
#include "octree/build.h"
#include "octree/leaf_boundary.h"
#include "octree/morton.h"
#include "test_helpers.h"

namespace oc {
namespace {

using Cell = std::tuple<int64_t, int64_t, int64_t>;

OctreeHeader grid_header(uint32_t depth, double r) {
  OctreeHeader h;
  h.depth = depth;
  h.resolution = r;
  h.root_size = r * double(1u << depth);
  h.root_min = Vec3d(-0.3125, 0.0625, 0.71875);  // off the origin, exact in binary
  return h;
}

std::vector<uint64_t> codes_of(const std::set<Cell>& cells) {
  std::vector<uint64_t> codes;
  for (const auto& [x, y, z] : cells)
    codes.push_back(morton_encode(uint32_t(x), uint32_t(y), uint32_t(z)));
  return codes;
}

std::set<Cell> cells_of(const std::vector<uint64_t>& codes) {
  std::set<Cell> cells;
  for (uint64_t c : codes) {
    uint32_t x, y, z;
    morton_decode(c, x, y, z);
    cells.insert({x, y, z});
  }
  return cells;
}

// Independent counts by brute force over a std::set of cells.
size_t neighbour_pairs(const std::set<Cell>& cells) {
  size_t n = 0;
  for (const auto& [x, y, z] : cells)
    for (int a = 0; a < 3; ++a)
      for (int s = -1; s <= 1; s += 2) {
        int64_t p[3] = {x, y, z};
        p[a] += s;
        n += !cells.count({p[0], p[1], p[2]});
      }
  return n;
}
// Grid edges with two filled cells diagonally across them and the other two empty.
size_t diagonal_edges(const std::set<Cell>& cells) {
  size_t n = 0;
  for (const auto& [x, y, z] : cells)
    for (int a = 0; a < 3; ++a) {
      const int u = (a + 1) % 3, v = (a + 2) % 3;
      for (int dv = -1; dv <= 1; dv += 2) {
        int64_t pu[3] = {x, y, z}, pv[3] = {x, y, z}, pd[3] = {x, y, z};
        pu[u] += 1;
        pv[v] += dv;
        pd[u] += 1;
        pd[v] += dv;
        n += cells.count({pd[0], pd[1], pd[2]}) && !cells.count({pu[0], pu[1], pu[2]}) &&
             !cells.count({pv[0], pv[1], pv[2]});
      }
    }
  return n;
}

struct Checked {
  size_t nonmanifold_edges = 0;
  double volume = 0.0;
};

// Closed and consistent, quads unit squares on the grid, normals from filled to empty.
Checked check_mesh(const BoundaryMesh& m, const std::set<Cell>& cells, const OctreeHeader& h) {
  Checked out;
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  const double r = h.resolution;
  for (const auto& q : m.quads) {
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(q[i], m.vertices.size());
      ++directed[{q[i], q[(i + 1) % 4]}];
    }
    const Vec3d a = m.vertices[q[0]], b = m.vertices[q[1]], c = m.vertices[q[2]],
                d = m.vertices[q[3]];
    // Signed volume: two triangles per quad, det(p0, p1, p2) / 6 relative to the root corner.
    const Vec3d o = h.root_min;
    out.volume += dot(a - o, cross(b - o, c - o)) / 6.0 + dot(a - o, cross(c - o, d - o)) / 6.0;
    // A unit square: all four sides r long.
    EXPECT_NEAR(length(b - a), r, 1e-12);
    EXPECT_NEAR(length(c - b), r, 1e-12);
    EXPECT_NEAR(length(d - c), r, 1e-12);
    EXPECT_NEAR(length(a - d), r, 1e-12);
    // Normal by the right-hand rule, from the filled cell into the empty one.
    const Vec3d n = normalize(cross(c - a, d - b));
    const Vec3d centre = (a + b + c + d) * 0.25;
    auto cell_at = [&](Vec3d p) {
      const Vec3d g = (p - h.root_min) * (1.0 / r);
      return Cell{int64_t(std::floor(g.x)), int64_t(std::floor(g.y)), int64_t(std::floor(g.z))};
    };
    EXPECT_TRUE(cells.count(cell_at(centre - n * (0.5 * r))));
    EXPECT_FALSE(cells.count(cell_at(centre + n * (0.5 * r))));
  }
  for (const auto& [e, count] : directed) {
    const auto back = directed.find({e.second, e.first});
    const int reverse = back == directed.end() ? 0 : back->second;
    EXPECT_EQ(count, reverse) << "edge " << e.first << "-" << e.second;
    EXPECT_TRUE(count == 1 || count == 2) << count;
    if (e.first < e.second && count == 2) ++out.nonmanifold_edges;
  }
  // Every vertex is used (and only once as a key).
  std::vector<int> used(m.vertices.size(), 0);
  for (const auto& q : m.quads)
    for (uint32_t v : q) used[v] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 1), ptrdiff_t(m.vertices.size()));
  EXPECT_TRUE(std::is_sorted(m.corner_keys.begin(), m.corner_keys.end()));
  EXPECT_EQ(std::adjacent_find(m.corner_keys.begin(), m.corner_keys.end()), m.corner_keys.end());
  return out;
}

void check_cells(const std::set<Cell>& cells, uint32_t depth, double r, size_t want_quads,
                 size_t want_nonmanifold) {
  const OctreeHeader h = grid_header(depth, r);
  const BoundaryMesh m = leaf_boundary(codes_of(cells), h);
  const Checked c = check_mesh(m, cells, h);
  EXPECT_EQ(m.quads.size(), neighbour_pairs(cells));
  EXPECT_EQ(m.quads.size(), want_quads);
  EXPECT_EQ(c.nonmanifold_edges, diagonal_edges(cells));
  EXPECT_EQ(c.nonmanifold_edges, want_nonmanifold);
  EXPECT_NEAR(c.volume, double(cells.size()) * r * r * r, 1e-12 * double(cells.size()) * r * r * r);
}

TEST(LeafBoundary, SingleLeaf) {
  check_cells({{1, 2, 3}}, 2, 0.25, 6, 0);
  const BoundaryMesh m = leaf_boundary(codes_of({{1, 2, 3}}), grid_header(2, 0.25));
  EXPECT_EQ(m.vertices.size(), 8u);
  // World coordinates: root_min + corner * r.
  EXPECT_EQ(m.vertices[0].x, -0.3125 + 0.25);
  EXPECT_EQ(m.vertices[0].y, 0.0625 + 0.5);
  EXPECT_EQ(m.vertices[0].z, 0.71875 + 0.75);
}

TEST(LeafBoundary, SingleLeafAtTheGridsCorners) {
  check_cells({{0, 0, 0}}, 0, 1.0, 6, 0);  // depth 0: the root is the leaf
  check_cells({{0, 0, 0}, {3, 3, 3}}, 2, 0.5, 12, 0);
}

TEST(LeafBoundary, PairShareAFace) {
  check_cells({{0, 0, 0}, {1, 0, 0}}, 1, 0.5, 10, 0);
  check_cells({{2, 1, 1}, {2, 2, 1}}, 2, 0.5, 10, 0);
  check_cells({{2, 1, 1}, {2, 1, 2}}, 2, 0.5, 10, 0);
  const BoundaryMesh m = leaf_boundary(codes_of({{0, 0, 0}, {1, 0, 0}}), grid_header(1, 0.5));
  EXPECT_EQ(m.vertices.size(), 12u);  // the shared face's four corners once
}

TEST(LeafBoundary, LShape) {
  check_cells({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 2, 0.125, 14, 0);
  check_cells({{1, 1, 1}, {2, 1, 1}, {2, 1, 2}, {2, 1, 3}}, 2, 0.125, 18, 0);
}

TEST(LeafBoundary, BoxWithAHollowCell) {
  std::set<Cell> solid, shell;
  for (int z = 1; z <= 3; ++z)
    for (int y = 1; y <= 3; ++y)
      for (int x = 1; x <= 3; ++x) {
        solid.insert({x, y, z});
        if (!(x == 2 && y == 2 && z == 2)) shell.insert({x, y, z});
      }
  check_cells(solid, 3, 0.1, 54, 0);
  check_cells(shell, 3, 0.1, 60, 0);  // the cavity's six faces, facing into it
}

TEST(LeafBoundary, EdgeAndCornerContacts) {
  // Two leaves along an edge only: 12 quads, the edge used by four (two each way).
  check_cells({{0, 0, 0}, {1, 1, 0}}, 1, 0.5, 12, 1);
  check_cells({{0, 0, 0}, {0, 1, 1}}, 1, 0.5, 12, 1);
  // Only at a corner: closed, no non-manifold edge, one vertex shared by both cubes.
  check_cells({{0, 0, 0}, {1, 1, 1}}, 1, 0.5, 12, 0);
  const BoundaryMesh m = leaf_boundary(codes_of({{0, 0, 0}, {1, 1, 1}}), grid_header(1, 0.5));
  EXPECT_EQ(m.vertices.size(), 15u);
}

TEST(LeafBoundary, RandomCellsAreClosed) {
  std::mt19937 rng(7);
  for (int round = 0; round < 20; ++round) {
    std::set<Cell> cells;
    std::uniform_int_distribution<int> c(0, 7);
    const int n = 1 + round * 10;
    for (int i = 0; i < n; ++i) cells.insert({c(rng), c(rng), c(rng)});
    const OctreeHeader h = grid_header(3, 0.0625);
    const BoundaryMesh m = leaf_boundary(codes_of(cells), h);
    const Checked k = check_mesh(m, cells, h);
    EXPECT_EQ(m.quads.size(), neighbour_pairs(cells));
    EXPECT_EQ(k.nonmanifold_edges, diagonal_edges(cells));
    EXPECT_NEAR(k.volume, double(cells.size()) * std::pow(0.0625, 3), 1e-15 * n);
  }
}

TEST(LeafBoundary, InputOrderAndDuplicatesDoNotMatter) {
  std::set<Cell> cells = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {3, 2, 1}, {2, 2, 2}};
  const OctreeHeader h = grid_header(2, 0.25);
  std::vector<uint64_t> codes = codes_of(cells);
  const BoundaryMesh a = leaf_boundary(codes, h);
  std::reverse(codes.begin(), codes.end());
  codes.push_back(codes.front());
  const BoundaryMesh b = leaf_boundary(codes, h);
  EXPECT_EQ(a.quads, b.quads);
  EXPECT_EQ(a.corner_keys, b.corner_keys);
}

TEST(LeafBoundary, CodeOutsideTheGridIsRefused) {
  EXPECT_THROW(leaf_boundary({morton_encode(4, 0, 0)}, grid_header(2, 0.25)), Error);
}

TEST(LeafBoundary, OverTheMemoryBudgetIsRefusedBeforeAllocating) {
  const std::set<Cell> cells = {{0, 0, 0}, {1, 0, 0}};  // 10 quads, 12 vertices
  const OctreeHeader h = grid_header(1, 0.5);
  try {
    leaf_boundary(codes_of(cells), h, 10 * kBoundaryQuadBytes - 1);
    FAIL() << "no refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("10 quads"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("memory budget"), std::string::npos) << e.what();
  }
  EXPECT_THROW(leaf_boundary(codes_of(cells), h, 10 * kBoundaryQuadBytes + 12 * 32 - 1), Error);
  EXPECT_EQ(leaf_boundary(codes_of(cells), h, 10 * kBoundaryQuadBytes + 12 * 32).quads.size(), 10u);
}

class BunnyBoundary : public ::testing::TestWithParam<Fill> {};

TEST_P(BunnyBoundary, ClosedWithTheLeavesVolume) {
  BuildOptions o;
  o.resolution = 0.05;
  o.fill = GetParam();
  const Octree t = build_octree(load_mesh(test::asset("bunny.obj")), o);
  const std::set<Cell> cells = cells_of(t.leaf_codes);
  ASSERT_EQ(cells.size(), t.header.leaf_count);
  const BoundaryMesh m = leaf_boundary(t);
  const Checked c = check_mesh(m, cells, t.header);
  EXPECT_EQ(m.quads.size(), neighbour_pairs(cells));
  EXPECT_EQ(c.nonmanifold_edges, diagonal_edges(cells));
  const double want = double(t.header.leaf_count) * 0.05 * 0.05 * 0.05;
  EXPECT_NEAR(c.volume, want, 1e-12 * want);
  const BoundaryMesh again = leaf_boundary(t);
  EXPECT_EQ(m.quads, again.quads);
  EXPECT_EQ(m.corner_keys, again.corner_keys);
  std::printf("bunny r = 0.05 %s: %u leaves, %zu quads, %zu vertices, %zu non-manifold edges\n",
              fill_name(GetParam()), t.header.leaf_count, m.quads.size(), m.vertices.size(),
              c.nonmanifold_edges);
}

INSTANTIATE_TEST_SUITE_P(Fills, BunnyBoundary, ::testing::Values(Fill::Shell, Fill::Solid),
                         [](const auto& info) { return std::string(fill_name(info.param)); });

// The real binary's OBJ: parsed back, the same vertices (%.17g round-trips) and quads, the same
// volume therefore, and the same bytes on a second run.
std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(LeafBoundary, BinaryWritesTheSameMeshTwice) {
  const std::string dir = ::testing::TempDir();
  const std::string a = dir + "/oc_boundary_a.obj", b = dir + "/oc_boundary_b.obj";
  for (const std::string& out : {a, b}) {
    const std::string cmd = std::string("'") + OC_BINARY_PATH + "' export-leaves --model '" +
                            test::asset("bunny.obj") +
                            "' --res 0.05 --fill solid --boundary --out '" + out + "' 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  const std::string text = read_all(a);
  EXPECT_EQ(text, read_all(b));
  BuildOptions o;
  o.resolution = 0.05;
  o.fill = Fill::Solid;
  const Octree t = build_octree(load_mesh(test::asset("bunny.obj")), o);
  const BoundaryMesh m = leaf_boundary(t);
  BoundaryMesh parsed;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "v") {
      Vec3d p;
      l >> p.x >> p.y >> p.z;
      parsed.vertices.push_back(p);
    } else if (tag == "f") {
      std::array<uint32_t, 4> q;
      for (auto& i : q) {
        l >> i;
        ASSERT_GE(i, 1u);
        --i;
      }
      std::string extra;
      EXPECT_FALSE(l >> extra) << "a quad has four indices";
      parsed.quads.push_back(q);
    } else {
      EXPECT_EQ(tag, "#");
    }
  }
  ASSERT_EQ(parsed.vertices.size(), m.vertices.size());
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    EXPECT_EQ(parsed.vertices[i].x, m.vertices[i].x);
    EXPECT_EQ(parsed.vertices[i].y, m.vertices[i].y);
    EXPECT_EQ(parsed.vertices[i].z, m.vertices[i].z);
  }
  EXPECT_EQ(parsed.quads, m.quads);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

}  // namespace
}  // namespace oc
