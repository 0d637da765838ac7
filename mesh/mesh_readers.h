// The file readers behind load_mesh (mesh/mesh_load.cpp), one per format. Host only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "mesh/input_limits.h"
#include "mesh/mesh.h"

namespace oc::detail {

// 2^30 triangles is already 12 GiB of index data, far beyond anything octocloud voxelises.
constexpr uint64_t kMaxTriangles = uint64_t(1) << 30;

// An open regular file (open_regular_file): the readers own and close fd.
struct OpenFile {
  std::string path;  // for messages (printable)
  int fd = -1;
  uint64_t size = 0;
};

Mesh load_obj(const OpenFile& file, const ReadLimits& limits);  // mesh/mesh_obj.cpp
Mesh load_ply(const OpenFile& file, const ReadLimits& limits);  // mesh/mesh_ply.cpp, plain or gzip
// Fans a polygon of `count` vertex indices into triangles, dropping those that repeat a vertex.
void append_polygon(Mesh& mesh, const uint32_t* indices, size_t count);  // mesh_load.cpp

// The same fan, one index at a time, in constant memory (a polygon of 10^9 indices holds three),
// with the mesh's memory checked against limits.max_mesh_bytes as triangles are added.
class FanBuilder {
 public:
  FanBuilder(Mesh& mesh, const ReadLimits& limits) : mesh_(mesh), limits_(limits) {}
  void begin() { n_ = 0; }
  void add(uint32_t index);
  uint64_t count() const { return n_; }  // indices since begin()

 private:
  Mesh& mesh_;
  const ReadLimits& limits_;
  uint32_t first_ = 0, prev_ = 0;
  uint64_t n_ = 0;
};

// Room for one more vertex (or triangle) in the mesh's arrays, grown only as far as the budget
// allows: the capacities of both arrays at their cost (limits.bytes_per_vertex a vertex, 12
// bytes a triangle) plus the old array while it is copied must stay within max_mesh_bytes. Throws
// the budget's message when not even one more fits.
void make_room_slow(Mesh& mesh, bool vertex, const ReadLimits& limits, const std::string& path);
inline void make_room(Mesh& mesh, bool vertex, const ReadLimits& limits, const std::string& path) {
  if (vertex ? mesh.positions.size() < mesh.positions.capacity()
             : mesh.triangles.size() < mesh.triangles.capacity())
    return;
  make_room_slow(mesh, vertex, limits, path);
}

// Throws "... the mesh needs more than N MiB, over the memory budget" when a mesh of `vertices`
// positions and `triangles` triangles would exceed limits.max_mesh_bytes.
void check_mesh_budget(const std::string& path, uint64_t vertices, uint64_t triangles,
                       const ReadLimits& limits, const char* what, bool growing = false);

}  // namespace oc::detail
