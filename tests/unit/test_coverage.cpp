// Per-leaf coverage (BuildOptions::coverage): exact sub-cell counts on a box, the volume of a
// sphere, identical trees with and without it, determinism, the memory estimate and budget,
// cancellation and progress.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "base/check.h"
#include "octree/build.h"
#include "octree/morton.h"
#include "octree/resolution_budget.h"
#include "test_helpers.h"

namespace oc {
namespace {

BuildOptions cov_opts(double r, Fill f, bool coverage = true) {
  BuildOptions o;
  o.resolution = r;
  o.fill = f;
  o.coverage = coverage;
  return o;
}

// q for a count of inside sub-cells (0..64), as build.h states: round half up of 255 count / 64.
int q_of(int count) {
  return int(std::floor(255.0 * count / 64.0 + 0.5));
}

// Sub-cell centres of leaf cell `cell` along one axis (cell units, cell + (a + 0.5) / 4) strictly
// inside (lo, hi).
int samples_inside(uint32_t cell, double lo, double hi) {
  int n = 0;
  for (int a = 0; a < 4; ++a) {
    const double c = cell + (a + 0.5) / 4.0;
    n += (c > lo && c < hi) ? 1 : 0;
  }
  return n;
}

// Half sizes chosen so that at r = 0.15 (depth 3, root [-0.6, 0.6]^3) the faces lie, in cell units,
// at x = 0.667 and 7.333 (1 sample of 4 inside), y = 2.233 and 5.767 (3 of 4), z = 2.95 and 5.05
// (0 of 4: leaves the surface touches, none of their samples inside).
const Vec3 kBoxHalf(0.5f, 0.265f, 0.1575f);
constexpr double kBoxRes = 0.15;

TEST(Coverage, BoxLeavesHaveTheExactSubCellCounts) {
  const Mesh box = test::make_box(-kBoxHalf, kBoxHalf);
  const NormalizedMesh nm = normalize_mesh(box);
  for (Fill fill : {Fill::Shell, Fill::Solid}) {
    const Octree t = build_octree(box, cov_opts(kBoxRes, fill));
    ASSERT_EQ(t.header.depth, 3u);
    ASSERT_EQ(t.coverage.size(), t.leaf_codes.size());
    // The box's faces in cell units (the builder's frame: (p - root_min) / r).
    Vec3d lo(INFINITY), hi(-INFINITY);
    for (const Vec3d& p : nm.positions) {
      lo = vmin(lo, (p - t.header.root_min) * (1.0 / kBoxRes));
      hi = vmax(hi, (p - t.header.root_min) * (1.0 / kBoxRes));
    }
    std::map<int, int> histogram;
    for (size_t i = 0; i < t.leaf_codes.size(); ++i) {
      uint32_t c[3];
      morton_decode(t.leaf_codes[i], c[0], c[1], c[2]);
      int count = 1;
      for (int k = 0; k < 3; ++k) count *= samples_inside(c[k], lo[k], hi[k]);
      EXPECT_EQ(int(t.coverage[i]), q_of(count))
          << fill_name(fill) << " leaf " << c[0] << "," << c[1] << "," << c[2];
      ++histogram[t.coverage[i]];
    }
    // By hand: x-face leaves hold 1 x 4 x 4 = 16 samples (q 64), y-face leaves 4 x 3 x 4 = 48
    // (q = round(191.25) = 191), an x-y edge 1 x 3 x 4 = 12 (q = round(47.8) = 48); the z-face
    // leaves hold none (q 0).
    EXPECT_EQ(q_of(16), 64);
    EXPECT_EQ(q_of(48), 191);
    EXPECT_EQ(q_of(12), 48);
    EXPECT_EQ(q_of(32), 128);  // the half rounds up
    auto at = [&](uint32_t x, uint32_t y, uint32_t z) {
      const uint64_t code = morton_encode(x, y, z);
      for (size_t i = 0; i < t.leaf_codes.size(); ++i)
        if (t.leaf_codes[i] == code) return int(t.coverage[i]);
      return -1;
    };
    EXPECT_EQ(at(0, 3, 3), 64);   // an x face: 1 x 4 x 4
    EXPECT_EQ(at(3, 2, 3), 191);  // a y face: 4 x 3 x 4
    EXPECT_EQ(at(0, 2, 3), 48);   // an x-y edge: 1 x 3 x 4
    EXPECT_EQ(at(3, 3, 2), 0);    // z faces: shell leaves with no sample inside
    EXPECT_EQ(at(3, 3, 5), 0);
    EXPECT_EQ(at(0, 2, 2), 0);
    EXPECT_EQ(at(3, 3, 3), fill == Fill::Solid ? 255 : -1);  // interior: only in the solid fill
    EXPECT_GT(histogram[0], 0);
  }
}

TEST(Coverage, ThickBoxSolidInteriorIsFullAndFacesPartial) {
  // A box thick enough in every direction to have interior leaves: half sizes put the faces at
  // x = 0.667 / 7.333, y = 1.667 / 6.333, z = 2.567 / 5.433 cells (r = 0.15).
  const Vec3 half(0.5f, 0.35f, 0.215f);
  const Mesh box = test::make_box(-half, half);
  const Octree solid = build_octree(box, cov_opts(kBoxRes, Fill::Solid));
  std::map<uint64_t, int> q;
  for (size_t i = 0; i < solid.leaf_codes.size(); ++i) q[solid.leaf_codes[i]] = solid.coverage[i];
  // Leaf cells per axis and their samples inside: x 0..7 (1,4,4,4,4,4,4,1), y 1..6 (1,4,4,4,4,1),
  // z 2..5 (2,4,4,2).
  const int nx[8] = {1, 4, 4, 4, 4, 4, 4, 1}, ny[6] = {1, 4, 4, 4, 4, 1}, nz[4] = {2, 4, 4, 2};
  size_t expected_leaves = 0;
  for (uint32_t x = 0; x < 8; ++x)
    for (uint32_t y = 1; y <= 6; ++y)
      for (uint32_t z = 2; z <= 5; ++z) {
        ++expected_leaves;
        const uint64_t code = morton_encode(x, y, z);
        ASSERT_TRUE(q.count(code)) << x << "," << y << "," << z;
        EXPECT_EQ(q[code], q_of(nx[x] * ny[y - 1] * nz[z - 2])) << x << "," << y << "," << z;
      }
  EXPECT_EQ(solid.leaf_codes.size(), expected_leaves);
  EXPECT_EQ(q[morton_encode(3, 3, 3)], 255);
  EXPECT_EQ(q[morton_encode(0, 1, 2)], 8);    // a corner: 1 x 1 x 2 = 2 of 64, round(7.97)
  EXPECT_EQ(q[morton_encode(3, 1, 3)], 64);   // a y face: 4 x 1 x 4 = 16 of 64
  EXPECT_EQ(q[morton_encode(3, 3, 2)], 128);  // a z face: 4 x 4 x 2 = 32 of 64, 127.5 rounds up
}

// Volume enclosed by a closed, consistently wound mesh (divergence theorem), world units.
double mesh_volume(const NormalizedMesh& nm) {
  double v = 0.0;
  for (const auto& t : *nm.triangles)
    v += dot(nm.positions[t[0]], cross(nm.positions[t[1]], nm.positions[t[2]])) / 6.0;
  return std::fabs(v);
}

TEST(Coverage, SphereVolumeAndFullInterior) {
  const Mesh sphere = test::make_sphere(48, 96);
  const NormalizedMesh nm = normalize_mesh(sphere);
  const double volume = mesh_volume(nm);  // about 4/3 pi 0.5^3 = 0.5236
  EXPECT_NEAR(volume, 4.0 / 3.0 * M_PI * 0.125, 0.01);
  for (double r : {0.05, 0.02}) {
    const Octree solid = build_octree(sphere, cov_opts(r, Fill::Solid));
    const Octree shell = build_octree(sphere, cov_opts(r, Fill::Shell));
    double sum = 0.0;
    for (uint8_t q : solid.coverage) sum += q / 255.0 * r * r * r;
    EXPECT_NEAR(sum / volume, 1.0, 0.01) << "r " << r << ": " << sum << " vs " << volume;
    std::printf("sphere r %.2f: sum of coverage r^3 %.5f, mesh volume %.5f (%+.3f%%)\n", r, sum,
                volume, 100.0 * (sum / volume - 1.0));
    // Shell leaves: the same values as in the solid tree (coverage does not depend on the fill),
    // some partial; every other solid leaf is interior and fully inside.
    std::map<uint64_t, int> shell_q;
    int partial = 0;
    for (size_t i = 0; i < shell.leaf_codes.size(); ++i) {
      shell_q[shell.leaf_codes[i]] = shell.coverage[i];
      partial += (shell.coverage[i] > 0 && shell.coverage[i] < 255) ? 1 : 0;
    }
    EXPECT_GT(partial, int(shell.leaf_codes.size()) / 4);
    size_t interior = 0;
    for (size_t i = 0; i < solid.leaf_codes.size(); ++i) {
      auto it = shell_q.find(solid.leaf_codes[i]);
      if (it == shell_q.end()) {
        ++interior;
        EXPECT_EQ(solid.coverage[i], 255) << "interior leaf " << i;
      } else {
        EXPECT_EQ(int(solid.coverage[i]), it->second) << "shell leaf " << i;
      }
    }
    EXPECT_GT(interior, shell.leaf_codes.size() / 4) << "r " << r;
  }
}

TEST(Coverage, EmptyUnlessAskedAndTheTreeIsUnchanged) {
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  for (Fill fill : {Fill::Shell, Fill::Solid}) {
    const Octree plain = build_octree(bunny, cov_opts(0.02, fill, false));
    const Octree with = build_octree(bunny, cov_opts(0.02, fill, true));
    EXPECT_TRUE(plain.coverage.empty());
    EXPECT_EQ(plain.coverage_bytes(), 0u);
    ASSERT_EQ(with.coverage.size(), size_t(with.header.leaf_count));
    EXPECT_EQ(with.coverage_bytes(), size_t(with.header.leaf_count));
    EXPECT_EQ(plain.bytes(), with.bytes());
    EXPECT_EQ(plain.leaf_codes, with.leaf_codes);
    ASSERT_EQ(plain.nodes.size(), with.nodes.size());
    EXPECT_EQ(0, std::memcmp(plain.nodes.data(), with.nodes.data(),
                             plain.nodes.size() * sizeof(OctreeNode)));
    ASSERT_EQ(plain.bricks.size(), with.bricks.size());
    EXPECT_EQ(0, std::memcmp(plain.bricks.data(), with.bricks.data(),
                             plain.bricks.size() * sizeof(OctreeBrick)));
    // The open bunny: some leaves fully inside, some partial, shell leaves with nothing inside.
    int full = 0, partial = 0, none = 0;
    for (uint8_t q : with.coverage) (q == 255 ? full : q == 0 ? none : partial)++;
    EXPECT_GT(partial, 0);
    EXPECT_GT(none, 0);
    if (fill == Fill::Solid) EXPECT_GT(full, partial);
  }
}

TEST(Coverage, DeterministicForAnyThreadCount) {
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  const BuildOptions o = cov_opts(0.01, Fill::Solid);
  const Octree a = build_octree(bunny, o);
  const Octree b = build_octree(bunny, o);
  EXPECT_EQ(a.coverage, b.coverage);
  std::vector<uint8_t> serial;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    serial = build_octree(bunny, o).coverage;
  }
  EXPECT_EQ(a.coverage, serial);
  // The direct entry point gives the builder's bytes.
  const NormalizedMesh nm = normalize_mesh(bunny);
  EXPECT_EQ(leaf_coverage(nm, leaf_grid(a.header), a.leaf_codes, nullptr, {}), a.coverage);
}

TEST(Coverage, EstimateGrowsAndTheBudgetStillRefuses) {
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  const NormalizedMesh nm = normalize_mesh(bunny);
  for (Fill fill : {Fill::Shell, Fill::Solid}) {
    const OctreeEstimate plain = estimate_octree(nm, cov_opts(0.01, fill, false));
    const OctreeEstimate with = estimate_octree(nm, cov_opts(0.01, fill, true));
    EXPECT_EQ(plain.leaves, with.leaves);
    // At least a byte a leaf for the values and 25 a leaf of scratch (votes, visited, order).
    EXPECT_GE(with.bytes, plain.bytes + 26 * plain.leaves) << fill_name(fill);
    // A budget between the two: the plain build fits, the one with coverage is refused before
    // building, and its message names a coarser resolution that fits with coverage.
    BuildOptions o = cov_opts(0.01, fill, false);
    o.max_octree_mb = 0.5 * double(plain.bytes + with.bytes) / 1048576.0;
    EXPECT_NO_THROW(build_octree(bunny, o));
    o.coverage = true;
    try {
      build_octree(bunny, o);
      FAIL() << "accepted over budget";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("estimated"), std::string::npos) << m;
      EXPECT_NE(m.find("--res"), std::string::npos) << m;
    }
    const double finest_plain = finest_resolution_within_budget(nm, fill, o.max_octree_mb);
    const double finest_cov = finest_resolution_within_budget(nm, fill, o.max_octree_mb, true);
    EXPECT_GT(finest_cov, finest_plain);
    EXPECT_TRUE(resolution_fits_budget(nm, fill, finest_cov, o.max_octree_mb, true));
    EXPECT_FALSE(resolution_fits_budget(nm, fill, 0.01, o.max_octree_mb, true));
    // The estimate bounds what the coverage really holds: one byte a leaf.
    o.max_octree_mb = 4096;
    const Octree t = build_octree(bunny, o);
    EXPECT_LE(double(t.header.leaf_count), double(with.leaves));
  }
}

TEST(Coverage, ProgressAndCancel) {
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  BuildOptions o = cov_opts(0.02, Fill::Solid);
  std::vector<float> seen;
  o.progress = [&](float f) { seen.push_back(f); };
  build_octree(bunny, o);
  ASSERT_FALSE(seen.empty());
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]) << i;
  EXPECT_FLOAT_EQ(seen.back(), 1.0f);
  // Cancelled once the coverage has started (progress past one half): the build throws.
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  bool in_coverage = false;
  o.progress = [&](float f) {
    if (f > 0.5f) in_coverage = true, cancel = true;
  };
  try {
    build_octree(bunny, o);
    FAIL() << "not cancelled";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cancel"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(in_coverage);
}

}  // namespace
}  // namespace oc
