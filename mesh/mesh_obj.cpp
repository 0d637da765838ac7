// Wavefront OBJ reader, the project's own: only the geometry is used, "v" positions and "f"
// faces; normals, texture coordinates, groups, materials (mtllib is not followed), lines and
// points are ignored. The file is read in 1 MiB chunks (never more than ReadLimits::max_bytes),
// faces are fanned as they are parsed (constant memory per polygon), and every number is parsed
// here with its range checked: an index never wraps around (f 1 2 4294967299 is out of range,
// not vertex 3), a UTF-8 byte-order mark is skipped.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "base/check.h"
#include "mesh/mesh.h"
#include "mesh/mesh_readers.h"

namespace oc {
namespace {

constexpr size_t kChunk = size_t(1) << 20;
constexpr size_t kMaxLine = size_t(1) << 26;  // 64 MiB: a face of millions of indices still fits

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Error(path + ": " + what);
}

bool blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

class ObjParser {
 public:
  ObjParser(const std::string& path, const ReadLimits& limits, Mesh& mesh)
      : path_(path), limits_(limits), mesh_(mesh), fan_(mesh, limits) {}

  // One line without its '\n'; `offset` is the file offset of its first byte.
  void line(std::string_view s, uint64_t offset) {
    ++line_no_;
    if (line_no_ == 1) {
      if (s.size() >= 2 && ((uint8_t(s[0]) == 0xFF && uint8_t(s[1]) == 0xFE) ||
                            (uint8_t(s[0]) == 0xFE && uint8_t(s[1]) == 0xFF)))
        fail(path_, "is UTF-16 text (it starts with a UTF-16 byte-order mark): save it as UTF-8");
      while (s.size() >= 3 && std::memcmp(s.data(), "\xEF\xBB\xBF", 3) == 0) {
        s.remove_prefix(3);  // UTF-8 byte-order marks (an editor may have added two)
        offset += 3;
      }
    }
    // OBJ is a text format: a binary file would otherwise be read as lines of nothing.
    for (size_t i = 0; i < s.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(s[i]);
      if (c < 0x20 && c != '\t' && c != '\r' && c != '\v' && c != '\f' && c != 0x1a) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "not a text OBJ file (binary byte 0x%02x at offset %llu)", c,
                      static_cast<unsigned long long>(offset + i));
        fail(path_, buf);
      }
    }
    size_t i = 0;
    while (i < s.size() && blank(s[i])) ++i;
    size_t k = i;
    while (k < s.size() && !blank(s[k])) ++k;
    const std::string_view key = s.substr(i, k - i);
    // Every OBJ statement is ASCII: a line starting with another byte (a stray byte-order mark,
    // another encoding) would otherwise be skipped, losing a vertex and shifting every index.
    if (!key.empty() && uint8_t(key[0]) >= 0x80)
      fail(path_, "line " + std::to_string(line_no_) + ": not an OBJ statement: '" +
                      excerpt(key, 24) + "' (a stray byte-order mark or a non-UTF-8 encoding?)");
    if (key == "v") {
      vertex(s.substr(k));
    } else if (key == "f") {
      face(s.substr(k));
    }
    // Everything else (#, vn, vt, vp, o, g, s, usemtl, mtllib, l, p, ...) carries no geometry.
  }

  void finish() {
    if (faces_ == 0 && mesh_.positions.empty())
      fail(path_, "not an OBJ file: no faces and no vertices found (no 'v' or 'f' lines)");
    if (faces_ == 0) {
      fail(path_, "no faces (" + std::to_string(mesh_.positions.size()) +
                      " vertices but no 'f' lines with 3 or more vertices)");
    }
    if (max_index_ >= mesh_.positions.size()) {
      fail(path_, "face " + std::to_string(max_index_face_) + ": vertex index " +
                      std::to_string(max_index_ + 1) + " out of range (file has " +
                      std::to_string(mesh_.positions.size()) + " vertices)");
    }
  }

 private:
  // Next blank-separated token of s from *i (empty at the end of the line).
  static std::string_view token(std::string_view s, size_t* i) {
    while (*i < s.size() && blank(s[*i])) ++*i;
    const size_t b = *i;
    while (*i < s.size() && !blank(s[*i])) ++*i;
    return s.substr(b, *i - b);
  }

  void vertex(std::string_view rest) {
    const uint64_t number = mesh_.positions.size() + 1;  // 1-based, for messages
    if (number > std::numeric_limits<uint32_t>::max()) fail(path_, "too many vertices");
    detail::make_room(mesh_, true, limits_, path_);
    size_t i = 0;
    float xyz[3];
    for (int axis = 0; axis < 3; ++axis) {
      const std::string_view t = token(rest, &i);
      if (t.empty())
        fail(path_, "vertex " + std::to_string(number) + " has fewer than 3 coordinates");
      const char* first = t.data();
      const char* last = t.data() + t.size();
      if (*first == '+') ++first;
      double value = 0;
      const auto r = std::from_chars(first, last, value);
      if (r.ptr != last || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range)) {
        fail(path_,
             "vertex " + std::to_string(number) + ": bad coordinate '" + excerpt(t, 40) + "'");
      }
      if (r.ec == std::errc::result_out_of_range) {
        value = std::strtod(std::string(first, last).c_str(), nullptr);  // 0 or +-inf
      }
      if (!std::isfinite(value)) {
        fail(path_, "vertex " + std::to_string(number) + " has a non-finite coordinate '" +
                        excerpt(t, 40) + "'");
      }
      if (std::fabs(value) > std::numeric_limits<float>::max()) {
        fail(path_, "vertex " + std::to_string(number) + ": coordinate '" + excerpt(t, 40) +
                        "' is beyond the float range (would be non-finite)");
      }
      xyz[axis] = float(value);
    }
    mesh_.positions.emplace_back(xyz[0], xyz[1], xyz[2]);  // an optional w or colour is ignored
  }

  // "f i i/t i/t/n i//n ...": the vertex index is the part before the first '/'.
  void face(std::string_view rest) {
    const uint64_t face = faces_;  // 0-based, for messages
    fan_.begin();
    size_t i = 0;
    for (;;) {
      const std::string_view t = token(rest, &i);
      if (t.empty()) break;
      const std::string_view v = t.substr(0, t.find('/'));
      size_t p = 0;
      bool negative = false;
      if (p < v.size() && (v[p] == '-' || v[p] == '+')) negative = v[p++] == '-';
      if (p == v.size())
        fail(path_, "face " + std::to_string(face) + ": bad vertex index '" + excerpt(t, 40) + "'");
      // Digits accumulate with a cap far above any valid index, so nothing wraps around.
      constexpr uint64_t kCap = uint64_t(1) << 40;
      uint64_t n = 0;
      for (; p < v.size(); ++p) {
        if (v[p] < '0' || v[p] > '9')
          fail(path_,
               "face " + std::to_string(face) + ": bad vertex index '" + excerpt(t, 40) + "'");
        n = std::min(kCap, n * 10 + uint64_t(v[p] - '0'));
      }
      if (n == 0)
        fail(path_, "face " + std::to_string(face) + ": vertex index 0 (OBJ indices start at 1)");
      uint64_t index;  // 0-based
      if (negative) {  // relative: -1 is the last vertex so far
        if (n > mesh_.positions.size()) {
          fail(path_, "face " + std::to_string(face) + ": negative vertex index -" +
                          std::to_string(n) + " (relative index before the first vertex; " +
                          std::to_string(mesh_.positions.size()) + " so far)");
        }
        index = mesh_.positions.size() - n;
      } else {
        index = n - 1;
        if (index >= std::numeric_limits<uint32_t>::max()) {
          fail(path_, "face " + std::to_string(face) + ": vertex index '" + excerpt(v, 40) +
                          "' out of range (at most 4294967295 vertices)");
        }
        // May name a vertex defined later in the file; checked once all are read.
        if (index >= mesh_.positions.size() && (index > max_index_ || max_index_ == kNone)) {
          max_index_ = index;
          max_index_face_ = face;
        }
      }
      fan_.add(uint32_t(index));
    }
    if (fan_.count() >= 3) ++faces_;
  }

  static constexpr uint64_t kNone = 0;  // max_index_ starts below every out-of-range index

  const std::string& path_;
  const ReadLimits& limits_;
  Mesh& mesh_;
  detail::FanBuilder fan_;
  uint64_t line_no_ = 0, faces_ = 0;
  uint64_t max_index_ = kNone, max_index_face_ = 0;
};

}  // namespace

namespace detail {

Mesh load_obj(const OpenFile& file, const ReadLimits& limits) {
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{file.fd};
  const std::string& path = file.path;
  Mesh mesh;
  mesh.source = path;
  ObjParser parser(path, limits, mesh);
  // Chunks of 1 MiB, or the file's size when smaller (a growing file is still read to its end).
  std::vector<char> buf(
      size_t(std::min<uint64_t>(kChunk, std::max<uint64_t>(file.size + 1, 4096))));
  std::string carry;  // an unfinished line from the previous chunk
  uint64_t total = 0, carry_offset = 0;
  for (;;) {
    const ssize_t got = ::read(file.fd, buf.data(), buf.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      fail(path, std::string("read error: ") + std::strerror(errno));
    }
    if (got == 0) break;
    if (total + uint64_t(got) > limits.max_bytes) {
      fail(path, "file is larger than the memory budget of " + mib_text(double(limits.max_bytes)) +
                     " (--max-memory-mb)");
    }
    const uint64_t chunk_offset = total;
    total += uint64_t(got);
    size_t b = 0;
    const size_t n = size_t(got);
    while (b < n) {
      const void* nl = std::memchr(buf.data() + b, '\n', n - b);
      const size_t e = nl ? size_t(static_cast<const char*>(nl) - buf.data()) : n;
      if (!nl) {  // keep the start of the line for the next chunk
        if (carry.empty()) carry_offset = chunk_offset + b;
        if (carry.size() + (e - b) > kMaxLine) fail(path, "line longer than 64 MiB");
        carry.append(buf.data() + b, e - b);
        break;
      }
      if (!carry.empty()) {
        if (carry.size() + (e - b) > kMaxLine) fail(path, "line longer than 64 MiB");
        carry.append(buf.data() + b, e - b);
        parser.line(carry, carry_offset);
        carry.clear();
      } else {
        parser.line(std::string_view(buf.data() + b, e - b), chunk_offset + b);
      }
      b = e + 1;
    }
  }
  if (total == 0) fail(path, "empty file");
  if (!carry.empty()) parser.line(carry, carry_offset);
  parser.finish();
  return mesh;
}

}  // namespace detail
}  // namespace oc
