// The traversal against the exact oracle (tests/common/exact_oracle.h: GMP rationals on the real
// values of the double ray and of the planes root_min + k r) on over a million double-precision
// rays of the hard families: parallel rays at coordinates people type (y = -0.1, 0, 0.5 ...),
// camera rays of the README's formula, eyes on planes, edges and corners, inside the cloud and
// 1e5 model sizes away, tiny and huge components, grazing rays and near-ties. The leaves and
// their order must be the exact ones except for rays the oracle classifies as near-ties under the
// stated bound; those are counted and reported.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "../common/exact_oracle.h"
#include "../common/exact_rays.h"
#include "../common/traversal_oracle.h"
#include "octree/traversal.h"
#include "render/camera.h"

namespace oc {
namespace {

using namespace oc::test;

struct Tally {
  std::atomic<long> rays{0}, near_ties{0}, mismatches_in_bound{0}, failures{0}, exact_decisions{0};
};

std::string hits_str(const std::vector<uint32_t>& v) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < 12; ++i) s += std::to_string(v[i]) + " ";
  return s;
}

// Parameter p: case p % 7, the rays clipped to the header's leaf box (p < 7, the traversal as the
// renderers run it) or to the root cube (p >= 7: traverse<..., ClipToLeafBox = false>, as before
// issue 19), the same rays for both.
class TraversalExact : public ::testing::TestWithParam<int> {};

TEST_P(TraversalExact, ExactLeavesOutsideTheNearTieBound) {
  const int case_index = GetParam() % 7;
  const bool root_clip = GetParam() >= 7;
  const Case& c = cases()[size_t(case_index)];
  const ExactOracle oracle(c.tree);
  const OctreeView view = c.tree.view();
  const int per_family = 12000;  // 7 cases x 12 families x 12,000 = 1,008,000 rays
  Tally tally;
  std::vector<std::string> messages(kdFamilyCount);
  std::vector<long> fam_ties(kdFamilyCount, 0);
  tbb::parallel_for(0, int(kdFamilyCount), [&](int fam) {
    RayMakerD maker{{c.tree, std::mt19937_64(777 + 31 * fam + 1000 * case_index)}};
    int shown = 0;
    for (int i = 0; i < per_family; ++i) {
      float tmin, tmax;
      const RayD ray = maker.make(fam, tmin, tmax);
      std::vector<Hit> hits;
      CollectVisitor v{&hits};
      const TraversalResult tr =
          root_clip ? traverse<RayD, CollectVisitor, true, false>(view, ray, tmin, tmax, v)
                    : traverse(view, ray, tmin, tmax, v);
      const ExactResult ex = oracle.run(ray, double(tmin), double(tmax));
      ++tally.rays;
      tally.exact_decisions += ex.exact_decisions;
      if (ex.near_tie) {
        ++tally.near_ties;
        ++fam_ties[size_t(fam)];
      }
      bool same = tr.completed && hits.size() == ex.leaves.size();
      for (size_t k = 0; same && k < hits.size(); ++k) same = hits[k].leaf == ex.leaves[k];
      bool finite = true;
      for (const Hit& hh : hits) finite = finite && !std::isnan(hh.t0) && !std::isnan(hh.t1);
      if (same && finite) continue;
      if (ex.near_tie && finite) {
        ++tally.mismatches_in_bound;
        continue;
      }
      ++tally.failures;
      if (shown++ < 3) {
        std::vector<uint32_t> got;
        for (const Hit& hh : hits) got.push_back(hh.leaf);
        char buf[512];
        std::snprintf(
            buf, sizeof buf,
            "%s: o=(%.17g, %.17g, %.17g) d=(%.17g, %.17g, %.17g) t=[%g, %g] got [%s] exact [%s]\n",
            family_d_name(fam), ray.o.x, ray.o.y, ray.o.z, ray.d.x, ray.d.y, ray.d.z, tmin, tmax,
            hits_str(got).c_str(), hits_str(ex.leaves).c_str());
        messages[size_t(fam)] += buf;
      }
    }
  });
  std::string all, ties;
  for (auto& m : messages) all += m;
  for (int f = 0; f < kdFamilyCount; ++f)
    ties += std::string(family_d_name(f)) + " " + std::to_string(fam_ties[size_t(f)]) + ", ";
  std::printf(
      "[exact] %s%s: %ld rays, %ld near-ties (%s), %ld of them differ from exact, %ld failures, "
      "%ld "
      "exact decisions, bound %.3g leaves\n",
      c.name.c_str(), root_clip ? " (root-cube clip)" : "", tally.rays.load(),
      tally.near_ties.load(), ties.c_str(), tally.mismatches_in_bound.load(), tally.failures.load(),
      tally.exact_decisions.load(), near_tie_bound_leaves(c.tree.header, 0.0));
  EXPECT_EQ(tally.failures.load(), 0) << c.name << ":\n" << all;
  RecordProperty("rays", int(tally.rays.load()));
  RecordProperty("near_ties", int(tally.near_ties.load()));
  RecordProperty("mismatches_in_bound", int(tally.mismatches_in_bound.load()));
}

INSTANTIATE_TEST_SUITE_P(Models, TraversalExact, ::testing::Range(0, 14));

// The example: the bunny at r = 0.02 (root_min = -0.64), eye y = -0.1 lies 3.5e-18 below
// the plane -0.64 + 27 x 0.02 (exactly, from the doubles), so the parallel centre row of a
// 129x97 view along -z passes cell row 26 (the rounded root-local origin said 27).
TEST(TraversalExactCases, ParallelRowDecidedFromTheDoubleOrigin) {
  BuildOptions o;
  o.resolution = 0.02;
  const Octree t = build_octree(load_mesh(test::asset("bunny.obj")), o);
  ASSERT_EQ(t.header.root_min.y, -0.64);
  Camera cam;
  cam.eye = Vec3(-0.058f, -0.1f, 3.0f);
  cam.target = Vec3(-0.058f, -0.1f, 0.0f);
  cam.up = Vec3(0, 1, 0);
  const CameraFrame f = make_camera_frame(cam, 129, 97);
  const ExactOracle oracle(t);
  size_t leaves = 0;
  for (int i = 0; i < 129; ++i) {
    const Ray ray = camera_ray(f, i, 48, 0.5f, 0.5f);
    ASSERT_EQ(ray.d.y, 0.0f);
    std::vector<uint32_t> rows;
    struct RowVisitor {
      std::vector<uint32_t>* rows;
      bool operator()(uint32_t, float, float, const uint32_t* cell) {
        rows->push_back(cell[1]);
        return true;
      }
    } v{&rows};
    traverse(t.view(), ray, 0.0f, INFINITY, v);
    for (uint32_t r : rows) EXPECT_EQ(r, 26u) << "pixel " << i;
    leaves += rows.size();
    // The same with the double eye -0.1 and the double camera.
    const RayD rd = RayMakerD::camera_ray_d(Vec3d(-0.058, -0.1, 3.0), Vec3d(-0.058, -0.1, 0.0),
                                            Vec3d(0, 1, 0), 40.0, 129, 97, i, 48);
    std::vector<Hit> hits;
    CollectVisitor cv{&hits};
    traverse(t.view(), rd, 0.0f, INFINITY, cv);
    const ExactResult ex = oracle.run(rd, 0.0, INFINITY);
    ASSERT_EQ(hits.size(), ex.leaves.size()) << "pixel " << i;
    for (size_t k = 0; k < hits.size(); ++k) EXPECT_EQ(hits[k].leaf, ex.leaves[k]);
  }
  EXPECT_GT(leaves, 0u);
}

}  // namespace
}  // namespace oc
