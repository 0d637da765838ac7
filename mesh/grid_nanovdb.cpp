// NanoVDB (.nvdb) float grids as volume models (mesh/density_grid.h), with Debian's
// libnanovdb-dev (header only). The file's container (segment headers, grid metadata, the grid
// buffers, plain or zlib-compressed) is parsed here with every size checked against the file and
// the budget before anything is allocated; NanoVDB's own reader trusts them. The grid buffer is
// then checked by NanoVDB's validator (checksum included) and walked node by node with every
// pointer checked to lie inside it.
#include <zlib.h>

#include <cstring>
#include <iostream>  // nanovdb/util/GridValidator.h uses std::cerr without including it
#include <sstream>

#include "base/check.h"
#include "mesh/density_grid.h"

#define NANOVDB_USE_ZIP 1
#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridHandle.h>
#include <nanovdb/util/GridValidator.h>
#include <nanovdb/util/HostBuffer.h>
#include <nanovdb/util/IO.h>

namespace oc {

namespace {

constexpr size_t kHeaderBytes = 16, kMetaBytes = 176;
constexpr uint32_t kMaxNameBytes = 1u << 16;

struct GridEntry {
  nanovdb::io::MetaData meta;
  std::string name;
  size_t data_at = 0;      // offset of its data in the file
  uint64_t data_size = 0;  // bytes on disk (with the codec's size word)
  nanovdb::io::Codec codec = nanovdb::io::Codec::NONE;
};

const char* type_name(nanovdb::GridType t) {
  switch (t) {
    case nanovdb::GridType::Float:
      return "float";
    case nanovdb::GridType::Double:
      return "double";
    case nanovdb::GridType::Int16:
      return "int16";
    case nanovdb::GridType::Int32:
      return "int32";
    case nanovdb::GridType::Int64:
      return "int64";
    case nanovdb::GridType::Vec3f:
      return "vec3f";
    case nanovdb::GridType::Vec3d:
      return "vec3d";
    case nanovdb::GridType::Mask:
      return "mask";
    case nanovdb::GridType::Boolean:
      return "bool";
    case nanovdb::GridType::Fp4:
    case nanovdb::GridType::Fp8:
    case nanovdb::GridType::Fp16:
    case nanovdb::GridType::FpN:
      return "quantised float";
    default:
      return "non-float";
  }
}

// The segments of the file: every grid's metadata, name and where its data lies.
std::vector<GridEntry> parse_container(const std::string& path, const std::string& bytes) {
  std::vector<GridEntry> grids;
  size_t at = 0;
  const size_t n = bytes.size();
  if (n == 0) throw Error(path + ": empty file, not a NanoVDB file");
  while (at < n) {
    if (n - at < kHeaderBytes)
      throw Error(path + ": truncated NanoVDB file (a segment header is cut short)");
    nanovdb::io::Header h;
    std::memcpy(&h, bytes.data() + at, kHeaderBytes);
    if (h.magic != NANOVDB_MAGIC_NUMBER)
      throw Error(path + (at == 0 ? ": not a NanoVDB file (no NanoVDB magic number)"
                                  : ": corrupt NanoVDB file (bad segment magic number)"));
    if (h.version.getMajor() != NANOVDB_MAJOR_VERSION_NUMBER)
      throw Error(path + ": NanoVDB file version " + h.version.c_str() + ", this build reads " +
                  std::to_string(NANOVDB_MAJOR_VERSION_NUMBER) + ".x");
    if (h.gridCount == 0) throw Error(path + ": corrupt NanoVDB file (a segment of no grids)");
    at += kHeaderBytes;
    const size_t first = grids.size();
    for (uint32_t g = 0; g < h.gridCount; ++g) {
      if (n - at < kMetaBytes) throw Error(path + ": truncated NanoVDB file (grid metadata)");
      GridEntry e;
      std::memcpy(&e.meta, bytes.data() + at, kMetaBytes);
      at += kMetaBytes;
      const uint32_t ns = e.meta.nameSize;
      if (ns == 0 || ns > kMaxNameBytes || n - at < ns || bytes[at + ns - 1] != '\0')
        throw Error(path + ": corrupt NanoVDB file (a grid name of " + std::to_string(ns) +
                    " bytes)");
      e.name.assign(bytes.data() + at);  // ends at the checked terminator or before
      at += ns;
      e.codec = h.codec;
      grids.push_back(std::move(e));
    }
    for (size_t g = first; g < grids.size(); ++g) {
      GridEntry& e = grids[g];
      e.data_at = at;
      if (e.codec == nanovdb::io::Codec::NONE) {
        e.data_size = e.meta.gridSize;
      } else if (e.codec == nanovdb::io::Codec::ZIP) {
        if (n - at < 8) throw Error(path + ": truncated NanoVDB file (compressed grid size)");
        uint64_t c = 0;
        std::memcpy(&c, bytes.data() + at, 8);
        if (c > n) throw Error(path + ": truncated NanoVDB file (a compressed grid is cut short)");
        e.data_size = 8 + c;
      } else {
        throw Error(path + ": grid '" + excerpt(e.name, 64) + "' is " +
                    nanovdb::io::toStr(e.codec) +
                    "-compressed; this build reads uncompressed and ZIP NanoVDB files");
      }
      if (e.data_size > n - at)
        throw Error(path + ": truncated NanoVDB file (grid '" + excerpt(e.name, 64) + "' needs " +
                    std::to_string(e.data_size) + " bytes, " + std::to_string(n - at) + " left)");
      at += size_t(e.data_size);
    }
  }
  return grids;
}

template <class NodeT>
const NodeT* checked(const std::string& path, const NodeT* p, const uint8_t* lo,
                     const uint8_t* hi) {
  const uint8_t* b = reinterpret_cast<const uint8_t*>(p);
  if (b < lo || b > hi || size_t(hi - b) < sizeof(NodeT) ||
      (reinterpret_cast<uintptr_t>(b) & 31u) != 0)
    throw Error(path + ": corrupt NanoVDB grid (a node outside the grid's buffer)");
  return p;
}

// Appends the voxels of an active tile of `dim` voxels a side at origin o.
void append_tile(const std::string& path, DensityGrid& out, const nanovdb::Coord& o, uint32_t dim,
                 float v, uint64_t max_voxels) {
  detail::check_density_value(path, out.name, v, o[0], o[1], o[2]);
  if (out.voxels.size() + uint64_t(dim) * dim * dim > max_voxels)
    throw Error(path + ": corrupt NanoVDB grid (more active voxels than it declares)");
  for (uint32_t x = 0; x < dim; ++x)
    for (uint32_t y = 0; y < dim; ++y)
      for (uint32_t z = 0; z < dim; ++z) {
        out.voxels.push_back({o[0] + int32_t(x), o[1] + int32_t(y), o[2] + int32_t(z)});
        out.values.push_back(v);
      }
}

// Whether the grid carries octocloud's frame marker (mesh/density_grid.h) as blind data. Offsets
// are checked as integers against the buffer before any record is read.
bool has_frame_marker(const std::string& path, const nanovdb::NanoGrid<float>& grid,
                      const uint8_t* hi) {
  using Meta = nanovdb::GridBlindMetaData;
  const auto* data = grid.data();
  const uint32_t count = data->mBlindMetadataCount;
  if (count == 0) return false;
  const uint8_t* g = reinterpret_cast<const uint8_t*>(&grid);
  const int64_t size = int64_t(hi - g), rec = int64_t(sizeof(Meta));
  const int64_t off = data->mBlindMetadataOffset;
  if (off < 0 || off > size || (off % 32) != 0 || int64_t(count) > (size - off) / rec)
    throw Error(path + ": corrupt NanoVDB grid (blind data records outside the grid's buffer)");
  const size_t key_bytes = std::strlen(kOctocloudFrameKey);
  const size_t value_bytes = std::strlen(kOctocloudFrameValue);
  for (uint32_t i = 0; i < count; ++i) {
    const int64_t at = off + int64_t(i) * rec;
    const Meta* m = reinterpret_cast<const Meta*>(g + at);
    if (!std::memchr(m->mName, 0, sizeof(m->mName)))
      throw Error(path + ": corrupt NanoVDB grid (a blind data name without its terminator)");
    if (std::strlen(m->mName) != key_bytes || std::memcmp(m->mName, kOctocloudFrameKey, key_bytes))
      continue;
    const int64_t from = at + m->mByteOffset;
    if (m->mByteOffset < -at || from > size || m->mElementCount != value_bytes ||
        int64_t(value_bytes) > size - from)
      throw Error(path + ": corrupt NanoVDB grid (octocloud's frame marker outside the buffer)");
    return std::memcmp(g + from, kOctocloudFrameValue, value_bytes) == 0;
  }
  return false;
}

}  // namespace

DensityGrid load_nanovdb(const std::string& path, const ReadLimits& limits,
                         const GridSelection& select) {
  const std::string name = printable_path(path);
  // Through open_regular_file, size checked before reading, never more than the budget.
  const std::string bytes = read_small_file(path, limits.max_bytes, "NanoVDB file");
  const std::vector<GridEntry> grids = parse_container(name, bytes);
  std::vector<std::string> floats;
  std::vector<size_t> float_index;
  std::vector<std::pair<std::string, std::string>> all;
  for (size_t i = 0; i < grids.size(); ++i) {
    all.emplace_back(grids[i].name, type_name(grids[i].meta.gridType));
    if (grids[i].meta.gridType == nanovdb::GridType::Float) {
      floats.push_back(grids[i].name);
      float_index.push_back(i);
    }
  }
  const size_t pick = detail::choose_grid(name, floats, all, select);
  const GridEntry& e = grids[float_index[pick]];
  DensityGrid out;
  out.name = e.name;
  // The grid's buffer and its voxels, both before either is allocated.
  detail::check_grid_budget(name, out.name, e.meta.voxelCount, limits);
  if (e.meta.gridSize > limits.max_mesh_bytes || e.meta.gridSize < 1024)
    throw Error(name + ": grid '" + excerpt(out.name, 64) + "' declares a buffer of " +
                std::to_string(e.meta.gridSize) +
                " bytes: " + (e.meta.gridSize < 1024 ? "corrupt" : "over the memory budget"));
  nanovdb::HostBuffer buffer = nanovdb::HostBuffer::create(e.meta.gridSize);
  const char* src = bytes.data() + e.data_at;
  if (e.codec == nanovdb::io::Codec::NONE) {
    std::memcpy(buffer.data(), src, size_t(e.meta.gridSize));
  } else {
    uLongf got = uLongf(e.meta.gridSize);
    const int status = uncompress(reinterpret_cast<Bytef*>(buffer.data()), &got,
                                  reinterpret_cast<const Bytef*>(src + 8), uLong(e.data_size - 8));
    if (status != Z_OK || got != e.meta.gridSize)
      throw Error(name + ": corrupt NanoVDB file (grid '" + excerpt(out.name, 64) +
                  "' does not decompress to its declared size)");
  }
  nanovdb::GridHandle<nanovdb::HostBuffer> handle(std::move(buffer));
  const nanovdb::NanoGrid<float>* grid = handle.grid<float>();
  if (!grid || grid->gridSize() != e.meta.gridSize)
    throw Error(name + ": corrupt NanoVDB grid '" + excerpt(out.name, 64) + "' (bad grid header)");
  const uint8_t* lo = handle.data();
  const uint8_t* hi = lo + handle.size();
  const auto& root = grid->tree().root();
  checked(name, &root, lo, hi);
  if (size_t(hi - reinterpret_cast<const uint8_t*>(&root)) < root.memUsage())
    throw Error(name + ": corrupt NanoVDB grid (the root's table runs past the buffer)");
  if (!nanovdb::isValid(*grid, true, false))
    throw Error(name + ": corrupt NanoVDB grid '" + excerpt(out.name, 64) +
                "' (NanoVDB's validator: bad checksum or node pointers)");
  out.octocloud_frame = has_frame_marker(name, *grid, hi);
  const nanovdb::Map& map = grid->map();
  double lin[3][3];
  // NanoVDB's map is column vectors (world = M index + t); transpose for the shared check.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) lin[i][j] = map.mMatD[j * 3 + i];
  out.voxel_size = detail::uniform_voxel_size(name, lin);
  out.corner = Vec3d(map.mVecD[0] - 0.5 * out.voxel_size, map.mVecD[1] - 0.5 * out.voxel_size,
                     map.mVecD[2] - 0.5 * out.voxel_size);
  const uint64_t declared = grid->activeVoxelCount();
  detail::check_grid_budget(name, out.name, declared, limits);
  out.voxels.reserve(declared);
  out.values.reserve(declared);
  using Node2 = nanovdb::NanoUpper<float>;
  using Node1 = nanovdb::NanoLower<float>;
  for (auto it2 = root.beginChild(); it2; ++it2) {
    const Node2& n2 = *checked(name, &*it2, lo, hi);
    for (uint32_t a = 0; a < Node2::SIZE; ++a) {
      if (!n2.childMask().isOn(a)) {
        if (n2.valueMask().isOn(a))
          append_tile(name, out, n2.offsetToGlobalCoord(a), Node1::DIM, n2.data()->getValue(a),
                      declared);
        continue;
      }
      const Node1& n1 = *checked(name, n2.data()->getChild(a), lo, hi);
      for (uint32_t b = 0; b < Node1::SIZE; ++b) {
        if (!n1.childMask().isOn(b)) {
          if (n1.valueMask().isOn(b))
            append_tile(name, out, n1.offsetToGlobalCoord(b), 8, n1.data()->getValue(b), declared);
          continue;
        }
        const auto& leaf = *checked(name, n1.data()->getChild(b), lo, hi);
        for (uint32_t c = 0; c < 512; ++c) {
          if (!leaf.valueMask().isOn(c)) continue;
          const nanovdb::Coord ijk = leaf.offsetToGlobalCoord(c);
          const float v = leaf.getValue(c);
          detail::check_density_value(name, out.name, v, ijk[0], ijk[1], ijk[2]);
          if (out.voxels.size() >= declared)
            throw Error(name + ": corrupt NanoVDB grid (more active voxels than it declares)");
          out.voxels.push_back({ijk[0], ijk[1], ijk[2]});
          out.values.push_back(v);
        }
      }
    }
  }
  for (auto it = root.beginValueOn(); it; ++it)
    throw Error(name + ": grid '" + excerpt(out.name, 64) +
                "' has active root tiles (4096^3 voxels each): too large to voxelise");
  return out;
}

}  // namespace oc
