// The cases on which a pipeline build (octree/build_pipeline.h: the CPU executor in
// tests/unit/test_build_pipeline.cpp, the CUDA executor in tests/gpu/test_gpu_build.cpp) must
// equal the CPU builder (octree/build.cpp) byte for byte, and the comparison itself.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mesh/mesh.h"
#include "octree/build.h"
#include "octree/octree.h"
#include "tests/unit/test_helpers.h"

namespace oc::test {

struct BuildCase {
  std::string name;
  std::shared_ptr<const Mesh> mesh;
  BuildOptions options;
};

inline std::string equality_asset(const std::string& name) {
  const char* env = std::getenv("OCTOCLOUD_ASSETS");
  return std::string(env ? env : OC_ASSET_DIR) + "/" + name;
}

// A long sliver and a zero-area triangle on the diagonal (the foundation tests' slivers), a
// quad and a cube whose faces lie on cell faces, a lone triangle.
inline std::vector<std::shared_ptr<const Mesh>> small_meshes() {
  std::vector<std::shared_ptr<const Mesh>> out;
  auto sliver = std::make_shared<Mesh>();
  sliver->source = "slivers";
  sliver->positions = {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(1, 1, 1.001f), Vec3(0.5f, 0.5f, 0.5f)};
  sliver->triangles = {{0, 1, 2}, {0, 1, 3}};
  out.push_back(sliver);
  auto degenerate = std::make_shared<Mesh>();
  degenerate->source = "degenerate";  // zero-area triangles: repeated vertices, collinear ones
  degenerate->positions = {Vec3(0, 0, 0), Vec3(1, 0.3f, 0.2f), Vec3(0.5f, 0.15f, 0.1f),
                           Vec3(0.2f, 1, 0.7f), Vec3(0.9f, 0.8f, 1)};
  degenerate->triangles = {{0, 1, 2}, {3, 3, 4}, {2, 2, 2}, {0, 3, 4}, {1, 4, 4}};
  out.push_back(degenerate);
  auto quad = std::make_shared<Mesh>();
  quad->source = "quad";
  quad->positions = {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)};
  quad->triangles = {{0, 1, 2}, {0, 2, 3}};
  out.push_back(quad);
  auto box = std::make_shared<Mesh>();
  box->source = "box";
  const Vec3 lo(-1, -1, -1), hi(1, 1, 1);
  for (int v = 0; v < 8; ++v)
    box->positions.push_back(
        Vec3((v & 1) ? hi.x : lo.x, (v & 2) ? hi.y : lo.y, (v & 4) ? hi.z : lo.z));
  const uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                            {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    box->triangles.push_back({f[0], f[1], f[2]});
    box->triangles.push_back({f[0], f[2], f[3]});
  }
  out.push_back(box);
  auto tri = std::make_shared<Mesh>();
  tri->source = "triangle";
  tri->positions = {Vec3(0.1f, 0.2f, 0.3f), Vec3(0.9f, 0.25f, 0.35f), Vec3(0.4f, 0.95f, 0.6f)};
  tri->triangles = {{0, 1, 2}};
  out.push_back(tri);
  return out;
}

// A closed UV sphere (96 x 192, 36,480 triangles; the dragon's res3 model has 47,794) whose
// radius is modulated by 1 + 0.15 sin(5x) sin(7y) sin(3z): thin bumps and saddles at every
// resolution, in every build, whether or not the dragon has been fetched.
inline std::shared_ptr<const Mesh> bumpy_sphere() {
  auto m = std::make_shared<Mesh>(make_sphere(96, 192));
  m->source = "bumpy sphere";
  for (Vec3& p : m->positions) {
    const float k =
        1.0f + 0.15f * std::sin(5.0f * p.x) * std::sin(7.0f * p.y) * std::sin(3.0f * p.z);
    p = Vec3(p.x * k, p.y * k, p.z * k);
  }
  return m;
}

// The dragon's models come from scripts/fetch-assets.sh (npm), not the repository: a clone
// that has not fetched them (CI) runs the other cases, and says so once.
inline bool dragon_fetched(const std::string& file) {
  const bool there = std::filesystem::exists(equality_asset(file));
  if (!there)
    std::printf("  %s not fetched (scripts/fetch-assets.sh): its cases are left out\n",
                file.c_str());
  return there;
}

// The cases: the bundled bunny at several resolutions, the dragon's res4 and res3 models, both
// fills, with and without coverage; the small meshes at coarse to fine (and non-power-of-two)
// resolutions, depth 0 and 1 included. `gpu_scale`: also the full-resolution dragon and finer
// bunnies (for the GPU test, where the CPU builder's time is the cost).
inline std::vector<BuildCase> build_cases(bool large) {
  std::vector<BuildCase> cases;
  auto add = [&](const std::string& tag, std::shared_ptr<const Mesh> m, double r, Fill f,
                 bool coverage) {
    BuildCase c;
    c.mesh = std::move(m);
    c.options.resolution = r;
    c.options.fill = f;
    c.options.coverage = coverage;
    c.name = tag + " r=" + std::to_string(r) + " " + fill_name(f) + (coverage ? " coverage" : "");
    cases.push_back(std::move(c));
  };
  const auto bunny = std::make_shared<const Mesh>(load_mesh(equality_asset("bunny.obj")));
  for (double r : {0.05, 0.02, 0.01, 0.0075, 0.005})
    for (Fill f : {Fill::Shell, Fill::Solid}) add("bunny", bunny, r, f, r >= 0.01);
  if (large) add("bunny", bunny, 0.002, Fill::Shell, false);
  const auto bumpy = bumpy_sphere();
  add("bumpy sphere", bumpy, 0.01, Fill::Shell, true);
  add("bumpy sphere", bumpy, 0.005, Fill::Shell, false);
  add("bumpy sphere", bumpy, 0.02, Fill::Solid, true);
  add("bumpy sphere", bumpy, 0.01, Fill::Solid, false);
  if (dragon_fetched("dragon_vrip_res4.ply.gz") && dragon_fetched("dragon_vrip_res3.ply.gz")) {
    const auto res4 =
        std::make_shared<const Mesh>(load_mesh(equality_asset("dragon_vrip_res4.ply.gz")));
    const auto res3 =
        std::make_shared<const Mesh>(load_mesh(equality_asset("dragon_vrip_res3.ply.gz")));
    for (Fill f : {Fill::Shell, Fill::Solid}) {
      add("dragon res4", res4, 0.01, f, true);
      add("dragon res4", res4, 0.004, f, false);
      add("dragon res3", res3, 0.01, f, f == Fill::Solid);
      add("dragon res3", res3, 0.005, f, false);
    }
  }
  if (large && dragon_fetched("dragon_vrip.ply.gz")) {
    const auto full = std::make_shared<const Mesh>(load_mesh(equality_asset("dragon_vrip.ply.gz")));
    for (Fill f : {Fill::Shell, Fill::Solid}) add("dragon", full, 0.005, f, true);
    add("dragon", full, 0.002, Fill::Shell, false);
  }
  for (const auto& m : small_meshes())
    for (double r : {1.0, 0.5, 0.1, 0.03, 0.125, 0.01})
      for (Fill f : {Fill::Shell, Fill::Solid}) add(m->source, m, r, f, r >= 0.03);
  // Fine: the slivers' work follows the cells near them, not their box (the degenerate mesh's
  // one real triangle has 3.2 million leaves there: the GPU's cases only).
  for (const auto& m : small_meshes())
    if (m->source == "slivers" || (large && m->source == "degenerate"))
      add(m->source, m, 0.0005, Fill::Shell, false);
  return cases;
}

// Every byte the renderer, the wireframe and the exports read: header, node array, leaf codes,
// bricks and their base, the 64-tree's upper levels, coverage.
// memcmp of n bytes; none (and no pointer read, an empty vector's data() may be null) for n = 0.
inline int compare_bytes(const void* a, const void* b, size_t n) {
  return n == 0 ? 0 : std::memcmp(a, b, n);
}

inline void expect_identical(const Octree& ref, const Octree& got, const std::string& name) {
  // Field by field (the struct has padding): doubles compared as bits.
  const OctreeHeader &a = ref.header, &b = got.header;
  EXPECT_EQ(0, std::memcmp(&a.root_min, &b.root_min, sizeof(Vec3d))) << name << ": root_min";
  EXPECT_EQ(0, std::memcmp(&a.root_size, &b.root_size, sizeof(double))) << name << ": root_size";
  EXPECT_EQ(0, std::memcmp(&a.resolution, &b.resolution, sizeof(double))) << name;
  EXPECT_EQ(a.depth, b.depth) << name << ": depth";
  EXPECT_EQ(a.node_count, b.node_count) << name << ": nodes";
  EXPECT_EQ(a.leaf_count, b.leaf_count) << name << ": leaves";
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.leaf_box.lo[k], b.leaf_box.lo[k]) << name << ": leaf box";
    EXPECT_EQ(a.leaf_box.hi[k], b.leaf_box.hi[k]) << name << ": leaf box";
  }
  EXPECT_EQ(ref.fill, got.fill) << name;
  EXPECT_EQ(ref.brick_base, got.brick_base) << name;
  EXPECT_EQ(0, std::memcmp(&ref.file_center, &got.file_center, sizeof(Vec3d))) << name;
  EXPECT_EQ(ref.scale, got.scale) << name;
  ASSERT_EQ(ref.nodes.size(), got.nodes.size()) << name;
  ASSERT_EQ(ref.leaf_codes.size(), got.leaf_codes.size()) << name;
  ASSERT_EQ(ref.bricks.size(), got.bricks.size()) << name;
  ASSERT_EQ(ref.coverage.size(), got.coverage.size()) << name;
  EXPECT_EQ(
      0, compare_bytes(ref.nodes.data(), got.nodes.data(), ref.nodes.size() * sizeof(OctreeNode)))
      << name << ": nodes";
  EXPECT_TRUE(ref.leaf_codes == got.leaf_codes) << name << ": leaf codes";
  EXPECT_EQ(0, compare_bytes(ref.bricks.data(), got.bricks.data(),
                             ref.bricks.size() * sizeof(OctreeBrick)))
      << name << ": bricks";
  ASSERT_EQ(ref.upper64.size(), got.upper64.size()) << name;
  EXPECT_EQ(0, compare_bytes(ref.upper64.data(), got.upper64.data(),
                             ref.upper64.size() * sizeof(OctreeBrick)))
      << name << ": the 64-tree's upper levels";
  size_t coverage_diffs = 0;
  for (size_t i = 0; i < ref.coverage.size(); ++i)
    coverage_diffs += ref.coverage[i] != got.coverage[i];
  EXPECT_EQ(coverage_diffs, 0u) << name << ": coverage values differ";
}

}  // namespace oc::test
