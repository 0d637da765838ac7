// Volume models with linear interpolation (octree/build_grid.h, render/medium.h): the leaves are
// the cells between voxel centres with the voxels' values at their corners, and the optical depth
// and free flights through them are the trilinear field's, checked against an oracle that reads
// the grid itself (not the octree) and integrates the field exactly: it splits the ray where it
// crosses a plane of voxel centres (where the field's polynomial changes) and integrates each
// cubic piece with 4-point Gauss-Legendre, exact for cubics.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "base/check.h"
#include "mesh/mesh.h"
#include "octree/build.h"
#include "octree/build_grid.h"
#include "octree/morton.h"
#include "octree/traversal.h"
#include "render/medium.h"

namespace oc {
namespace {

using Index = std::array<int32_t, 3>;

// A lumpy ball of voxels with random densities (some 0, a few holes), so that most voxels have
// neighbours: the trilinear field then blends values across the leaves.
Mesh lumpy_ball(uint32_t seed, int radius, double voxel, Vec3d corner) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto g = std::make_shared<DensityGrid>();
  g->name = "density";
  g->voxel_size = voxel;
  g->corner = corner;
  for (int x = -radius; x <= radius; ++x)
    for (int y = -radius; y <= radius; ++y)
      for (int z = -radius; z <= radius; ++z) {
        if (x * x + y * y + z * z > radius * radius) continue;
        const float r = u(rng);
        if (r < 0.1f) continue;                                       // a hole
        g->voxels.push_back({x + 3, y - 2, z + 7});                   // off the index origin
        g->values.push_back(r < 0.2f ? 0.0f : 4.0f * u(rng) + 0.1f);  // some at the cutoff
      }
  Mesh m;
  m.source = "lumpy ball";
  m.grid = g;
  return m;
}

// The trilinear field of a grid in world units, read from the grid's voxels (not the octree).
class FieldOracle {
 public:
  FieldOracle(const Mesh& m, double cutoff) {
    const DensityGrid& g = *m.grid;
    frame_ = grid_frame(m, cutoff, false);
    for (int k = 0; k < 3; ++k) w0_[k] = (g.corner[k] - frame_.center[k]) * frame_.scale;
    for (size_t i = 0; i < g.voxels.size(); ++i)
      if (double(g.values[i]) > cutoff) values_[g.voxels[i]] = g.values[i];
  }
  double voxel() const { return frame_.voxel_world; }
  // Voxel-centre coordinates: voxel i's centre is at i.
  double centre_coord(int k, double world) const { return (world - w0_[k]) / voxel() - 0.5; }
  double value(const Index& i) const {
    const auto it = values_.find(i);
    return it == values_.end() ? 0.0 : double(it->second);
  }
  double at(const double p[3]) const {
    double f[3];
    Index i0;
    for (int k = 0; k < 3; ++k) {
      const double u = centre_coord(k, p[k]);
      i0[k] = int32_t(std::floor(u));
      f[k] = u - std::floor(u);
    }
    double sum = 0.0;
    for (int e = 0; e < 8; ++e) {
      double w = 1.0;
      Index i = i0;
      for (int k = 0; k < 3; ++k) {
        const int bit = (e >> k) & 1;
        i[k] += bit;
        w *= bit ? f[k] : 1.0 - f[k];
      }
      if (w != 0.0) sum += w * value(i);
    }
    return sum;
  }
  // The integral of the field along o + t d over [t0, t1] (world units of length).
  double integral(const double o[3], const double d[3], double t0, double t1) const {
    std::vector<double> cuts{t0, t1};
    for (int k = 0; k < 3; ++k) {
      if (d[k] == 0.0) continue;
      const double a = centre_coord(k, o[k] + t0 * d[k]), b = centre_coord(k, o[k] + t1 * d[k]);
      for (double c = std::ceil(std::min(a, b)); c <= std::max(a, b); c += 1.0)
        cuts.push_back(t0 + (t1 - t0) * (c - a) / (b - a));
    }
    std::sort(cuts.begin(), cuts.end());
    static const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                0.8611363115940526};
    static const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                0.3478548451374538};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double sum = 0.0;
    for (size_t j = 1; j < cuts.size(); ++j) {
      const double a = std::max(t0, cuts[j - 1]), b = std::min(t1, cuts[j]);
      if (!(b > a)) continue;
      for (int q = 0; q < 4; ++q) {
        const double t = 0.5 * (a + b) + 0.5 * (b - a) * x[q];
        const double p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
        sum += 0.5 * (b - a) * w[q] * at(p);
      }
    }
    return sum * len;
  }

 private:
  GridFrame frame_;
  double w0_[3];
  std::map<Index, float> values_;
};

BuildOptions linear_options(double leaf_in_voxels, const Mesh& m) {
  BuildOptions o;
  o.interpolation = Interpolation::Linear;
  o.resolution_from_grid = leaf_in_voxels == 1.0;
  o.resolution = grid_frame(m, 0.0, false).voxel_world * leaf_in_voxels;
  return o;
}

// The world position of corner e of leaf i.
void corner_position(const Octree& t, uint32_t i, int e, double p[3]) {
  uint32_t c[3];
  morton_decode(t.leaf_codes[i], c[0], c[1], c[2]);
  for (int k = 0; k < 3; ++k)
    p[k] = t.header.root_min[k] + (double(c[k]) + double((e >> k) & 1)) * t.header.resolution;
}

TEST(LinearVolume, LeavesAreTheCellsBetweenVoxelCentres) {
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const Mesh m = lumpy_ball(seed, 5, 0.3 + 0.05 * seed, Vec3d(0.2, -0.7, 1.1 * seed));
    const FieldOracle field(m, 0.0);
    const Octree t = build_octree(m, linear_options(1.0, m));
    ASSERT_EQ(t.density_corners.size(), size_t(t.header.leaf_count) * 8);
    ASSERT_EQ(t.density.size(), size_t(t.header.leaf_count));
    // Each corner sits on a voxel centre and holds that voxel's value (0 where none).
    std::set<Index> with_voxel;
    for (uint32_t i = 0; i < t.header.leaf_count; ++i) {
      double sum = 0.0;
      bool any = false;
      for (int e = 0; e < 8; ++e) {
        double p[3];
        corner_position(t, i, e, p);
        Index v;
        for (int k = 0; k < 3; ++k) {
          const double u = field.centre_coord(k, p[k]);
          ASSERT_NEAR(u, std::round(u), 1e-9) << "leaf " << i << " corner " << e;
          v[k] = int32_t(std::round(u));
        }
        ASSERT_EQ(double(t.density_corners[8 * i + e]), field.value(v)) << "leaf " << i;
        sum += t.density_corners[8 * i + e];
        any = any || field.value(v) > 0.0;
        with_voxel.insert(v);
      }
      EXPECT_FLOAT_EQ(t.density[i], float(sum / 8.0));
      EXPECT_TRUE(any) << "leaf " << i << " has no voxel above the cutoff at a corner";
    }
    // Every cell with a voxel at one of its corners is a leaf: 8 cells a voxel, shared.
    std::set<Index> cells;
    for (size_t j = 0; j < m.grid->voxels.size(); ++j) {
      if (!(m.grid->values[j] > 0.0f)) continue;
      for (int e = 0; e < 8; ++e) {
        Index c = m.grid->voxels[j];
        for (int k = 0; k < 3; ++k) c[k] -= (e >> k) & 1;
        cells.insert(c);
      }
    }
    EXPECT_EQ(size_t(t.header.leaf_count), cells.size());
  }
}

// At a coarser resolution the corners are the box-filtered leaves' values (the box build at the
// same resolution), at their centres.
TEST(LinearVolume, CoarserCornersAreTheBoxFilteredValues) {
  const Mesh m = lumpy_ball(7, 6, 0.25, Vec3d(-1.0, 0.4, 0.3));
  for (double leaf_in_voxels : {1.5, 2.0, 3.25}) {
    const Octree lin = build_octree(m, linear_options(leaf_in_voxels, m));
    BuildOptions box_opt = linear_options(leaf_in_voxels, m);
    box_opt.interpolation = Interpolation::Box;
    const Octree box = build_octree(m, box_opt);
    ASSERT_TRUE(box.density_corners.empty());
    std::map<uint64_t, float> box_value;
    for (uint32_t i = 0; i < box.header.leaf_count; ++i)
      box_value[box.leaf_codes[i]] = box.density[i];
    const double r = box.header.resolution;
    ASSERT_EQ(lin.header.resolution, r);
    size_t matched = 0;
    for (uint32_t i = 0; i < lin.header.leaf_count; ++i)
      for (int e = 0; e < 8; ++e) {
        double p[3];
        corner_position(lin, i, e, p);
        uint32_t c[3];
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
          const double u = (p[k] - box.header.root_min[k]) / r - 0.5;
          ASSERT_NEAR(u, std::round(u), 1e-9);
          inside = inside && u > -0.5 && u < double(1u << box.header.depth) - 0.5;
          c[k] = uint32_t(std::llround(std::max(0.0, u)));
        }
        const auto it = inside ? box_value.find(morton_encode(c[0], c[1], c[2])) : box_value.end();
        const float want = it == box_value.end() ? 0.0f : it->second;
        ASSERT_EQ(lin.density_corners[8 * i + e], want) << "x" << leaf_in_voxels << " leaf " << i;
        matched += it != box_value.end();
      }
    EXPECT_EQ(matched, size_t(box.header.leaf_count) * 8) << "each box leaf is 8 corners";
  }
}

// The traversal decides which leaves a ray enters on float planes (octree/traversal.h), the chords
// are measured on double planes (render/medium.h): where a ray passes within a float rounding of
// an edge or corner of leaves, a sliver of about 5e-8 of t can fall to no leaf (seen on the corner
// rays below, 1e-7 of the optical depth at most). Elsewhere the agreement is to 1e-12.
constexpr double kFloatPlanes = 1e-6;

struct TestRay {
  double o[3], d[3];
};

// Random rays through and from inside the ball, axis-parallel rays (some along a plane of voxel
// centres, where the field's polynomial changes), and rays through centre lines and corners.
std::vector<TestRay> hard_rays(const Octree& t, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<TestRay> rays;
  for (int i = 0; i < 200; ++i) {
    TestRay r;
    for (int k = 0; k < 3; ++k) {
      r.o[k] = 0.9 * u(rng);
      r.d[k] = u(rng);
    }
    if (i % 4 == 1)
      for (int k = 0; k < 3; ++k) r.o[k] *= 0.3;  // from inside the volume
    // Aim at a random point near the centre, and reach past it.
    for (int k = 0; k < 3; ++k) r.d[k] = (0.2 * u(rng) - r.o[k]) * 2.0;
    rays.push_back(r);
  }
  // Axis-parallel rays, also along planes of voxel centres and of leaf faces.
  for (int axis = 0; axis < 3; ++axis)
    for (int j = 0; j < 12; ++j) {
      TestRay r;
      for (int k = 0; k < 3; ++k) r.o[k] = 0.25 * u(rng);
      if (j % 3 == 1)  // the other two coordinates on leaf faces: planes of voxel centres
        for (int k = 0; k < 3; ++k) {
          if (k == axis) continue;
          const double h = t.header.resolution;
          r.o[k] = t.header.root_min[k] + std::round((r.o[k] - t.header.root_min[k]) / h) * h;
        }
      r.o[axis] = j % 2 ? -1.5 : 1.5;
      for (int k = 0; k < 3; ++k) r.d[k] = k == axis ? (j % 2 ? 3.0 : -3.0) : 0.0;
      if (j % 4 == 3) r.d[(axis + 1) % 3] = -0.0;
      rays.push_back(r);
    }
  // Through leaf corners: from a corner of a leaf to the corner of another.
  for (int j = 0; j < 20; ++j) {
    const uint32_t a = uint32_t(rng() % t.header.leaf_count),
                   b = uint32_t(rng() % t.header.leaf_count);
    double pa[3], pb[3];
    corner_position(t, a, int(rng() % 8), pa);
    corner_position(t, b, int(rng() % 8), pb);
    TestRay r;
    for (int k = 0; k < 3; ++k) {
      r.o[k] = 2.0 * pa[k] - pb[k];
      r.d[k] = 3.0 * (pb[k] - pa[k]);
    }
    rays.push_back(r);
  }
  // The float values the traversal sees, so the oracle integrates the same ray.
  for (TestRay& r : rays)
    for (int k = 0; k < 3; ++k) {
      r.o[k] = double(float(r.o[k]));
      r.d[k] = double(float(r.d[k]));
    }
  return rays;
}

LeafExtinction linear_extinction(const Octree& t, float sigma_t) {
  return LeafExtinction{sigma_t, nullptr, t.density.data(), t.density_corners.data()};
}

double optical_depth(const Octree& t, float sigma_t, const TestRay& r, double t1) {
  const Ray ray{Vec3(float(r.o[0]), float(r.o[1]), float(r.o[2])),
                Vec3(float(r.d[0]), float(r.d[1]), float(r.d[2]))};
  OpticalDepthVisitor v{RayChords(t.header, ray), linear_extinction(t, sigma_t), 0.0, t1, 1e300};
  traverse(t.view(), ray, 0.0f, 1.0f, v);
  return v.walk.tau;
}

TEST(LinearVolume, OpticalDepthIsTheTrilinearFieldsIntegral) {
  for (uint32_t seed = 1; seed <= 3; ++seed)
    for (double leaf_in_voxels : {1.0, 2.5}) {
      const Mesh m = lumpy_ball(seed + 10, 6, 0.2 * seed, Vec3d(0.3 * seed, -0.1, 0.7));
      const Octree t = build_octree(m, linear_options(leaf_in_voxels, m));
      // The oracle of the build's own leaves: at a coarser resolution, the box-filtered ones.
      BuildOptions box_opt = linear_options(leaf_in_voxels, m);
      box_opt.interpolation = Interpolation::Box;
      const Octree box = build_octree(m, box_opt);
      auto g = std::make_shared<DensityGrid>();
      g->name = "box";
      g->voxel_size = box.header.resolution;
      g->corner = box.header.root_min;  // world = file: keep units below
      for (uint32_t i = 0; i < box.header.leaf_count; ++i) {
        uint32_t c[3];
        morton_decode(box.leaf_codes[i], c[0], c[1], c[2]);
        g->voxels.push_back({int32_t(c[0]), int32_t(c[1]), int32_t(c[2])});
        g->values.push_back(box.density[i]);
      }
      g->octocloud_frame = true;  // already in world units: a frame of centre 0 and scale 1
      Mesh leaves;
      leaves.source = "box leaves";
      leaves.grid = g;
      const FieldOracle field(leaves, 0.0);
      const float sigma_t = 3.0f;
      int checked = 0;
      for (const TestRay& r : hard_rays(t, seed)) {
        const double want = double(sigma_t) * field.integral(r.o, r.d, 0.0, 1.0);
        const double got = optical_depth(t, sigma_t, r, 1.0);
        ASSERT_NEAR(got, want, kFloatPlanes * std::max(1.0, want))
            << "seed " << seed << " x" << leaf_in_voxels << " o " << r.o[0] << " " << r.o[1] << " "
            << r.o[2] << " d " << r.d[0] << " " << r.d[1] << " " << r.d[2];
        checked += want > 0.0;
      }
      EXPECT_GT(checked, 150);
    }
}

// A free flight to optical depth y stops where the field's integral from the origin is y.
TEST(LinearVolume, FreeFlightStopsAtTheTargetOpticalDepth) {
  const Mesh m = lumpy_ball(21, 6, 0.3, Vec3d(0.0, 0.0, 0.0));
  const Octree t = build_octree(m, linear_options(1.0, m));
  const FieldOracle field(m, 0.0);
  const float sigma_t = 2.0f;
  int flights = 0;
  for (const TestRay& r : hard_rays(t, 5)) {
    const double total = double(sigma_t) * field.integral(r.o, r.d, 0.0, 1.0);
    if (!(total > 1e-6)) continue;
    const Ray ray{Vec3(float(r.o[0]), float(r.o[1]), float(r.o[2])),
                  Vec3(float(r.d[0]), float(r.d[1]), float(r.d[2]))};
    for (double frac : {1e-6, 0.1, 0.5, 0.9, 0.999999}) {
      const double y = frac * total;
      MediumVisitor v{RayChords(t.header, ray),
                      linear_extinction(t, sigma_t),
                      0.0,
                      1.0,
                      true,
                      FlightWalk{y},
                      DepthWalk{0.0}};  // a free flight
      traverse(t.view(), ray, 0.0f, 1.0f, v);
      ASSERT_GE(v.flight_walk.t_hit, 0.0) << "frac " << frac;
      ASSERT_LE(v.flight_walk.t_hit, 1.0);
      const double reached = double(sigma_t) * field.integral(r.o, r.d, 0.0, v.flight_walk.t_hit);
      ASSERT_NEAR(reached, y, kFloatPlanes * std::max(1.0, total)) << "frac " << frac;
      ++flights;
    }
    // Past the total: no collision.
    MediumVisitor past{RayChords(t.header, ray),
                       linear_extinction(t, sigma_t),
                       0.0,
                       1.0,
                       true,
                       FlightWalk{total * 1.0001 + 1e-9},
                       DepthWalk{0.0}};
    traverse(t.view(), ray, 0.0f, 1.0f, past);
    EXPECT_EQ(past.flight_walk.t_hit, -1.0);
  }
  EXPECT_GT(flights, 500);
}

// The cubic's inverse on its own: random non-negative trilinear chords.
TEST(LinearVolume, ChordCubicSolveInvertsTheIntegral) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    float v[8];
    for (float& x : v) x = u(rng) < 0.3 ? 0.0f : float(5.0 * u(rng));
    OctreeHeader h;
    h.root_min = Vec3d(0.0);
    h.resolution = 1.0;
    const Ray ray{Vec3(float(u(rng)), float(u(rng)), -0.5f),
                  Vec3(float(u(rng) - 0.5), float(u(rng) - 0.5), 2.0f)};
    const RayChords ch(h, ray);
    const uint32_t cell[3] = {0, 0, 0};
    double t_in, t_out;
    ch.interval(cell, 0.0, 1.0, t_in, t_out);
    if (!(t_out > t_in)) continue;
    const ChordCubic f = trilinear_chord(ch, cell, v, t_in, t_out);
    const double total = f.integral(1.0);
    for (double frac : {0.0, 1e-9, 0.3, 0.77, 1.0}) {
      const double s = f.solve(frac * total);
      ASSERT_GE(s, 0.0);
      ASSERT_LE(s, 1.0);
      ASSERT_NEAR(f.integral(s), frac * total, 1e-12 * std::max(1.0, total));
    }
  }
}

}  // namespace
}  // namespace oc
