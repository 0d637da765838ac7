// export-leaves to .vdb and .nvdb (app/grid_export.h).
#include "app/grid_export.h"

#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridBuilder.h>
#include <nanovdb/util/GridChecksum.h>
#include <nanovdb/util/IO.h>

#include <cstring>
#include <sstream>

#include "app/atomic_file.h"
#include "base/check.h"
#include "mesh/density_grid.h"
#include "octree/morton.h"

#if defined(OC_HAVE_OPENVDB)
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#endif

namespace oc {

namespace {

void write_bytes(const std::string& path, const std::string& bytes) {
  AtomicFile out(path);  // renamed into place only when complete
  out.write(bytes.data(), bytes.size());
  out.commit();
}

// The world position of voxel (0, 0, 0)'s centre: root_min + resolution / 2.
Vec3d voxel_zero_centre(const OctreeHeader& h) {
  return Vec3d(h.root_min.x + 0.5 * h.resolution, h.root_min.y + 0.5 * h.resolution,
               h.root_min.z + 0.5 * h.resolution);
}

}  // namespace

std::vector<float> export_values(const Octree& tree, ExportDensity mode) {
  if (!tree.density.empty()) return tree.density;  // a volume model keeps its own
  std::vector<float> v(tree.header.leaf_count, 1.0f);
  if (mode == ExportDensity::Coverage) {
    OC_CHECK_EQ(tree.coverage.size(), size_t(tree.header.leaf_count));
    for (size_t i = 0; i < v.size(); ++i) v[i] = float(tree.coverage[i]) / 255.0f;
  }
  return v;
}

void write_leaves_nanovdb(const std::string& path, const Octree& tree,
                          const std::vector<float>& values) {
  OC_CHECK_EQ(values.size(), size_t(tree.header.leaf_count));
  // One block of blind data: the frame marker (mesh/density_grid.h), which NanoVDB's tools skip.
  const std::string marker(kOctocloudFrameValue);
  nanovdb::GridBuilder<float> builder(0.0f, nanovdb::GridClass::FogVolume, marker.size());
  builder.setChecksum(nanovdb::ChecksumMode::Full);  // readers can tell a corrupt copy
  auto acc = builder.getAccessor();
  for (uint32_t i = 0; i < tree.header.leaf_count; ++i) {
    uint32_t x, y, z;
    morton_decode(tree.leaf_codes[i], x, y, z);
    acc.setValue(nanovdb::Coord(int32_t(x), int32_t(y), int32_t(z)), values[i]);
  }
  const Vec3d c = voxel_zero_centre(tree.header);
  auto handle = builder.getHandle<nanovdb::AbsDiff, nanovdb::HostBuffer>(
      tree.header.resolution, nanovdb::Vec3d(c.x, c.y, c.z), "density");
  nanovdb::NanoGrid<float>* grid = handle.grid<float>();
  OC_CHECK(grid != nullptr && grid->blindDataCount() == 1u);
  auto* meta = const_cast<nanovdb::GridBlindMetaData*>(&grid->blindMetaData(0));
  meta->mElementCount = marker.size();
  meta->mFlags = 0;
  meta->mSemantic = nanovdb::GridBlindDataSemantic::Unknown;
  meta->mDataClass = nanovdb::GridBlindDataClass::Unknown;
  meta->mDataType = nanovdb::GridType::Unknown;
  std::memset(meta->mName, 0, sizeof(meta->mName));
  std::memcpy(meta->mName, kOctocloudFrameKey, std::strlen(kOctocloudFrameKey));
  std::memcpy(const_cast<char*>(meta->getBlindData<char>()), marker.data(), marker.size());
  nanovdb::updateChecksum(*grid, nanovdb::ChecksumMode::Full);  // the marker changed the buffer
  // writeGrid seeks over the header it writes last; a string stream can seek only over bytes it
  // holds, so it starts with as many placeholder bytes as the header takes.
  nanovdb::io::Segment segment(nanovdb::io::Codec::NONE);
  segment.add(handle);
  std::ostringstream os(std::ios::binary);
  os << std::string(size_t(segment.memUsage()), '\0');
  os.seekp(0);
  nanovdb::io::writeGrid(os, handle, nanovdb::io::Codec::NONE);
  write_bytes(path, os.str());
}

#if defined(OC_HAVE_OPENVDB)

void write_leaves_openvdb(const std::string& path, const Octree& tree,
                          const std::vector<float>& values) {
  OC_CHECK_EQ(values.size(), size_t(tree.header.leaf_count));
  openvdb::initialize();
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
  auto acc = grid->getAccessor();
  for (uint32_t i = 0; i < tree.header.leaf_count; ++i) {
    uint32_t x, y, z;
    morton_decode(tree.leaf_codes[i], x, y, z);
    acc.setValue(openvdb::Coord(int32_t(x), int32_t(y), int32_t(z)), values[i]);
  }
  openvdb::math::Transform::Ptr xf =
      openvdb::math::Transform::createLinearTransform(tree.header.resolution);
  const Vec3d c = voxel_zero_centre(tree.header);
  xf->postTranslate(openvdb::Vec3d(c.x, c.y, c.z));
  grid->setTransform(xf);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->insertMeta(kOctocloudFrameKey, openvdb::StringMetadata(kOctocloudFrameValue));
  std::ostringstream os(std::ios::binary);
  openvdb::io::Stream(os).write(openvdb::GridCPtrVec{grid});
  write_bytes(path, os.str());
}

#else

void write_leaves_openvdb(const std::string& path, const Octree&, const std::vector<float>&) {
  throw Error(path +
              ": this octocloud was built without OpenVDB (apt-get install "
              "libopenvdb-dev, then rebuild); .nvdb is written without it");
}

#endif

}  // namespace oc
