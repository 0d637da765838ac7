// Volume models (.vdb, .nvdb): the round trip mesh -> file -> octree byte for byte, the box
// filter against brute-force averaging, and every bad input refused with one clear line.
#include <gtest/gtest.h>
#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridChecksum.h>
#include <nanovdb/util/GridValidator.h>
#include <nanovdb/util/IO.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>

#include "app/grid_export.h"
#include "app/render_job.h"
#include "base/check.h"
#include "mesh/mesh.h"
#include "octree/build.h"
#include "octree/build_grid.h"
#include "octree/morton.h"
#include "render/renderer.h"
#include "tests/unit/test_helpers.h"

#if defined(OC_HAVE_OPENVDB)
#include <openvdb/openvdb.h>
#endif

namespace oc {
namespace {

namespace fs = std::filesystem;

class VolumeDir {
 public:
  VolumeDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("octocloud-volume-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~VolumeDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return path(name);
  }

 private:
  fs::path path_;
};

std::string read_all(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string load_error(const std::string& path, const GridSelection& sel = {},
                       const ReadLimits& limits = default_read_limits()) {
  try {
    load_mesh(path, limits, sel);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

Mesh bunny() {
  return load_mesh(std::string(OC_SOURCE_DIR) + "/assets/bunny.obj");
}

// The bunny's octree, the mesh the volume files are made from.
Octree bunny_tree(double resolution, Fill fill, bool coverage = false) {
  BuildOptions o;
  o.resolution = resolution;
  o.fill = fill;
  o.coverage = coverage;
  return build_octree(bunny(), o);
}

// The traversal's arrays, the leaves and the header's placement: equal byte for byte.
void expect_same_octree(const Octree& a, const Octree& b) {
  EXPECT_EQ(a.header.depth, b.header.depth);
  EXPECT_EQ(a.header.resolution, b.header.resolution);
  EXPECT_EQ(a.header.root_size, b.header.root_size);
  EXPECT_EQ(a.header.root_min.x, b.header.root_min.x);
  EXPECT_EQ(a.header.root_min.y, b.header.root_min.y);
  EXPECT_EQ(a.header.root_min.z, b.header.root_min.z);
  EXPECT_EQ(a.header.node_count, b.header.node_count);
  ASSERT_EQ(a.header.leaf_count, b.header.leaf_count);
  EXPECT_EQ(a.leaf_codes, b.leaf_codes);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(0, std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(OctreeNode)));
  ASSERT_EQ(a.bricks.size(), b.bricks.size());
  EXPECT_EQ(0, std::memcmp(a.bricks.data(), b.bricks.data(), a.bricks.size() * 16));
  ASSERT_EQ(a.upper64.size(), b.upper64.size());
  EXPECT_EQ(0, std::memcmp(a.upper64.data(), b.upper64.data(), a.upper64.size() * 16));
}

struct RoundTrip {
  const char* ext;
  Fill fill;
  double res;
  bool coverage;
  const char* model = "bunny.obj";  // under assets/ (the dragon's: scripts/fetch-assets.sh)
};

class VolumeRoundTrip : public ::testing::TestWithParam<RoundTrip> {};

TEST_P(VolumeRoundTrip, MeshToFileToOctreeIsTheSameOctree) {
  const RoundTrip t = GetParam();
#if !defined(OC_HAVE_OPENVDB)
  if (std::string(t.ext) == ".vdb") GTEST_SKIP() << "built without OpenVDB";
#endif
  const std::string model = std::string(OC_SOURCE_DIR) + "/assets/" + t.model;
  if (!fs::exists(model)) GTEST_SKIP() << t.model << " not fetched (scripts/fetch-assets.sh)";
  VolumeDir dir;
  BuildOptions o;
  o.resolution = t.res;
  o.fill = t.fill;
  o.coverage = t.coverage;
  const Octree tree = build_octree(load_mesh(model), o);
  const std::vector<float> values =
      export_values(tree, t.coverage ? ExportDensity::Coverage : ExportDensity::One);
  const std::string path = dir.path(std::string("leaves") + t.ext);
  if (std::string(t.ext) == ".vdb")
    write_leaves_openvdb(path, tree, values);
  else
    write_leaves_nanovdb(path, tree, values);
  const Mesh volume = load_mesh(path);
  ASSERT_TRUE(volume.is_volume());
  if (std::string(t.ext) == ".nvdb") {
    // NanoVDB's own reader takes the file too: the grid, its voxels, its checksum.
    auto handle = nanovdb::io::readGrid(path);
    const auto* g = handle.grid<float>();
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(std::string(g->gridName()), "density");
    EXPECT_EQ(g->activeVoxelCount(), uint64_t(tree.header.leaf_count));
    EXPECT_TRUE(nanovdb::isValid(*g, true, false));
  }
  EXPECT_EQ(volume.grid->name, "density");
  // The file says it is in octocloud's world frame, so plain --model gives the same octree:
  // no --keep-units.
  EXPECT_TRUE(volume.grid->octocloud_frame);
  BuildOptions back;
  back.resolution_from_grid = true;
  // Coverage 0 (a shell leaf with no sample inside) is a leaf too: keep every active voxel.
  back.density_cutoff = t.coverage ? -1.0 : 0.0;
  const Octree again = build_octree(volume, back);
  expect_same_octree(tree, again);
  ASSERT_EQ(again.density.size(), size_t(tree.header.leaf_count));
  for (uint32_t i = 0; i < tree.header.leaf_count; ++i)
    ASSERT_EQ(again.density[i], values[i]) << "leaf " << i;
  // Given the resolution by hand (the value export-leaves printed), the same.
  back.resolution_from_grid = false;
  back.resolution = t.res;
  expect_same_octree(tree, build_octree(volume, back));
}

INSTANTIATE_TEST_SUITE_P(
    BunnyAndDragons, VolumeRoundTrip,
    ::testing::Values(
        RoundTrip{".nvdb", Fill::Shell, 0.02, false}, RoundTrip{".nvdb", Fill::Solid, 0.013, false},
        RoundTrip{".nvdb", Fill::Solid, 0.03, true}, RoundTrip{".vdb", Fill::Shell, 0.02, false},
        RoundTrip{".vdb", Fill::Solid, 0.011, false}, RoundTrip{".vdb", Fill::Solid, 0.025, true},
        RoundTrip{".nvdb", Fill::Shell, 0.01, false, "dragon_vrip_res4.ply.gz"},
        RoundTrip{".vdb", Fill::Solid, 0.004, true, "dragon_vrip_res4.ply.gz"},
        RoundTrip{".nvdb", Fill::Solid, 0.005, true, "dragon_vrip_res3.ply.gz"},
        RoundTrip{".vdb", Fill::Shell, 0.01, false, "dragon_vrip_res3.ply.gz"}));

// A grid without octocloud's frame marker (any other program's) is normalised as a mesh is,
// unless --keep-units: the same leaves, placed so that the largest side of their box is 1
// (centred), with the voxel size as the leaf edge.
TEST(VolumeModel, NormalisedPlacementKeepsTheVoxels) {
  VolumeDir dir;
  const Octree tree = bunny_tree(0.02, Fill::Solid);
  const std::string path = dir.path("b.nvdb");
  write_leaves_nanovdb(path, tree, export_values(tree, ExportDensity::One));
  Mesh foreign = load_mesh(path);
  auto unmarked = std::make_shared<DensityGrid>(*foreign.grid);
  unmarked->octocloud_frame = false;
  foreign.grid = unmarked;
  BuildOptions back;
  back.resolution_from_grid = true;
  const Octree again = build_octree(foreign, back);
  EXPECT_EQ(again.header.leaf_count, tree.header.leaf_count);
  const CellBox b = again.leaf_cells_box();
  uint32_t widest = 0;
  for (int k = 0; k < 3; ++k) widest = std::max(widest, b.hi[k] - b.lo[k]);
  EXPECT_NEAR(again.header.resolution * widest, 1.0, 1e-12);
  // Centred within half a voxel on every axis.
  for (int k = 0; k < 3; ++k) {
    const double lo = again.header.root_min[k] + b.lo[k] * again.header.resolution;
    const double hi = again.header.root_min[k] + b.hi[k] * again.header.resolution;
    EXPECT_LE(std::fabs(lo + hi), again.header.resolution * 1.0000001) << k;
  }
}

// A grid built in memory: voxels at random in a box, random densities.
Mesh random_grid(uint32_t seed, int n, int extent, double voxel, Vec3d corner) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(-extent / 2, extent / 2);
  std::uniform_real_distribution<float> v(0.0f, 3.0f);
  auto g = std::make_shared<DensityGrid>();
  g->name = "density";
  g->voxel_size = voxel;
  g->corner = corner;
  std::set<std::array<int32_t, 3>> seen;
  while (int(g->voxels.size()) < n) {
    const std::array<int32_t, 3> p{c(rng), c(rng), c(rng)};
    if (!seen.insert(p).second) continue;
    g->voxels.push_back(p);
    g->values.push_back(v(rng) < 0.3f ? 0.0f : v(rng));  // some at the cutoff
  }
  Mesh m;
  m.source = "random grid";
  m.grid = g;
  return m;
}

TEST(VolumeModel, BoxFilterMatchesBruteForceAveraging) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const Mesh m = random_grid(seed, 300, 14, 0.37 + 0.1 * seed, Vec3d(0.3, -1.1, 2.0 * seed));
    const DensityGrid& g = *m.grid;
    for (double leaf_in_voxels : {1.0, 1.37, 2.0, 2.5, 4.0}) {
      for (bool keep : {false, true}) {
        BuildOptions o;
        o.keep_units = keep;
        const GridFrame f = grid_frame(m, 0.0, keep);
        o.resolution = f.voxel_world * leaf_in_voxels;
        const Octree t = build_octree(m, o);
        // Brute force: every leaf cell of the root's box the voxels reach, every voxel, in world
        // units.
        const OctreeHeader& h = t.header;
        const double r = h.resolution, vw = f.voxel_world;
        std::map<uint64_t, double> want;
        for (size_t i = 0; i < g.voxels.size(); ++i) {
          if (!(g.values[i] > 0.0f)) continue;
          double lo[3], hi[3];
          for (int k = 0; k < 3; ++k) {
            lo[k] = (g.corner[k] + g.voxels[i][k] * g.voxel_size - f.center[k]) * f.scale;
            hi[k] = lo[k] + vw;
          }
          const uint32_t cells = 1u << h.depth;
          for (uint32_t x = 0; x < cells; ++x) {
            const double cx0 = h.root_min.x + x * r,
                         ox = std::min(hi[0], cx0 + r) - std::max(lo[0], cx0);
            if (ox <= 1e-9 * vw) continue;
            for (uint32_t y = 0; y < cells; ++y) {
              const double cy0 = h.root_min.y + y * r,
                           oy = std::min(hi[1], cy0 + r) - std::max(lo[1], cy0);
              if (oy <= 1e-9 * vw) continue;
              for (uint32_t z = 0; z < cells; ++z) {
                const double cz0 = h.root_min.z + z * r,
                             oz = std::min(hi[2], cz0 + r) - std::max(lo[2], cz0);
                if (oz <= 1e-9 * vw) continue;
                want[morton_encode(x, y, z)] += g.values[i] * ox * oy * oz / (r * r * r);
              }
            }
          }
        }
        ASSERT_EQ(t.header.leaf_count, want.size())
            << "seed " << seed << " L " << leaf_in_voxels << " keep " << keep;
        size_t i = 0;
        for (const auto& [code, d] : want) {
          ASSERT_EQ(t.leaf_codes[i], code);
          ASSERT_NEAR(t.density[i], d, 1e-5 * d + 1e-6) << "leaf " << i;
          ++i;
        }
      }
    }
  }
}

TEST(VolumeModel, NativeResolutionIsOneLeafAVoxelAboveTheCutoff) {
  const Mesh m = random_grid(9, 500, 20, 0.1, Vec3d(0.05, 0.0, -3.0));
  uint64_t above = 0;
  for (float v : m.grid->values) above += v > 1.0f;
  BuildOptions o;
  o.resolution_from_grid = true;
  o.density_cutoff = 1.0;
  const Octree t = build_octree(m, o);
  EXPECT_EQ(t.header.leaf_count, above);
  double sum = 0, want = 0;
  for (float d : t.density) sum += d;
  for (float v : m.grid->values) want += v > 1.0f ? v : 0.0f;
  EXPECT_NEAR(sum, want, 1e-9 * want);
}

TEST(VolumeModel, FinerThanTheVoxelSizeIsRefusedNamingIt) {
  const Mesh m = random_grid(3, 50, 10, 1.0, Vec3d(0.0));
  const GridFrame f = grid_frame(m, 0.0, false);
  BuildOptions o;
  o.resolution = f.voxel_world * 0.7;
  try {
    build_octree(m, o);
    FAIL() << "built";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "finer than the grid's voxel size");
  }
  o.resolution = f.voxel_world * (1.0 + 1e-8);  // typed from a printed value: the grid's own
  EXPECT_EQ(build_octree(m, o).header.resolution, f.voxel_world);
}

TEST(VolumeModel, OverTheOctreeBudgetNamesAResolutionThatFits) {
  const Mesh m = random_grid(4, 4000, 30, 1.0, Vec3d(0.0));
  BuildOptions o;
  o.resolution_from_grid = true;
  o.max_octree_mb = 0.05;
  std::string msg;
  try {
    build_octree(m, o);
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_HAS(msg, "over the octree memory budget");
  const size_t at = msg.find("--res ");
  ASSERT_NE(at, std::string::npos) << msg;
  o.resolution_from_grid = false;
  o.resolution = std::stod(msg.substr(at + 6));
  EXPECT_NO_THROW(build_octree(m, o));
}

TEST(VolumeModel, NothingAboveTheCutoffIsRefused) {
  const Mesh m = random_grid(5, 40, 10, 1.0, Vec3d(0.0));
  BuildOptions o;
  o.resolution_from_grid = true;
  o.density_cutoff = 100.0;
  EXPECT_THROW(build_octree(m, o), Error);
}

// The density in both models: a volume of the mesh's leaves with density 1 renders as the mesh
// (the transmittance through (1 - alpha)^1 to rounding, the optical depth exactly); density 1/2
// halves the optical depth and takes the square root of the transmittance.
TEST(VolumeModel, DensityScalesBothModels) {
  VolumeDir dir;
  const Octree mesh_tree = bunny_tree(0.05, Fill::Solid);
  std::vector<float> values = export_values(mesh_tree, ExportDensity::One);
  BuildOptions back;
  back.keep_units = true;
  back.resolution_from_grid = true;
  write_leaves_nanovdb(dir.path("one.nvdb"), mesh_tree, values);
  const Octree one = build_octree(load_mesh(dir.path("one.nvdb")), back);
  for (float& v : values) v = 0.5f;
  write_leaves_nanovdb(dir.path("half.nvdb"), mesh_tree, values);
  const Octree half = build_octree(load_mesh(dir.path("half.nvdb")), back);
  RenderJob job;
  load_scene_file(test::asset("scenes/bunny.json"), job);
  job.frame.width = 48;
  job.frame.height = 40;
  job.frame.jitter = false;
  job.scene.alpha = 0.3f;
  job.scene.sigma_t = 7.0f;
  auto image = [&](const Octree& t, Aov aov, CloudModel model) {
    job.frame.aov = aov;
    job.scene.model = model;
    auto r = make_cpu_renderer();
    r->set_octree(t);
    r->set_frame(job.scene, job.camera, job.frame);
    r->render_pass(1);
    std::vector<float> px;
    r->film().read_mean(px);
    return px;
  };
  const auto t_mesh = image(mesh_tree, Aov::Transmittance, CloudModel::OpacityPerLeaf);
  const auto t_one = image(one, Aov::Transmittance, CloudModel::OpacityPerLeaf);
  const auto t_half = image(half, Aov::Transmittance, CloudModel::OpacityPerLeaf);
  const auto d_mesh = image(mesh_tree, Aov::OpticalDepth, CloudModel::Physical);
  const auto d_one = image(one, Aov::OpticalDepth, CloudModel::Physical);
  const auto d_half = image(half, Aov::OpticalDepth, CloudModel::Physical);
  size_t covered = 0;
  for (size_t i = 0; i < t_mesh.size(); ++i) {
    covered += t_mesh[i] < 0.99f;
    ASSERT_NEAR(t_one[i], t_mesh[i], 1e-5f * std::max(1.0f, t_mesh[i])) << i;
    ASSERT_NEAR(t_half[i], std::sqrt(t_mesh[i]), 2e-5f) << i;
    ASSERT_EQ(d_one[i], d_mesh[i]) << i;
    ASSERT_NEAR(d_half[i], 0.5f * d_mesh[i], 1e-6f * d_mesh[i] + 1e-9f) << i;
  }
  EXPECT_GT(covered, t_mesh.size() / 10);  // the bunny fills part of the image
}

// ---- bad files -----------------------------------------------------------------------------

std::string nanovdb_bunny(const VolumeDir& dir) {
  const Octree tree = bunny_tree(0.05, Fill::Shell);
  const std::string p = dir.path("real.nvdb");
  write_leaves_nanovdb(p, tree, export_values(tree, ExportDensity::One));
  return p;
}

TEST(VolumeFiles, NanoVdbTruncatedOrCorruptIsOneLine) {
  VolumeDir dir;
  const std::string real = read_all(nanovdb_bunny(dir));
  ASSERT_GT(real.size(), 1000u);
  EXPECT_HAS(load_error(dir.write("empty.nvdb", "")), "empty");
  EXPECT_HAS(load_error(dir.write("text.nvdb", "hello, not a grid")), "not a NanoVDB file");
  for (size_t cut : {size_t(10), size_t(100), size_t(250), real.size() / 2, real.size() - 1}) {
    const std::string msg = load_error(dir.write("cut.nvdb", real.substr(0, cut)));
    EXPECT_HAS(msg, "truncated");
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // Flipped bytes anywhere: refused (checksum, sizes, names), never a crash.
  std::mt19937 rng(7);
  int refused = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::string bad = real;
    const size_t at = rng() % bad.size();
    bad[at] = char(bad[at] ^ (1 + rng() % 255));
    const std::string msg = load_error(dir.write("flip.nvdb", bad));
    refused += !msg.empty();
  }
  EXPECT_GE(refused, 190);  // a flip in padding or an unread field may pass
  // A grid buffer claiming more than the budget: refused before allocating.
  ReadLimits small = default_read_limits();
  small.max_mesh_bytes = 4096;
  EXPECT_HAS(load_error(dir.write("ok.nvdb", real), {}, small), "over the memory budget");
  EXPECT_HAS(load_error(dir.path("ok.nvdb"), GridSelection{"temperature"}), "no grid named");
}

// The frame marker's blind-data records, made hostile with the checksum recomputed (so NanoVDB's
// validator passes and the reader's own bounds checks are what refuse them): records outside the
// buffer, a name without its terminator, the marker's data outside the buffer. A marker with
// another value is read as no marker.
TEST(VolumeFiles, NanoVdbFrameMarkerRecordsAreChecked) {
  VolumeDir dir;
  const std::string real = nanovdb_bunny(dir);
  ASSERT_TRUE(load_mesh(real).grid->octocloud_frame);
  int variant = 0;
  auto rewrite = [&](const std::function<void(nanovdb::NanoGrid<float>&)>& edit) {
    auto handle = nanovdb::io::readGrid(real);
    nanovdb::NanoGrid<float>* g = handle.grid<float>();
    EXPECT_NE(g, nullptr);
    edit(*g);
    nanovdb::updateChecksum(*g, nanovdb::ChecksumMode::Full);
    const std::string out = dir.path("marker-" + std::to_string(variant++) + ".nvdb");
    nanovdb::io::writeGrid(out, handle, nanovdb::io::Codec::NONE);
    return out;
  };
  auto meta = [](nanovdb::NanoGrid<float>& g) {
    return const_cast<nanovdb::GridBlindMetaData*>(&g.blindMetaData(0));
  };
  EXPECT_HAS(load_error(rewrite([](nanovdb::NanoGrid<float>& g) {
               g.data()->mBlindMetadataOffset = int64_t(g.gridSize()) + 64;
             })),
             "blind data records outside");
  EXPECT_HAS(load_error(rewrite(
                 [](nanovdb::NanoGrid<float>& g) { g.data()->mBlindMetadataCount = 1u << 30; })),
             "blind data records outside");
  EXPECT_HAS(load_error(rewrite([&](nanovdb::NanoGrid<float>& g) {
               std::memset(meta(g)->mName, 'x', sizeof(meta(g)->mName));
             })),
             "without its terminator");
  EXPECT_HAS(load_error(rewrite([&](nanovdb::NanoGrid<float>& g) {
               meta(g)->mByteOffset = int64_t(g.gridSize()) * 4;
             })),
             "frame marker outside");
  EXPECT_HAS(
      load_error(rewrite([&](nanovdb::NanoGrid<float>& g) { meta(g)->mElementCount = 1u << 20; })),
      "frame marker outside");
  const std::string other = rewrite([&](nanovdb::NanoGrid<float>& g) {
    std::memcpy(const_cast<char*>(meta(g)->getBlindData<char>()), "wrong", 5);
  });
  EXPECT_FALSE(load_mesh(other).grid->octocloud_frame);
}

TEST(VolumeFiles, FifoIsRefusedAtOnce) {
  VolumeDir dir;
  for (const char* name : {"pipe.nvdb", "pipe.vdb"}) {
    const std::string p = dir.path(name);
    ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
    EXPECT_HAS(load_error(p), "not a regular file");
  }
}

#if defined(OC_HAVE_OPENVDB)

std::string write_vdb(const VolumeDir& dir, const std::string& name, openvdb::GridPtrVec grids) {
  const std::string p = dir.path(name);
  openvdb::io::File(p).write(grids);
  return p;
}

openvdb::FloatGrid::Ptr small_float_grid(const std::string& name, float value = 1.0f) {
  auto g = openvdb::FloatGrid::create(0.0f);
  g->setName(name);
  auto acc = g->getAccessor();
  for (int i = 0; i < 5; ++i) acc.setValue(openvdb::Coord(i, 2 * i, -i), value + float(i));
  g->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
  return g;
}

TEST(VolumeFiles, OpenVdbGridChoiceAndTypes) {
  openvdb::initialize();
  VolumeDir dir;
  // The only float grid, whatever its name; 'density' first among several.
  auto vel = openvdb::Vec3SGrid::create();
  vel->setName("velocity");
  vel->tree().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1, 0, 0));
  const std::string one = write_vdb(dir, "one.vdb", {small_float_grid("smoke"), vel});
  const Mesh m = load_mesh(one);
  EXPECT_EQ(m.grid->name, "smoke");
  EXPECT_EQ(m.grid->voxels.size(), 5u);
  EXPECT_EQ(m.grid->voxel_size, 0.5);
  const std::string two =
      write_vdb(dir, "two.vdb", {small_float_grid("temperature"), small_float_grid("flame")});
  EXPECT_HAS(load_error(two), "pick one with --grid NAME");
  EXPECT_HAS(load_error(two), "'flame' (float)");
  EXPECT_EQ(load_mesh(two, default_read_limits(), {"flame"}).grid->name, "flame");
  EXPECT_HAS(load_error(two, {"density"}), "no grid named 'density'");
  EXPECT_HAS(load_error(write_vdb(dir, "vec.vdb", {vel})), "no float grid");
  vel->setName("density");
  EXPECT_HAS(load_error(write_vdb(dir, "vecd.vdb", {vel})), "holds vec3s values");
  auto ints = openvdb::Int32Grid::create(0);
  ints->setName("density");
  ints->tree().setValue(openvdb::Coord(1, 1, 1), 3);
  EXPECT_HAS(load_error(write_vdb(dir, "int.vdb", {ints})), "holds int32 values");
}

TEST(VolumeFiles, OpenVdbBadValuesTransformsAndBudget) {
  openvdb::initialize();
  VolumeDir dir;
  auto nan = small_float_grid("density");
  nan->tree().setValue(openvdb::Coord(9, 9, 9), std::nanf(""));
  EXPECT_HAS(load_error(write_vdb(dir, "nan.vdb", {nan})), "must be finite and not negative");
  auto neg = small_float_grid("density");
  neg->tree().setValue(openvdb::Coord(9, 9, 9), -0.5f);
  EXPECT_HAS(load_error(write_vdb(dir, "neg.vdb", {neg})), "density of -0.5");
  auto rot = small_float_grid("density");
  rot->transform().postRotate(0.3, openvdb::math::Y_AXIS);
  EXPECT_HAS(load_error(write_vdb(dir, "rot.vdb", {rot})), "not a uniform positive scale");
  auto aniso = small_float_grid("density");
  aniso->setTransform(openvdb::math::Transform::createLinearTransform(
      openvdb::math::Mat4d(1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1)));
  EXPECT_HAS(load_error(write_vdb(dir, "aniso.vdb", {aniso})), "non-uniformly scaled");
  // An active tile: its voxels count, and a budget too small refuses before reading the tree.
  auto tile = small_float_grid("density");
  tile->tree().addTile(1, openvdb::Coord(64, 64, 64), 0.25f, true);  // 8^3 voxels
  const std::string tp = write_vdb(dir, "tile.vdb", {tile});
  EXPECT_EQ(load_mesh(tp).grid->voxels.size(), 5u + 512u);
  ReadLimits small = default_read_limits();
  small.max_mesh_bytes = 1000;
  EXPECT_HAS(load_error(tp, {}, small), "over the memory budget");
  // Truncated and corrupted copies of a real file: one line each, never a crash.
  const std::string real = read_all(tp);
  for (size_t cut : {size_t(0), size_t(8), size_t(100), real.size() / 2}) {
    const std::string msg = load_error(dir.write("cut.vdb", real.substr(0, cut)));
    EXPECT_FALSE(msg.empty()) << cut;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  EXPECT_HAS(load_error(dir.write("text.vdb", "not a vdb file at all")), "not a VDB file");
  // Flipped bytes: refused or read, never a crash or a runaway allocation.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    std::string bad = real;
    const size_t at = rng() % std::min<size_t>(bad.size(), 600);  // the header and metadata
    bad[at] = char(bad[at] ^ (1 + rng() % 255));
    const std::string msg = load_error(dir.write("flip.vdb", bad));
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

#endif

}  // namespace
}  // namespace oc
