// Mesh loading entry point: picks the reader from the file extension, opens only regular files,
// then validates the result. The readers themselves live in mesh_obj.cpp and mesh_ply.cpp.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>

#include "base/check.h"
#include "base/file_extension.h"
#include "mesh/input_limits.h"
#include "mesh/mesh.h"
#include "mesh/mesh_readers.h"

namespace oc {

namespace {

// "Sane size" limits. Vertex indices are uint32_t, so a mesh cannot address more vertices than
// that; 2^30 triangles is already 12 GiB of index data, far beyond anything octocloud voxelises.
constexpr uint64_t kMaxVertices = std::numeric_limits<uint32_t>::max();
constexpr uint64_t kMaxTriangles = detail::kMaxTriangles;

std::string name_of(const Mesh& mesh) {
  return mesh.source.empty() ? "<mesh>" : mesh.source;
}

}  // namespace

namespace detail {

// Fan-triangulates one polygon (v0 v1 v2 ...) into (v0 v_i v_i+1) and appends the triangles.
// Both readers drop degenerate triangles, i.e. those that repeat a vertex index (zero area by
// construction, and useless to the voxeliser); triangles with three distinct but collinear or
// coincident vertices are kept. Polygons with fewer than 3 vertices add nothing.
void append_polygon(Mesh& mesh, const uint32_t* indices, size_t count) {
  if (count < 3) return;
  const uint32_t a = indices[0];
  for (size_t i = 1; i + 1 < count; ++i) {
    const uint32_t b = indices[i], c = indices[i + 1];
    if (a == b || b == c || a == c) continue;
    if (mesh.triangles.size() >= kMaxTriangles) {
      std::ostringstream s;
      s << name_of(mesh) << ": too many triangles (more than " << kMaxTriangles << ")";
      throw Error(s.str());
    }
    mesh.triangles.push_back({a, b, c});
  }
}

void make_room_slow(Mesh& mesh, bool vertex, const ReadLimits& limits, const std::string& path) {
  const double budget = double(limits.max_mesh_bytes);
  const double per_v = double(limits.bytes_per_vertex), per_t = 12.0;
  const double cap_v = double(mesh.positions.capacity()), cap_t = double(mesh.triangles.capacity());
  // The array that grows: its old block (being copied) and the new one, with the other array.
  const double old_cap = vertex ? cap_v : cap_t, per = vertex ? per_v : per_t;
  const double old_bytes = old_cap * (vertex ? double(sizeof(Vec3)) : per_t);
  const double others = vertex ? cap_t * per_t : cap_v * per_v;
  const double fit = std::floor((budget - others - old_bytes) / per);
  const double want = std::max(1024.0, old_cap * 1.5);
  const double size = double(vertex ? mesh.positions.size() : mesh.triangles.size());
  const double grow = std::min(want, fit);
  if (!(grow > size))
    check_mesh_budget(path, uint64_t(vertex ? size + 1 : double(mesh.positions.size())),
                      uint64_t(vertex ? double(mesh.triangles.size()) : size + 1), limits,
                      "the mesh", true);
  if (vertex)
    mesh.positions.reserve(size_t(grow));
  else
    mesh.triangles.reserve(size_t(grow));
}

void check_mesh_budget(const std::string& path, uint64_t vertices, uint64_t triangles,
                       const ReadLimits& limits, const char* what, bool growing) {
  const double bytes =
      double(vertices) * double(limits.bytes_per_vertex) + double(triangles) * 12.0;
  if (growing && bytes <= double(limits.max_mesh_bytes)) {
    // It fits as counted, but not with the arrays' growth: say what would.
    std::ostringstream s;
    s << path << ": " << what << " (" << vertices << " vertices, " << triangles
      << " triangles so far) does not fit the memory budget of "
      << mib_text(double(limits.max_mesh_bytes)) << " with room to grow";
    if (limits.budget_mb > 0) s << " (--max-memory-mb " << limits.budget_mb << ")";
    s << ": what was read takes " << mib_text(bytes) << " and more follows";
    throw Error(s.str());
  }
  if (bytes <= double(limits.max_mesh_bytes)) return;
  std::ostringstream s;
  s << path << ": " << what << " needs "
    << (bytes >= double(limits.max_mesh_bytes) * 1.5 ? "" : "more than ") << mib_text(bytes) << " ("
    << vertices << " vertices, " << triangles << " triangles), over the memory budget of "
    << mib_text(double(limits.max_mesh_bytes));
  if (limits.budget_mb > 0)
    s << " (--max-memory-mb " << limits.budget_mb << "; the mesh alone needs --max-memory-mb "
      << uint64_t(std::ceil(bytes / 1048576.0)) << ", the octree more)";
  throw Error(s.str());
}

void FanBuilder::add(uint32_t index) {
  if (n_ == 0) {
    first_ = index;
  } else if (n_ >= 2 && first_ != prev_ && prev_ != index && first_ != index) {
    const uint64_t t = mesh_.triangles.size();
    if (t >= kMaxTriangles) {
      std::ostringstream s;
      s << name_of(mesh_) << ": too many triangles (more than " << kMaxTriangles << ")";
      throw Error(s.str());
    }
    make_room(mesh_, false, limits_, name_of(mesh_));
    mesh_.triangles.push_back({first_, prev_, index});
  }
  prev_ = index;
  ++n_;
}

}  // namespace detail

// Accepts degenerate triangles (repeated indices): meshes built by other means may contain them,
// and they are harmless. The file loaders drop them (see append_polygon).
void validate_mesh(const Mesh& mesh) {
  const std::string name = name_of(mesh);
  if (mesh.grid) {
    if (mesh.grid->voxels.empty())
      throw Error(name + ": grid '" + excerpt(mesh.grid->name, 64) + "' has no active voxels");
    OC_CHECK_EQ(mesh.grid->voxels.size(), mesh.grid->values.size());
    return;
  }
  if (mesh.positions.size() > kMaxVertices) {
    std::ostringstream s;
    s << name << ": too many vertices (" << mesh.positions.size() << ", at most " << kMaxVertices
      << ")";
    throw Error(s.str());
  }
  if (mesh.triangles.size() > kMaxTriangles) {
    std::ostringstream s;
    s << name << ": too many triangles (" << mesh.triangles.size() << ", at most " << kMaxTriangles
      << ")";
    throw Error(s.str());
  }
  if (mesh.triangles.empty()) {
    throw Error(name + ": mesh has no triangles (" + std::to_string(mesh.positions.size()) +
                " vertices, no faces with three distinct vertices)");
  }
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      std::ostringstream s;
      s << name << ": vertex " << i << " has a non-finite coordinate (" << p.x << ", " << p.y
        << ", " << p.z << ")";
      throw Error(s.str());
    }
  }
  const uint64_t n = mesh.positions.size();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (uint32_t v : mesh.triangles[t]) {
      if (v >= n) {
        std::ostringstream s;
        s << name << ": triangle " << t << " references vertex " << v
          << ", which is out of range (mesh has " << n << " vertices)";
        throw Error(s.str());
      }
    }
  }
}

bool is_volume_path(const std::string& path) {
  return has_extension(path, ".vdb") || has_extension(path, ".nvdb");
}

Mesh load_mesh(const std::string& path, const ReadLimits& limits, const GridSelection& select) {
  if (is_volume_path(path)) {
    Mesh mesh;
    mesh.source = printable_path(path);
    mesh.grid = std::make_shared<const DensityGrid>(has_extension(path, ".vdb")
                                                        ? load_openvdb(path, limits, select)
                                                        : load_nanovdb(path, limits, select));
    validate_mesh(mesh);
    return mesh;
  }
  const bool is_obj = has_extension(path, ".obj");
  const bool is_ply = has_extension(path, ".ply") || has_extension(path, ".ply.gz");
  const std::string name = printable_path(path);
  if (!is_obj && !is_ply) {
    throw Error(
        name +
        ": unsupported model format (supported: .obj, .ply, .ply.gz meshes; .vdb, .nvdb volumes)");
  }
  // Never blocks: a FIFO, a device (/dev/zero named x.obj) or a directory is refused here.
  detail::OpenFile file;
  file.path = name;
  file.fd = open_regular_file(path, &file.size);
  Mesh mesh = is_obj ? detail::load_obj(file, limits) : detail::load_ply(file, limits);
  mesh.source = name;
  validate_mesh(mesh);
  return mesh;
}

}  // namespace oc
