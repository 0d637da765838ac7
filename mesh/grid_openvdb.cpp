// OpenVDB (.vdb) float grids as volume models (mesh/density_grid.h), read with Debian's
// libopenvdb-dev. Built without it, load_openvdb says so.
#include <cstring>
#include <sstream>

#include "base/check.h"
#include "mesh/density_grid.h"

#if defined(OC_HAVE_OPENVDB)
#include <openvdb/openvdb.h>
#endif

namespace oc {

#if defined(OC_HAVE_OPENVDB)

namespace {

// The voxels of a grid's active values: voxels one by one, active tiles expanded to their voxels
// (their count was checked against the budget first).
void append_active(const openvdb::FloatGrid& grid, const std::string& path, DensityGrid& out) {
  for (auto it = grid.cbeginValueOn(); it; ++it) {
    const float v = *it;
    if (it.isVoxelValue()) {
      const openvdb::Coord c = it.getCoord();
      detail::check_density_value(path, out.name, v, c.x(), c.y(), c.z());
      out.voxels.push_back({c.x(), c.y(), c.z()});
      out.values.push_back(v);
      continue;
    }
    openvdb::CoordBBox box;
    it.getBoundingBox(box);
    detail::check_density_value(path, out.name, v, box.min().x(), box.min().y(), box.min().z());
    for (int32_t x = box.min().x(); x <= box.max().x(); ++x)
      for (int32_t y = box.min().y(); y <= box.max().y(); ++y)
        for (int32_t z = box.min().z(); z <= box.max().z(); ++z) {
          out.voxels.push_back({x, y, z});
          out.values.push_back(v);
        }
  }
}

// The parts of an OpenVDB file OpenVDB's reader sizes allocations by, checked against the bytes
// there before it runs: a truncated or corrupt length would otherwise make it allocate gigabytes
// (a string's length read past the end). Checked: the header, the file's metadata, the grid
// descriptors (their offsets within the file), and each grid's compression flags, metadata and
// transform type (the first grid's only, where the file has no offsets: an io::Stream layout).
class VdbScan {
 public:
  VdbScan(const std::string& path, const std::string& b) : path_(path), b_(b) {}
  void run() {
    need(8 + 4);
    if (u32(0) != uint32_t(openvdb::OPENVDB_MAGIC)) fail("not a VDB file (no magic number)");
    at_ = 8;
    const uint32_t version = take32();
    if (version < 220 || version > 300) fail("file format version " + std::to_string(version));
    take32();  // library major
    take32();  // library minor
    need(1);
    const bool offsets = b_[at_++] != 0;
    need(36);
    at_ += 36;  // uuid
    meta_map();
    const uint32_t grids = take32();
    if (grids > (b_.size() - at_) / 36) fail("a grid count of " + std::to_string(grids));
    // Each descriptor is followed by its grid; with offsets, the next descriptor is at the grid's
    // end. Without (a stream), the tree cannot be skipped unread: the first grid only.
    for (uint32_t g = 0; g < grids; ++g) {
      string_();  // unique name
      string_();  // grid type
      string_();  // instance parent
      const uint64_t grid_pos = take64(), block_pos = take64(), end_pos = take64();
      if (offsets) {
        if (grid_pos > b_.size() || block_pos > b_.size() || end_pos > b_.size() ||
            grid_pos > end_pos || grid_pos < at_)
          fail("a grid's offsets lie outside the file");
        at_ = size_t(grid_pos);
      }
      take32();  // compression flags
      meta_map();
      string_(64);  // the transform's map type
      if (!offsets) break;
      at_ = size_t(end_pos);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path_ + ": truncated or corrupt OpenVDB file (" + what + ")");
  }
  void need(size_t n) const {
    if (b_.size() - at_ < n) fail("it ends at byte " + std::to_string(b_.size()));
  }
  uint32_t u32(size_t at) const {
    uint32_t v;
    std::memcpy(&v, b_.data() + at, 4);
    return v;
  }
  uint32_t take32() {
    need(4);
    const uint32_t v = u32(at_);
    at_ += 4;
    return v;
  }
  uint64_t take64() {
    need(8);
    uint64_t v;
    std::memcpy(&v, b_.data() + at_, 8);
    at_ += 8;
    return v;
  }
  void string_(uint32_t max = UINT32_MAX) {
    const uint32_t n = take32();
    if (n > max) fail("a name of " + std::to_string(n) + " bytes");
    need(n);
    at_ += n;
  }
  void meta_map() {
    const uint32_t count = take32();
    if (count > (b_.size() - at_) / 12) fail("a metadata count of " + std::to_string(count));
    for (uint32_t i = 0; i < count; ++i) {
      string_();
      string_();
      const uint32_t n = take32();
      need(n);
      at_ += n;
    }
  }
  const std::string& path_;
  const std::string& b_;
  size_t at_ = 0;
};

}  // namespace

DensityGrid load_openvdb(const std::string& path, const ReadLimits& limits,
                         const GridSelection& select) {
  const std::string name = printable_path(path);
  // Through open_regular_file (a FIFO, device or directory is refused at once), the size checked
  // against the budget before anything is read; then the lengths OpenVDB allocates by.
  {
    const std::string bytes = read_small_file(path, limits.max_bytes, "OpenVDB file");
    if (bytes.empty()) throw Error(name + ": empty file, not an OpenVDB file");
    VdbScan(name, bytes).run();
  }
  openvdb::initialize();
  DensityGrid out;
  try {
    openvdb::io::File file(path);
    file.open(false);  // no delayed loading: the file is read now, and closed below
    std::vector<std::string> floats;
    std::vector<std::pair<std::string, std::string>> all;
    openvdb::GridPtrVecPtr metas = file.readAllGridMetadata();
    for (const auto& g : *metas) {
      all.emplace_back(g->getName(), g->valueType());
      if (g->isType<openvdb::FloatGrid>()) floats.push_back(g->getName());
    }
    out.name = floats[detail::choose_grid(name, floats, all, select)];
    // The writer's voxel count, before the tree is read (OpenVDB stores it as file metadata).
    openvdb::GridBase::Ptr meta = file.readGridMetadata(out.name);
    if (auto count = meta->getMetadata<openvdb::Int64Metadata>("file_voxel_count"))
      detail::check_grid_budget(name, out.name, uint64_t(std::max<int64_t>(0, count->value())),
                                limits);
    openvdb::FloatGrid::Ptr grid =
        openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(out.name));
    file.close();
    if (!grid) throw Error(name + ": grid '" + out.name + "' could not be read as a float grid");
    if (auto frame = meta->getMetadata<openvdb::StringMetadata>(kOctocloudFrameKey))
      out.octocloud_frame = frame->value() == kOctocloudFrameValue;
    const openvdb::math::Transform& xf = grid->transform();
    if (!xf.isLinear())
      throw Error(name + ": the grid's transform is not linear (a frustum map): not supported");
    const openvdb::math::Mat4d m = xf.baseMap()->getAffineMap()->getMat4();
    double lin[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) lin[i][j] = m(i, j);
    out.voxel_size = detail::uniform_voxel_size(name, lin);
    const openvdb::Vec3d t = m.getTranslation();
    out.corner = Vec3d(t.x() - 0.5 * out.voxel_size, t.y() - 0.5 * out.voxel_size,
                       t.z() - 0.5 * out.voxel_size);
    const uint64_t active = grid->activeVoxelCount();
    detail::check_grid_budget(name, out.name, active, limits);
    out.voxels.reserve(active);
    out.values.reserve(active);
    append_active(*grid, name, out);
  } catch (const openvdb::Exception& e) {
    throw Error(name + ": not a readable OpenVDB file (" + excerpt(e.what(), 160) + ")");
  } catch (const std::bad_alloc&) {
    throw Error(name + ": out of memory while reading the OpenVDB file (corrupt counts?)");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(name + ": not a readable OpenVDB file (" + excerpt(e.what(), 160) + ")");
  }
  return out;
}

#else

DensityGrid load_openvdb(const std::string& path, const ReadLimits&, const GridSelection&) {
  throw Error(printable_path(path) +
              ": this octocloud was built without OpenVDB (apt-get install libopenvdb-dev, "
              "then rebuild); .nvdb files load without it");
}

#endif

}  // namespace oc
