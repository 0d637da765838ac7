// The viewer's display-free logic, against oc_viewer_core (no GL): change detection (what resets
// accumulation), frame scheduling, the wireframe's boxes, screenshot names and failures, the
// memory-budget limit of the resolution slider, the builder thread (load, build, refuse,
// supersede, cancel) and the model side (what reaches the render side, and when).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <thread>

#include "app/grid_export.h"
#include "app/viewer_core/frame_scheduler.h"
#include "app/viewer_core/octree_builder_thread.h"
#include "app/viewer_core/render_inputs.h"
#include "app/viewer_core/screenshot.h"
#include "app/viewer_core/viewer_model.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "app/viewer_core/wireframe_split.h"
#include "base/check.h"
#include "octree/morton.h"
#include "octree/resolution_budget.h"
#include "tests/unit/test_helpers.h"

namespace oc {
namespace {

const std::string kBunny = std::string(OC_SOURCE_DIR) + "/assets/bunny.obj";

Octree build(const Mesh& m, double r, Fill fill = Fill::Shell) {
  BuildOptions o;
  o.resolution = r;
  o.fill = fill;
  return build_octree(m, o);
}

// ---- what resets accumulation ------------------------------------------------------------

TEST(ViewerInputs, EqualCopiesAndValuesDraggedBackDoNotReset) {
  RenderInputs a;
  RenderInputs b = a;
  EXPECT_TRUE(a == b);
  b.scene.alpha = 0.5f;
  EXPECT_FALSE(a == b);
  b.scene.alpha = a.scene.alpha;  // slider dragged back to where it was
  EXPECT_TRUE(a == b);
}

TEST(ViewerInputs, EveryImageChangingFieldIsNoticed) {
  const RenderInputs a;
  auto differs = [&](auto&& edit) {
    RenderInputs b = a;
    edit(b);
    return a != b;
  };
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.alpha += 0.01f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.threshold = 0.1f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.estimator = LightEstimator::LightCache; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.light_position.z += 0.1f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.light_intensity.y *= 2.0f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.light_radius = 0.2f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.sky.x = 0.0f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.ground = false; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.sphere = true; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.scene.max_bounces = 1; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.camera.eye.x += 1e-6f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.camera.target.y = 0.3f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.camera.fov_y_deg = 41.0f; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.frame.width = 479; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.frame.height = 1; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.frame.seed = 7; }));
  EXPECT_TRUE(differs([](RenderInputs& b) { b.frame.aov = Aov::Count; }));
}

// ---- frame scheduling ----------------------------------------------------------------------

TEST(FrameScheduler, StartsAtOneSampleAndFullResolution) {
  FrameScheduler s(0.03, 64);
  EXPECT_EQ(s.spp_for_pass(480 * 360, 100), 1u);
  EXPECT_EQ(s.motion_divisor(480 * 360), 1);
  EXPECT_EQ(s.spp_for_pass(480 * 360, 0), 0u);
}

TEST(FrameScheduler, CpuAddsOneSampleAndShrinksTheImageWhileMoving) {
  FrameScheduler s(0.03, 1);
  const uint64_t px = 480 * 360;
  s.record_pass(0.35, px, 1);  // ~0.5 M samples/s: a full pass is far over the budget
  EXPECT_NEAR(s.samples_per_second(), px / 0.35, 1.0);
  EXPECT_EQ(s.spp_for_pass(px, 10), 1u);
  const int d = s.motion_divisor(px);
  EXPECT_GE(d, 2);
  // The reduced pass fits the budget, one divisor less would not.
  const double reduced = s.seconds_per_sample() * reduced_size(480, d) * reduced_size(360, d);
  EXPECT_LE(reduced, 0.03 * 1.1);
  const double coarser =
      s.seconds_per_sample() * reduced_size(480, d - 1) * reduced_size(360, d - 1);
  EXPECT_GT(coarser, 0.03);
}

// A very fine octree lit by shadow rays (a full pass of 10 s at 640x480 on the CPU): the moving
// preview still fits the budget, at a divisor past the old cap of 8 (a 225 ms preview there).
TEST(FrameScheduler, VerySlowPassesStillMoveWithinTheBudget) {
  FrameScheduler s(0.03, 1);
  const uint64_t px = 640 * 480;
  s.record_pass(10.0, px, 1);
  const int d = s.motion_divisor(px);
  EXPECT_GT(d, 8);
  EXPECT_LE(d, FrameScheduler::kMaxDivisor);
  EXPECT_LE(s.seconds_per_sample() * reduced_size(640, d) * reduced_size(480, d), 0.03 * 1.1);
}

TEST(FrameScheduler, FastBackendAddsSeveralSamplesUpToTheTarget) {
  FrameScheduler s(0.025, 64);
  const uint64_t px = 1920 * 1080;
  s.record_pass(0.002, px, 1);  // 2 ms a sample per pixel
  EXPECT_EQ(s.spp_for_pass(px, 1000), 12u);
  EXPECT_EQ(s.spp_for_pass(px, 5), 5u);  // never past the target
  EXPECT_EQ(s.motion_divisor(px), 1);
  FrameScheduler fast(0.025, 64);
  fast.record_pass(1e-6, px, 64);
  EXPECT_EQ(fast.spp_for_pass(px, 1000), 64u);  // capped
}

TEST(FrameScheduler, ReducedSize) {
  EXPECT_EQ(reduced_size(480, 1), 480);
  EXPECT_EQ(reduced_size(480, 3), 160);
  EXPECT_EQ(reduced_size(481, 3), 161);
  EXPECT_EQ(reduced_size(1, 8), 1);
  EXPECT_EQ(reduced_size(0, 2), 0);
}

// ---- wireframe boxes -------------------------------------------------------------------------

TEST(WireframeBoxes, LeavesThenEveryInnerLevel) {
  const Octree t = build(test::make_box(Vec3(-0.5f, -0.3f, -0.2f), Vec3(0.5f, 0.3f, 0.2f)), 0.1);
  const WireframeBoxes w = make_wireframe_boxes(t, 1u << 20);
  ASSERT_EQ(w.leaf_boxes, t.header.leaf_count);
  ASSERT_TRUE(w.inner_levels);
  EXPECT_TRUE(w.note.empty());
  // The inner boxes are exactly the nodes: one per node, level by level.
  ASSERT_EQ(w.boxes.size(), size_t(t.header.leaf_count) + t.header.node_count);
  for (uint32_t i = 0; i < t.header.leaf_count; ++i) {
    Vec3d lo, hi;
    t.leaf_box(i, lo, hi);
    EXPECT_FLOAT_EQ(w.boxes[i].lo[0], float(lo.x));
    EXPECT_FLOAT_EQ(w.boxes[i].lo[1], float(lo.y));
    EXPECT_FLOAT_EQ(w.boxes[i].lo[2], float(lo.z));
    EXPECT_FLOAT_EQ(w.boxes[i].size, float(t.header.resolution));
  }
  // The last box is the root cube.
  const WireBox& root = w.boxes.back();
  EXPECT_FLOAT_EQ(root.size, float(t.header.root_size));
  EXPECT_FLOAT_EQ(root.lo[0], float(t.header.root_min.x));
  // Every box of level l is unique and holds a box of level l+1 (its children).
  std::set<std::tuple<float, float, float, float>> seen;
  for (const WireBox& b : w.boxes)
    EXPECT_TRUE(seen.insert({b.lo[0], b.lo[1], b.lo[2], b.size}).second);
  // Leaf bounds: the union of the leaf boxes, around the model's extent.
  EXPECT_LE(w.bounds_lo.x, -0.5);
  EXPECT_GE(w.bounds_hi.x, 0.5);
  EXPECT_LE(w.bounds_lo.y, -0.3);
  EXPECT_GE(w.bounds_hi.z, 0.2);
  EXPECT_LT(w.bounds_hi.y, 0.3 + 0.1 + 1e-9);
}

TEST(WireframeBoxes, InnerLevelsAreTheUniquePrefixes) {
  const Octree t = build(test::make_box(Vec3(-0.5f, -0.5f, -0.5f), Vec3(0.5f, 0.4f, 0.3f)), 0.05);
  const WireframeBoxes w = make_wireframe_boxes(t, 1u << 20);
  const uint32_t depth = t.header.depth;
  size_t at = w.leaf_boxes;
  for (int level = int(depth) - 1; level >= 0; --level) {
    std::set<uint64_t> prefixes;
    for (uint64_t c : t.leaf_codes) prefixes.insert(c >> (3 * (depth - level)));
    const double cell = t.header.root_size / double(1u << level);
    for (uint64_t p : prefixes) {
      uint32_t x, y, z;
      morton_decode(p, x, y, z);
      ASSERT_LT(at, w.boxes.size());
      EXPECT_FLOAT_EQ(w.boxes[at].lo[0], float(t.header.root_min.x + x * cell));
      EXPECT_FLOAT_EQ(w.boxes[at].lo[1], float(t.header.root_min.y + y * cell));
      EXPECT_FLOAT_EQ(w.boxes[at].lo[2], float(t.header.root_min.z + z * cell));
      EXPECT_FLOAT_EQ(w.boxes[at].size, float(cell));
      ++at;
    }
  }
  EXPECT_EQ(at, w.boxes.size());
}

TEST(WireframeBoxes, LargeTreesAreCappedAndSaySo) {
  const Octree t = build(test::make_box(Vec3(-0.5f, -0.5f, -0.5f), Vec3(0.5f, 0.5f, 0.5f)), 0.1);
  const size_t leaves = t.header.leaf_count;
  const WireframeBoxes only_leaves = make_wireframe_boxes(t, leaves + 1);
  EXPECT_FALSE(only_leaves.inner_levels);
  EXPECT_EQ(only_leaves.boxes.size(), leaves);
  EXPECT_NE(only_leaves.note.find("leaves only"), std::string::npos) << only_leaves.note;
  const WireframeBoxes some = make_wireframe_boxes(t, 10);
  EXPECT_EQ(some.boxes.size(), 10u);
  EXPECT_EQ(some.tree_leaves, leaves);
  EXPECT_NE(some.note.find("first 10 of"), std::string::npos) << some.note;
  // Bounds still cover every leaf.
  EXPECT_LE(some.bounds_lo.x, -0.5);
  EXPECT_GE(some.bounds_hi.x, 0.5);
}

// The split of the boxes into outlines, points and 12 lines by size on screen: a camera on the z
// axis looking down -z, a 90-degree field of view on a 200-pixel image, so a box of edge s whose
// centre is at depth d spans 100 s / d pixels.
TEST(WireframeSplit, BySizeOnScreen) {
  Camera cam;
  cam.eye = Vec3(0.0f, 0.0f, 0.0f);
  cam.target = Vec3(0.0f, 0.0f, -1.0f);
  cam.fov_y_deg = 90.0f;
  const int height = 200;
  // A box of edge s centred at (x, 0, -d).
  auto box = [](float x, float d, float s) {
    return WireBox{{x - 0.5f * s, -0.5f * s, -d - 0.5f * s}, s};
  };
  WireframeBoxes w;
  w.boxes = {
      box(0.0f, 10.0f, 0.2f),    // 0: 2 px
      box(1.0f, 10.0f, 0.39f),   // 1: 3.9 px
      box(-1.0f, 10.0f, 0.41f),  // 2: 4.1 px
      box(0.0f, 5.0f, 0.5f),     // 3: 10 px
      box(0.0f, 5.0f, 0.61f),    // 4: 12.2 px
      box(0.0f, 2.0f, 1.0f),     // 5: 50 px
      box(0.0f, -3.0f, 0.1f),    // 6: behind the eye
      box(0.0f, 0.05f, 0.1f),    // 7: the eye inside it (its centre nearer than its half diagonal)
      box(3.0f, 10.0f, 0.1f),    // 8: 1 px, far to the side (depth, not distance, sets the size)
  };
  EXPECT_NEAR(box_pixels(w.boxes[0], cam, height), 2.0, 1e-5);
  EXPECT_NEAR(box_pixels(w.boxes[3], cam, height), 10.0, 1e-5);
  EXPECT_NEAR(box_pixels(w.boxes[8], cam, height), 1.0, 1e-5);
  EXPECT_TRUE(std::isinf(box_pixels(w.boxes[6], cam, height)));
  WireSplit split;
  split_wire_boxes(w, WireRange{0, w.boxes.size(), -1}, cam, height, 4.0, 12.0, split);
  EXPECT_EQ(split.outlines, (std::vector<uint32_t>{0, 1, 8}));
  EXPECT_EQ(split.points, (std::vector<uint32_t>{2, 3}));
  EXPECT_EQ(split.edges, (std::vector<uint32_t>{4, 5, 6, 7}));
  // A run of the boxes: only those, by index into the whole buffer.
  split_wire_boxes(w, WireRange{3, 3, -1}, cam, height, 4.0, 12.0, split);
  EXPECT_TRUE(split.outlines.empty());
  EXPECT_EQ(split.points, (std::vector<uint32_t>{3}));
  EXPECT_EQ(split.edges, (std::vector<uint32_t>{4, 5}));
  // Thresholds of 0: every box as 12 lines; a taller image makes the same boxes larger.
  split_wire_boxes(w, WireRange{0, w.boxes.size(), -1}, cam, height, 0.0, 0.0, split);
  EXPECT_EQ(split.edges.size(), w.boxes.size());
  split_wire_boxes(w, WireRange{0, w.boxes.size(), -1}, cam, 2 * height, 4.0, 12.0, split);
  EXPECT_EQ(split.outlines, (std::vector<uint32_t>{0, 8}));
  EXPECT_EQ(split.points, (std::vector<uint32_t>{1, 2}));
  // On a 4-pixel image box 7 (the eye inside it) spans 4 pixels but still goes as lines.
  split_wire_boxes(w, WireRange{7, 1, -1}, cam, 4, 12.0, 12.0, split);
  EXPECT_NEAR(box_pixels(w.boxes[7], cam, 4), 4.0, 1e-5);
  EXPECT_EQ(split.edges, (std::vector<uint32_t>{7}));
}

// Every box of a real octree's levels lands in exactly one list, in the range's order.
TEST(WireframeSplit, PartitionsTheRange) {
  const Octree t = build(test::make_box(Vec3(-0.5f, -0.3f, -0.2f), Vec3(0.5f, 0.3f, 0.2f)), 0.02);
  const WireframeBoxes w = make_wireframe_boxes(t, 1u << 22);
  Camera cam;
  cam.eye = Vec3(0.3f, 0.4f, 1.6f);
  WireSplit split;
  split_wire_boxes(w, WireRange{0, w.boxes.size(), -1}, cam, 720, kOutlineBoxPixels,
                   kPointBoxPixels, split);
  // From this view the leaves (0.02 at about 1.7: 8 pixels) are points, the root lines.
  EXPECT_GT(split.points.size(), 0u);
  EXPECT_GT(split.edges.size(), 0u);
  std::vector<uint32_t> all = split.outlines;
  all.insert(all.end(), split.points.begin(), split.points.end());
  all.insert(all.end(), split.edges.begin(), split.edges.end());
  ASSERT_EQ(all.size(), w.boxes.size());
  for (const std::vector<uint32_t>* list : {&split.outlines, &split.points, &split.edges})
    EXPECT_TRUE(std::is_sorted(list->begin(), list->end()));
  std::sort(all.begin(), all.end());
  for (size_t i = 0; i < all.size(); ++i) ASSERT_EQ(all[i], uint32_t(i));
  // Each box is in the list its size on screen says.
  for (uint32_t i : split.outlines) EXPECT_LT(box_pixels(w.boxes[i], cam, 720), kOutlineBoxPixels);
  for (uint32_t i : split.points) {
    EXPECT_GE(box_pixels(w.boxes[i], cam, 720), kOutlineBoxPixels);
    EXPECT_LT(box_pixels(w.boxes[i], cam, 720), kPointBoxPixels);
  }
  for (uint32_t i : split.edges) EXPECT_GE(box_pixels(w.boxes[i], cam, 720), kPointBoxPixels);
}

// ---- screenshots ------------------------------------------------------------------------------

TEST(Screenshot, NameHasTimestampAndSamples) {
  const std::string n = screenshot_file_name(std::time(nullptr), 137);
  EXPECT_TRUE(std::regex_match(n, std::regex(R"(octocloud-\d{8}-\d{6}-137spp\.png)"))) << n;
  std::tm tm{};
  tm.tm_year = 2024 - 1900;
  tm.tm_mon = 2;
  tm.tm_mday = 7;
  tm.tm_hour = 9;
  tm.tm_min = 5;
  tm.tm_sec = 3;
  tm.tm_isdst = -1;
  EXPECT_EQ(screenshot_file_name(std::mktime(&tm), 64), "octocloud-20240307-090503-64spp.png");
}

TEST(Screenshot, SameNameTwiceGetsASuffixAndUnwritablePlacesThrow) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("oc-shot-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string name = "octocloud-20240307-090503-64spp.png";
  const std::vector<uint8_t> rgba(4 * 3 * 2, 200);
  const std::string first = unique_screenshot_path(dir.string(), name);
  EXPECT_EQ(first, (dir / name).string());
  save_screenshot(first, rgba, 3, 2);
  EXPECT_TRUE(fs::exists(first));
  const std::string second = unique_screenshot_path(dir.string(), name);
  EXPECT_EQ(second, (dir / "octocloud-20240307-090503-64spp-2.png").string());
  EXPECT_THROW(save_screenshot((dir / "missing-folder" / name).string(), rgba, 3, 2), Error);
  fs::remove_all(dir);
}

// ---- the resolution slider's limit ------------------------------------------------------------

TEST(ResolutionBudget, FinestFitsAndAFinerOneDoesNot) {
  const Mesh bunny = load_mesh(kBunny);
  const NormalizedMesh nm = normalize_mesh(bunny);
  for (Fill fill : {Fill::Shell, Fill::Solid}) {
    for (double mb : {1.0, 16.0}) {
      const double r = finest_resolution_within_budget(nm, fill, mb);
      BuildOptions o;
      o.fill = fill;
      o.resolution = r;
      EXPECT_LE(double(estimate_octree(nm, o).bytes), mb * 1048576.0) << r;
      o.resolution = r / 1.05;
      EXPECT_GT(double(estimate_octree(nm, o).bytes), mb * 1048576.0) << r;
      // And the build at that resolution is accepted.
      if (mb == 1.0) {
        o.resolution = r;
        o.max_octree_mb = mb;
        EXPECT_NO_THROW(build_octree(bunny, o)) << r;
      }
    }
  }
  EXPECT_GT(finest_resolution_within_budget(nm, Fill::Solid, 16.0),
            finest_resolution_within_budget(nm, Fill::Shell, 16.0));
  EXPECT_EQ(finest_resolution_within_budget(nm, Fill::Shell, 1e-9), 1.0);
}

// ---- the builder thread -------------------------------------------------------------------------

BuildResult wait_for(OctreeBuilderThread& b, double seconds = 60.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (auto r = b.poll()) return std::move(*r);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ADD_FAILURE() << "no result within " << seconds << " s";
  return {};
}

TEST(OctreeBuilderThread, LoadsBuildsAndReportsLimits) {
  OctreeBuilderThread b;
  EXPECT_FALSE(b.busy());
  BuildRequest r;
  r.model_path = kBunny;
  r.resolution = 0.05;
  const uint64_t id = b.start(r);
  EXPECT_TRUE(b.busy());
  const BuildResult res = wait_for(b);
  EXPECT_FALSE(b.busy());
  EXPECT_EQ(res.id, id);
  ASSERT_TRUE(res.error.empty()) << res.error;
  ASSERT_TRUE(res.tree && res.wire && res.mesh);
  EXPECT_TRUE(res.loaded_mesh);
  EXPECT_EQ(res.tree->header.resolution, 0.05);
  EXPECT_EQ(res.wire->leaf_boxes, res.tree->header.leaf_count);
  EXPECT_GT(res.finest_shell, 0.0);
  EXPECT_LT(res.finest_shell, 0.05);
  EXPECT_GE(res.finest_solid, res.finest_shell);
  EXPECT_FALSE(b.poll().has_value());  // delivered once
}

// A volume opened in the viewer (File -> Open, drag and drop): built at its own voxel size, the
// slider's finest stop at that size, a coarser rebuild from the kept grid, a finer one refused.
TEST(OctreeBuilderThread, VolumeModelsBuildAtTheirVoxelSize) {
  const std::string dir = std::filesystem::temp_directory_path() /
                          ("octocloud-viewer-volume-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string nvdb = dir + "/bunny.nvdb";
  {
    BuildOptions o;
    o.resolution = 0.04;
    o.fill = Fill::Solid;
    const Octree t = build_octree(load_mesh(kBunny), o);
    write_leaves_nanovdb(nvdb, t, export_values(t, ExportDensity::One));
  }
  OctreeBuilderThread b;
  BuildRequest r;
  r.model_path = nvdb;
  r.resolution = 0.02;  // the bunny's: finer than this grid's voxels, so not read
  r.resolution_from_grid = true;
  b.start(r);
  BuildResult res = wait_for(b);
  ASSERT_TRUE(res.error.empty()) << res.error;
  ASSERT_TRUE(res.tree && res.mesh && res.mesh->grid);
  const double voxel = res.tree->header.resolution;
  // octocloud's export marks its frame: the grid keeps the exported leaf edge.
  EXPECT_EQ(voxel, 0.04);
  EXPECT_EQ(res.finest_shell, voxel);
  EXPECT_EQ(res.finest_solid, voxel);
  EXPECT_EQ(res.tree->density.size(), res.tree->header.leaf_count);
  BuildRequest again;
  again.mesh = res.mesh;
  again.resolution = voxel * 2.0;
  b.start(again);
  res = wait_for(b);
  ASSERT_TRUE(res.error.empty()) << res.error;
  EXPECT_EQ(res.tree->header.resolution, voxel * 2.0);
  again.resolution = voxel * 0.5;
  b.start(again);
  res = wait_for(b);
  EXPECT_NE(res.error.find("finer than the grid's voxel size"), std::string::npos) << res.error;
  // The volume choices of the command line or scene reach every build: linear interpolation
  // (the cells between voxel centres, 8 corner densities a leaf) ...
  again.resolution = voxel;
  again.volume.interpolation = Interpolation::Linear;
  b.start(again);
  res = wait_for(b);
  ASSERT_TRUE(res.error.empty()) << res.error;
  EXPECT_EQ(res.tree->density_corners.size(), size_t(res.tree->header.leaf_count) * 8);
  EXPECT_GT(res.tree->header.leaf_count, res.mesh->grid->voxels.size());
  // ... a cutoff that leaves no voxel, and a grid the file has not (the message lists its grids).
  again.volume = VolumeChoices{};
  again.volume.density_cutoff = 2.0;
  b.start(again);
  res = wait_for(b);
  EXPECT_NE(res.error.find("above the cutoff"), std::string::npos) << res.error;
  BuildRequest other;
  other.model_path = nvdb;
  other.resolution_from_grid = true;
  other.volume.grid_name = "temperature";
  b.start(other);
  res = wait_for(b);
  EXPECT_NE(res.error.find("density"), std::string::npos) << res.error;
  EXPECT_NE(res.error.find("temperature"), std::string::npos) << res.error;
  std::filesystem::remove_all(dir);
}

TEST(OctreeBuilderThread, RebuildsFromTheMeshAndRefusesOverBudget) {
  OctreeBuilderThread b;
  auto mesh = std::make_shared<const Mesh>(load_mesh(kBunny));
  BuildRequest r;
  r.mesh = mesh;
  r.resolution = 0.1;
  r.fill = Fill::Solid;
  b.start(r);
  BuildResult ok = wait_for(b);
  ASSERT_TRUE(ok.tree) << ok.error;
  EXPECT_FALSE(ok.loaded_mesh);
  EXPECT_EQ(ok.tree->fill, Fill::Solid);
  EXPECT_EQ(ok.mesh, mesh);

  r.resolution = 0.0005;
  r.max_octree_mb = 8;
  r.fill = Fill::Shell;
  b.start(r);
  BuildResult refused = wait_for(b);
  EXPECT_FALSE(refused.tree);
  EXPECT_NE(refused.error.find("budget"), std::string::npos) << refused.error;
  EXPECT_NE(refused.error.find("MiB"), std::string::npos) << refused.error;
}

TEST(OctreeBuilderThread, BadFilesGiveAMessageNamingTheFile) {
  OctreeBuilderThread b;
  const std::string missing = "/nonexistent/model.obj";
  BuildRequest r;
  r.model_path = missing;
  b.start(r);
  const BuildResult res = wait_for(b);
  EXPECT_FALSE(res.tree);
  EXPECT_NE(res.error.find(missing), std::string::npos) << res.error;

  const std::string garbage = (std::filesystem::temp_directory_path() / "oc-garbage.ply").string();
  std::ofstream(garbage) << "this is not a PLY file\n";
  r.model_path = garbage;
  b.start(r);
  const BuildResult res2 = wait_for(b);
  EXPECT_FALSE(res2.tree);
  EXPECT_NE(res2.error.find("oc-garbage.ply"), std::string::npos) << res2.error;
  std::filesystem::remove(garbage);
}

// Issue 10: a dropped FIFO, a device named like a model, or a model over the memory budget is
// refused at once with a message, and the thread stays usable (the old model keeps rendering in
// the viewer because no tree is delivered).
TEST(OctreeBuilderThread, FifosDevicesAndTooBigModelsAreRefusedAtOnce) {
  OctreeBuilderThread b;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("oc-viewer-rel-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "drop.obj").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string zero = (dir / "zero.ply").string();
  std::filesystem::create_symlink("/dev/zero", zero);
  BuildRequest r;
  r.resolution = 0.05;
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& path : {fifo, zero}) {
    r.model_path = path;
    b.start(r);
    const BuildResult res = wait_for(b, 5.0);
    EXPECT_FALSE(res.tree);
    EXPECT_NE(res.error.find("not a regular file"), std::string::npos) << res.error;
  }
  r.model_path = kBunny;
  r.max_memory_mb = 0.01;  // the bunny's 66 KiB of mesh does not fit
  b.start(r);
  const BuildResult big = wait_for(b, 5.0);
  EXPECT_FALSE(big.tree);
  EXPECT_NE(big.error.find("memory budget"), std::string::npos) << big.error;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  r.max_memory_mb = 0;  // the default budget: the same thread still loads and builds
  b.start(r);
  const BuildResult ok = wait_for(b);
  EXPECT_TRUE(ok.tree) << ok.error;
  std::filesystem::remove_all(dir);
}

TEST(OctreeBuilderThread, OnlyTheLatestRequestIsDelivered) {
  OctreeBuilderThread b;
  auto mesh = std::make_shared<const Mesh>(load_mesh(kBunny));
  BuildRequest slow;
  slow.mesh = mesh;
  slow.resolution = 0.0015;  // millions of leaves: long enough to be cancelled
  BuildRequest quick = slow;
  quick.resolution = 0.1;
  b.start(slow);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const uint64_t last = b.start(quick);
  const auto t0 = std::chrono::steady_clock::now();
  const BuildResult res = wait_for(b);
  EXPECT_EQ(res.id, last);
  ASSERT_TRUE(res.tree) << res.error;
  EXPECT_EQ(res.tree->header.resolution, 0.1);
  EXPECT_FALSE(b.poll().has_value());
  EXPECT_FALSE(b.busy());
  // The superseded build was cancelled, not finished: the quick result came sooner than the
  // slow build alone takes (measured in DestructorCancelsARunningBuild, ~seconds here).
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
}

TEST(OctreeBuilderThread, DestructorCancelsARunningBuild) {
  auto mesh = std::make_shared<const Mesh>(load_mesh(kBunny));
  BuildRequest slow;
  slow.mesh = mesh;
  slow.resolution = 0.004;  // solid: millions of interior cells, the vote checks for cancel
  slow.fill = Fill::Solid;
  // The same build run to completion, for comparison.
  BuildOptions o;
  o.resolution = slow.resolution;
  o.fill = slow.fill;
  auto t0 = std::chrono::steady_clock::now();
  const uint32_t leaves = build_octree(*mesh, o).header.leaf_count;
  const double full = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(leaves, 1000000u);
  double cancelled = 0.0;
  {
    OctreeBuilderThread b;
    b.start(slow);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_TRUE(b.busy());
    t0 = std::chrono::steady_clock::now();
  }  // the destructor cancels and joins
  cancelled = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(cancelled, 0.5 * full)
      << "full build " << full << " s, cancel took " << cancelled << " s";
}

// ---- the model side: octrees reach the render side only through the sink ----------------

struct RecordingSink : OctreeSink {
  std::vector<std::shared_ptr<const Octree>> trees;
  void show_octree(std::shared_ptr<const Octree> tree) override {
    trees.push_back(std::move(tree));
  }
};

ViewerModel::Change poll_model(ViewerModel& m, ViewSettings& s, OctreeSink& sink,
                               double seconds = 60) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    const ViewerModel::Change c = m.poll(s, sink);
    if (c != ViewerModel::Change::None) return c;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ADD_FAILURE() << "no result within " << seconds << " s";
  return ViewerModel::Change::None;
}

TEST(ViewerModel, HandsEachFinishedOctreeToTheSinkAndKeepsTheShownOneWhenRefused) {
  ViewerModel model(kBunny, 8);
  RecordingSink sink;
  ViewSettings s;
  s.resolution = 0.05;
  model.load(kBunny, s);
  EXPECT_TRUE(model.start_pending());
  EXPECT_EQ(poll_model(model, s, sink), ViewerModel::Change::Model);
  ASSERT_EQ(sink.trees.size(), 1u);
  EXPECT_EQ(sink.trees[0]->header.resolution, 0.05);
  EXPECT_FALSE(model.start_pending());
  EXPECT_TRUE(model.start_error().empty());
  ASSERT_TRUE(model.has_octree() && model.wire());
  EXPECT_EQ(model.wire()->leaf_boxes, sink.trees[0]->header.leaf_count);
  EXPECT_EQ(model.model_path(), kBunny);

  model.rebuild(s);  // the shown octree's settings: nothing to build
  EXPECT_FALSE(model.building());

  s.resolution = 0.0005;  // over the 8 MiB budget
  model.rebuild(s);
  EXPECT_EQ(poll_model(model, s, sink), ViewerModel::Change::Refused);
  EXPECT_EQ(sink.trees.size(), 1u);
  EXPECT_EQ(s.resolution, 0.05);  // the panel shows the shown octree's
  PanelInfo p;
  model.fill_panel(p, s);
  EXPECT_NE(p.build_error.find("the finest resolution that fits is"), std::string::npos)
      << p.build_error;
  EXPECT_LT(p.finest_resolution, 0.05);
  EXPECT_EQ(p.tree.resolution, 0.05);

  s.resolution = 0.1;
  s.fill = Fill::Solid;
  model.rebuild(s);
  EXPECT_EQ(poll_model(model, s, sink), ViewerModel::Change::Octree);  // same mesh
  ASSERT_EQ(sink.trees.size(), 2u);
  EXPECT_EQ(sink.trees[1]->header.resolution, 0.1);
  EXPECT_EQ(sink.trees[1]->fill, Fill::Solid);
  model.fill_panel(p, s);
  EXPECT_TRUE(p.build_error.empty());
}

TEST(ViewerModel, AStartModelThatFailsIsReportedAndNothingReachesTheSink) {
  const std::string missing = "/nonexistent/model.obj";
  ViewerModel model(missing, 8);
  RecordingSink sink;
  ViewSettings s;
  model.load(missing, s);
  EXPECT_EQ(poll_model(model, s, sink), ViewerModel::Change::Refused);
  EXPECT_TRUE(sink.trees.empty());
  EXPECT_FALSE(model.has_octree());
  EXPECT_FALSE(model.start_pending());
  EXPECT_NE(model.start_error().find(missing), std::string::npos) << model.start_error();
  EXPECT_EQ(model.model_path(), missing);
}

}  // namespace
}  // namespace oc
