// The 64-tree (octree/tree64.h) and its traversal (octree/traversal.h):
// - every leaf is found by descending the 64-tree from the root along its cell, and every set
//   cell bit leads to a node (no empty node, no missing one), at every depth 0 .. 19;
// - the traversal visits the same leaves in the same order, with the same entry and exit
//   parameters bit for bit and the same cells, as the binary traversal it replaced
//   (octree/traversal_binary.h), on the hard ray families in float and double, both clips, trees
//   of depth 0 to 19 (odd and even), rays from inside leaves and aimed at leaves, and visitors
//   that stop early. The binary traversal is itself checked against the exact oracle
//   (test_traversal_exact.cpp runs the 64-tree; together they pin both).
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "../common/exact_rays.h"
#include "../common/traversal_oracle.h"
#include "octree/morton.h"
#include "octree/traversal.h"
#include "octree/traversal_binary.h"
#include "octree/tree64.h"

namespace oc {
namespace {

using namespace oc::test;

struct Visit {
  uint32_t leaf, cell[3];
  float t0, t1;
  bool operator==(const Visit& o) const {
    return leaf == o.leaf && std::memcmp(cell, o.cell, sizeof cell) == 0 &&
           std::memcmp(&t0, &o.t0, 4) == 0 && std::memcmp(&t1, &o.t1, 4) == 0;
  }
};

struct VisitLog {
  std::vector<Visit>* out;
  size_t stop_after = ~size_t(0);
  bool operator()(uint32_t leaf, float t0, float t1, const uint32_t* c) {
    out->push_back({leaf, {c[0], c[1], c[2]}, t0, t1});
    return out->size() < stop_after;
  }
};

// A thin sliver from (0, 0, 0) to (1, 1e-7, 0) and (1, 0, 1e-7): about three leaves a step along
// x at any resolution, so deep trees stay small.
Mesh sliver() {
  Mesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 1e-7f, 0), Vec3(1, 0, 1e-7f)};
  m.triangles = {{0, 1, 2}};
  m.source = "sliver";
  return m;
}

// The trees: the exact suite's cases (depths 0 .. 6) and slivers of depth 2 .. 19.
std::vector<Case>& trees() {
  static std::vector<Case> v = [] {
    std::vector<Case> t;
    for (const Case& c : cases()) t.push_back({c.tree, c.name});
    const Mesh s = sliver();
    for (int k : {2, 3, 4, 5, 7, 9, 12, 15, 18}) {
      BuildOptions o;
      o.resolution = std::ldexp(1.0, -k) * 0.999;
      t.push_back({build_octree(s, o), "sliver r=2^-" + std::to_string(k)});
    }
    return t;
  }();
  return v;
}

TEST(Tree64, EveryLeafFoundFromTheRootAndNoEmptyNode) {
  std::vector<uint32_t> depths;
  for (const Case& c : trees()) {
    const Octree& t = c.tree;
    const uint32_t depth = t.header.depth, levels = levels64(depth);
    depths.push_back(depth);
    const OctreeView view = t.view();
    // Descend for every leaf.
    size_t wrong = 0;
    for (uint32_t i = 0; i < t.header.leaf_count; ++i) {
      uint32_t cell[3];
      morton_decode(t.leaf_codes[i], cell[0], cell[1], cell[2]);
      OctreeBrick nd = load_node64(view, levels - 1, 0);
      uint32_t index = 0;
      bool found = true;
      for (int l = int(levels) - 1; l >= 0; --l) {
        const uint32_t bit = cell_bit(cell, 2u * uint32_t(l));
        if (!(nd.mask >> bit & 1ull)) {
          found = false;
          break;
        }
        index = nd.first_leaf + popcount64(nd.mask & ((1ull << bit) - 1ull));
        if (l > 0) nd = load_node64(view, uint32_t(l) - 1, index);
      }
      wrong += !(found && index == i);
    }
    EXPECT_EQ(wrong, 0u) << c.name;
    // Level m has as many nodes as there are distinct codes >> 6m at the leaves, and the set
    // bits of level m + 1 are exactly as many (every cell bit is one child).
    uint64_t bits_above = 1;  // the root
    size_t upper_seen = 0;
    for (int m = int(levels) - 1; m >= 0; --m) {
      uint64_t distinct = 0, last = ~0ull;
      for (uint64_t code : t.leaf_codes) {
        const uint64_t p = code >> (6 * uint32_t(m) + 6);
        if (p != last) ++distinct, last = p;
      }
      EXPECT_EQ(distinct, bits_above) << c.name << ", level " << m;
      const size_t count = m == 0 ? t.bricks.size() : size_t(distinct);
      const OctreeBrick* level = m == 0 ? t.bricks.data() : t.upper64.data() + upper_seen;
      uint64_t bits = 0;
      for (size_t i = 0; i < count; ++i) {
        EXPECT_NE(level[i].mask, 0ull) << c.name << ": an empty node at level " << m;
        bits += popcount64(level[i].mask);
      }
      if (m > 0) upper_seen += count;
      bits_above = bits;
    }
    EXPECT_EQ(bits_above, t.header.leaf_count) << c.name;
    EXPECT_EQ(upper_seen, t.upper64.size()) << c.name;
  }
  // Depths 0 .. 19 with both parities.
  bool odd = false, even = false, deep = false;
  for (uint32_t d : depths) {
    odd = odd || (d % 2 == 1 && d >= 3);
    even = even || (d % 2 == 0 && d >= 4);
    deep = deep || d >= 18;
  }
  EXPECT_TRUE(odd && even && deep);
}

// Both traversals on one ray; an empty string when they agree.
template <class RayType>
std::string differ(const OctreeView& view, const RayType& ray, float tmin, float tmax,
                   bool root_clip, size_t stop_after) {
  std::vector<Visit> a, b;
  VisitLog va{&a, stop_after}, vb{&b, stop_after};
  TraversalResult ra, rb;
  if (root_clip) {
    ra = traverse<RayType, VisitLog, true, false>(view, ray, tmin, tmax, va);
    rb = traverse_binary<RayType, VisitLog, true, false>(view, ray, tmin, tmax, vb);
  } else {
    ra = traverse(view, ray, tmin, tmax, va);
    rb = traverse_binary(view, ray, tmin, tmax, vb);
  }
  if (ra.completed == rb.completed && a == b) return "";
  std::string s = "64-tree " + std::to_string(a.size()) + " visits, binary " +
                  std::to_string(b.size()) + "; first difference at ";
  size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  s += std::to_string(i);
  if (i < a.size() && i < b.size())
    s += ": leaf " + std::to_string(a[i].leaf) + " [" + std::to_string(a[i].t0) + ", " +
         std::to_string(a[i].t1) + "] against leaf " + std::to_string(b[i].leaf) + " [" +
         std::to_string(b[i].t0) + ", " + std::to_string(b[i].t1) + "]";
  return s;
}

class Tree64Traversal : public ::testing::TestWithParam<int> {};

TEST_P(Tree64Traversal, SameVisitsAsTheBinaryTraversalBitForBit) {
  const Case& c = trees()[size_t(GetParam())];
  const OctreeView view = c.tree.view();
  const int per_family = 1500;
  std::atomic<long> rays{0}, failures{0};
  std::vector<std::string> shown(kFamilyCount + kdFamilyCount + 2);
  const int families = int(kFamilyCount) + int(kdFamilyCount) + 2;
  tbb::parallel_for(0, families, [&](int fam) {
    std::mt19937_64 rng(4242 + 17 * fam + 1000 * GetParam());
    RayMaker mf{{c.tree, rng}};
    RayMakerD md{{c.tree, std::mt19937_64(rng())}};
    for (int i = 0; i < per_family; ++i) {
      const bool root_clip = (i & 1) != 0;
      const size_t stop_after = (i % 5 == 0) ? size_t(1 + i % 7) : ~size_t(0);
      float tmin = 0.0f, tmax = INFINITY;
      std::string d;
      if (fam < int(kFamilyCount)) {
        const Ray ray = mf.make(fam, tmin, tmax);
        d = differ(view, ray, tmin, tmax, root_clip, stop_after);
      } else if (fam < int(kFamilyCount + kdFamilyCount)) {
        const RayD ray = md.make(fam - int(kFamilyCount), tmin, tmax);
        d = differ(view, ray, tmin, tmax, root_clip, stop_after);
      } else {  // from inside a leaf, or aimed at one from anywhere near the root
        const Vec3d target = mf.leaf_center();
        Vec3d lo, hi;
        c.tree.leaf_box(uint32_t(mf.ui(int(c.tree.header.leaf_count))), lo, hi);
        const Vec3d inside = lo + (hi - lo) * Vec3d(mf.u(), mf.u(), mf.u());
        const Vec3d o = fam == families - 2 ? inside : mf.outside(0.1 + 2.0 * mf.u());
        const Vec3d dir = fam == families - 2 ? mf.unit() : target - o;
        const RayD ray{o, dir};
        d = differ(view, ray, 0.0f, INFINITY, root_clip, stop_after);
      }
      ++rays;
      if (!d.empty() && failures++ < 5) shown[size_t(fam)] += d + "\n";
    }
  });
  std::string all;
  for (auto& s : shown) all += s;
  std::printf("[64-tree] %s (depth %u): %ld rays, %ld differ from the binary traversal\n",
              c.name.c_str(), c.tree.header.depth, rays.load(), failures.load());
  EXPECT_EQ(failures.load(), 0) << c.name << ":\n" << all;
}

INSTANTIATE_TEST_SUITE_P(Trees, Tree64Traversal, ::testing::Range(0, 16));

}  // namespace
}  // namespace oc
