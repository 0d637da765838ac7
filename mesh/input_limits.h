// Bounded, non-blocking input: what a model file may cost to read, and opening only regular
// files (a FIFO, a device such as /dev/zero, a socket or a directory is refused at once, never
// read). Host only.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace oc {

// The double copy of a vertex's position the octree build makes (normalize_mesh), bytes: the
// budget counts it with the mesh (read_limits_for_budget, mesh_budget_bytes).
constexpr uint64_t kNormalisedCopyBytesPerVertex = 24;

// Limits on reading one model. A reader refuses, with one line naming what did not fit, as
// soon as either would be exceeded, before allocating for counts a header declares.
struct ReadLimits {
  uint64_t max_bytes = UINT64_MAX;       // bytes read, after decompression
  uint64_t max_mesh_bytes = UINT64_MAX;  // vertex positions + triangles held in memory
  // What a vertex costs the budget: its float position (12 bytes), plus the double copy the
  // octree build makes of it (normalize_mesh, 24 bytes) where the mesh is built into an octree.
  uint64_t bytes_per_vertex = 12;
  double budget_mb = 0;  // the --max-memory-mb these came from (messages), 0: none
};

// The default --max-memory-mb: half of the machine's memory (physical memory, or the cgroup's
// limit when lower), at least 256 MiB.
double default_max_memory_mb();
// Limits for a total memory budget (MiB): a mesh may take the whole budget (the octree is
// checked against what is left), and no file is read past the budget's size in bytes. A vertex
// is counted at 36 bytes (its position and the build's normalised copy), and the mesh's arrays
// grow only as far as the budget allows (their capacity counted, and the copy while one grows).
ReadLimits read_limits_for_budget(double max_memory_mb);
ReadLimits default_read_limits();  // read_limits_for_budget(default_max_memory_mb())

// The most a gzip-compressed model may inflate, decompressed bytes per compressed byte. Deflate
// allows 1032:1; real meshes inflate 2-10:1, so anything beyond this is a gzip bomb.
constexpr uint64_t kMaxGzipRatio = 100;

// Opens path read-only without ever blocking: a FIFO, device, socket or directory is refused
// with oc::Error ("... is a FIFO, not a regular file"), as is a missing or unreadable file.
// Returns the file descriptor (the caller closes it) and the file's size.
int open_regular_file(const std::string& path, uint64_t* size);

// A whole small text file (a scene file, a part description) through open_regular_file: its
// size is checked before anything is read, and no more than max_bytes are ever read (a file
// that grows while read is refused too). `what` names the kind of file in messages ("scene
// file"). Throws oc::Error.
std::string read_small_file(const std::string& path, uint64_t max_bytes, const std::string& what);

// "12.0 MiB" (for messages).
std::string mib_text(double bytes);

// Path for a message: control characters (a newline in a file name) shown as '?', so an error
// stays one line.
std::string printable_path(const std::string& path);

// A printable excerpt of untrusted file text for an error message: at most `max` characters,
// anything outside printable ASCII shown as '?', "..." when cut (keeps the message one line).
std::string excerpt(std::string_view text, size_t max);

}  // namespace oc
