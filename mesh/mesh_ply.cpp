// PLY reader: header parser plus ascii, binary_little_endian and binary_big_endian bodies. All
// input goes through zlib's gzread, which inflates .ply.gz and passes plain files through.
//
// What is read: the "vertex" element's x, y, z (any scalar type) and the "face" element's list
// property "vertex_indices" (or "vertex_index") with any integer count and index types. Every
// other property and element is skipped. Polygons are fan-triangulated (append_polygon, which
// drops triangles that repeat a vertex); lists with fewer than 3 indices are skipped.
//
// Untrusted counts: element counts are checked against the most data the file could hold and the
// mesh they imply against the memory budget before anything is read, allocations are capped
// (vectors grow as data actually arrives, a polygon is fanned in constant memory), decompression
// stops at kMaxGzipRatio times the compressed size (a gzip bomb) or the read budget, and running
// out of data is reported as truncation naming the element and its index.

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "base/check.h"
#include "mesh/mesh.h"
#include "mesh/mesh_readers.h"

namespace oc {
namespace {

constexpr size_t kBufferSize = size_t(1) << 20;     // read buffer (bytes), at most
constexpr size_t kInitialBuffer = size_t(1) << 14;  // ... and at first
constexpr size_t kMaxHeaderLine = size_t(1) << 16;  // longest header line accepted
constexpr size_t kMaxHeaderSize = size_t(1) << 20;  // header must end within this many bytes
constexpr size_t kMaxAsciiToken = 512;              // longest ascii value accepted

enum class Type : uint8_t { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

bool parse_type(std::string_view s, Type* t) {
  struct Name {
    const char* name;
    Type type;
  };
  static const Name kNames[] = {
      {"char", Type::kInt8},       {"int8", Type::kInt8},       {"uchar", Type::kUInt8},
      {"uint8", Type::kUInt8},     {"short", Type::kInt16},     {"int16", Type::kInt16},
      {"ushort", Type::kUInt16},   {"uint16", Type::kUInt16},   {"int", Type::kInt32},
      {"int32", Type::kInt32},     {"uint", Type::kUInt32},     {"uint32", Type::kUInt32},
      {"float", Type::kFloat32},   {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64},
  };
  for (const Name& n : kNames) {
    if (s == n.name) {
      *t = n.type;
      return true;
    }
  }
  return false;
}

size_t type_size(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUInt8:
      return 1;
    case Type::kInt16:
    case Type::kUInt16:
      return 2;
    case Type::kInt32:
    case Type::kUInt32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 0;
}

bool is_integer(Type t) {
  return t != Type::kFloat32 && t != Type::kFloat64;
}

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

struct Property {
  std::string name;
  Type type = Type::kFloat32;  // scalar type, or the item type of a list
  bool is_list = false;
  Type count_type = Type::kUInt8;  // lists only
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> props;
};

bool host_is_little_endian() {
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

template <class T>
T load(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  if (swap) {
    for (size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
  } else {
    std::memcpy(b, p, sizeof(T));
  }
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

double load_real(const unsigned char* p, Type t, bool swap) {
  switch (t) {
    case Type::kInt8:
      return load<int8_t>(p, swap);
    case Type::kUInt8:
      return load<uint8_t>(p, swap);
    case Type::kInt16:
      return load<int16_t>(p, swap);
    case Type::kUInt16:
      return load<uint16_t>(p, swap);
    case Type::kInt32:
      return load<int32_t>(p, swap);
    case Type::kUInt32:
      return load<uint32_t>(p, swap);
    case Type::kFloat32:
      return load<float>(p, swap);
    case Type::kFloat64:
      return load<double>(p, swap);
  }
  return 0;
}

// Integer types only (checked when the header is parsed); a double holds every 32-bit value.
int64_t load_int(const unsigned char* p, Type t, bool swap) {
  return int64_t(load_real(p, t, swap));
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Buffered reader over gzread. Bytes in [pos_, end_) of buf_ are available.
class Input {
 public:
  Input(const detail::OpenFile& f, const ReadLimits& limits)
      : path_(f.path), file_size_(f.size), limits_(limits), buf_(kInitialBuffer) {
    errno = 0;
    file_ = gzdopen(f.fd, "rb");  // owns fd from here (gzclose closes it)
    if (!file_) {
      ::close(f.fd);
      fail(std::string("cannot open: ") + (errno ? std::strerror(errno) : "gzdopen failed"));
    }
    gzbuffer(file_,
             unsigned(std::clamp<uint64_t>(f.size, 8192, 1 << 17)));  // small files, small buffers
  }
  ~Input() {
    if (file_) gzclose(file_);
  }
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;

  [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": " + what); }
  const std::string& path() const { return path_; }

  // Makes at least n (<= kBufferSize) bytes available if the input has them; returns how many are
  // available, fewer than n only at the end of the input.
  size_t ensure(size_t n) {
    if (end_ - pos_ >= n) return end_ - pos_;
    if (n > kBufferSize)
      fail("internal error: read of " + std::to_string(n) + " bytes exceeds the buffer");
    if (buf_.size() < kBufferSize && !eof_) {
      // Starts small (most files, and every fuzz input, are small), doubles at every refill up
      // to 1 MiB. No pointer into the buffer is kept across ensure().
      buf_.resize(std::min(kBufferSize, std::max(n, 2 * buf_.size())));
    }
    if (pos_ > 0) {
      std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
      consumed_ += pos_;
      end_ -= pos_;
      pos_ = 0;
    }
    while (end_ < n && !eof_) {
      const int got = gzread(file_, buf_.data() + end_, unsigned(buf_.size() - end_));
      if (got < 0) gz_fail();
      if (consumed_ + end_ + size_t(got) > max_body()) over_limit();
      if (got == 0) {
        int err = Z_OK;
        gzerror(file_, &err);
        if (err != Z_OK) gz_fail();
        eof_ = true;
      }
      end_ += size_t(got);
    }
    return end_ - pos_;
  }

  size_t available() const { return end_ - pos_; }
  const unsigned char* data() const { return buf_.data() + pos_; }
  const char* chars() const { return reinterpret_cast<const char*>(buf_.data() + pos_); }
  void advance(size_t n) { pos_ += n; }
  uint64_t offset() const { return consumed_ + pos_; }  // uncompressed bytes consumed
  bool compressed() const { return gzdirect(file_) == 0; }
  uint64_t file_size() const { return file_size_; }
  const ReadLimits& limits() const { return limits_; }

  // The most uncompressed bytes this input may deliver: the file's size, or kMaxGzipRatio times
  // it (plus 1 MiB for small files) when compressed; never more than the read budget.
  uint64_t max_body() const {
    uint64_t m = file_size_;
    if (compressed()) {
      m = file_size_ > (UINT64_MAX >> 8) / kMaxGzipRatio ? UINT64_MAX
                                                         : file_size_ * kMaxGzipRatio + (1u << 20);
    }
    return std::min(m, limits_.max_bytes);
  }

  // Reads a '\n'-terminated line (the '\n' and a trailing '\r' removed). Returns false at the end
  // of the input. Lines longer than kMaxHeaderLine are an error.
  bool read_line(std::string* line) {
    size_t scanned = 0;
    for (;;) {
      const size_t avail = available();
      const void* nl = std::memchr(chars() + scanned, '\n', avail - scanned);
      if (nl) {
        const size_t len = size_t(static_cast<const char*>(nl) - chars());
        if (len > kMaxHeaderLine)
          fail("header line longer than 64 KiB (garbage or not a PLY file)");
        line->assign(chars(), len);
        advance(len + 1);
        break;
      }
      scanned = avail;
      if (avail > kMaxHeaderLine)
        fail("header line longer than 64 KiB (garbage or not a PLY file)");
      if (ensure(avail + 1) == avail) {  // end of input
        if (avail == 0) return false;
        line->assign(chars(), avail);
        advance(avail);
        break;
      }
    }
    if (!line->empty() && line->back() == '\r') line->pop_back();
    return true;
  }

  // Next whitespace-separated token of an ascii body; false at the end of the input. The view is
  // valid until the next call.
  bool next_token(std::string_view* tok) {
    for (;;) {  // skip whitespace
      while (pos_ < end_ && is_space(char(buf_[pos_]))) ++pos_;
      if (pos_ < end_) break;
      if (ensure(1) == 0) return false;
    }
    size_t len = 0;
    for (;;) {
      const char* p = chars();
      const size_t avail = available();
      while (len < avail && !is_space(p[len])) ++len;
      if (len < avail) break;  // delimiter found
      if (len > kMaxAsciiToken) {
        fail("ascii value longer than " + std::to_string(kMaxAsciiToken) + " bytes");
      }
      if (ensure(len + 1) == len) break;  // end of input ends the token
    }
    *tok = std::string_view(chars(), len);
    advance(len);
    return true;
  }

 private:
  [[noreturn]] void over_limit() {
    std::ostringstream s;
    if (compressed() && max_body() < limits_.max_bytes) {
      s << "compressed data inflates to more than " << kMaxGzipRatio << " times the file's "
        << file_size_ << " bytes (a gzip bomb?); refused after " << max_body() << " bytes";
    } else if (max_body() < limits_.max_bytes) {
      s << "has more data than its size of " << file_size_
        << " bytes says (a file of /proc or /sys, or one growing while it is read): not read on";
    } else {
      s << "more than " << mib_text(double(limits_.max_bytes))
        << " of data, over the memory budget (--max-memory-mb)";
    }
    fail(s.str());
  }

  [[noreturn]] void gz_fail() {
    int err = Z_OK;
    const char* msg = gzerror(file_, &err);
    if (err == Z_BUF_ERROR) fail("truncated gzip data (unexpected end of compressed stream)");
    if (err == Z_ERRNO) fail(std::string("read error: ") + std::strerror(errno));
    std::string what = msg ? msg : "unknown zlib error";
    if (what.compare(0, path_.size() + 2, path_ + ": ") == 0) what.erase(0, path_.size() + 2);
    fail("corrupt gzip data: " + what);
  }

  std::string path_;
  gzFile file_ = nullptr;
  uint64_t file_size_ = 0;
  const ReadLimits& limits_;
  std::vector<unsigned char> buf_;
  size_t pos_ = 0, end_ = 0;
  uint64_t consumed_ = 0;
  bool eof_ = false;
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const size_t b = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
};

Header parse_header(Input& in) {
  if (in.ensure(5) == 0) in.fail("empty file");
  const char* p = in.chars();
  const size_t n = in.available();
  if (n < 4 || std::memcmp(p, "ply", 3) != 0 || (p[3] != '\n' && p[3] != '\r')) {
    in.fail("not a PLY file (missing 'ply' magic)");
  }
  std::string line;
  in.read_line(&line);  // "ply"

  Header h;
  bool have_format = false;
  for (;;) {
    if (in.offset() > kMaxHeaderSize) in.fail("PLY header longer than 1 MiB (no end_header)");
    if (!in.read_line(&line)) in.fail("PLY header not terminated by end_header");
    const std::vector<std::string_view> t = split(line);
    if (t.empty()) continue;
    const std::string_view key = t[0];
    if (key == "end_header") {
      break;
    } else if (key == "comment" || key == "obj_info") {
      continue;
    } else if (key == "format") {
      if (t.size() < 2) in.fail("PLY header: 'format' line without a format");
      if (t[1] == "ascii") {
        h.format = Format::kAscii;
      } else if (t[1] == "binary_little_endian") {
        h.format = Format::kBinaryLittle;
      } else if (t[1] == "binary_big_endian") {
        h.format = Format::kBinaryBig;
      } else {
        in.fail("unknown PLY format '" + excerpt(t[1], 60) +
                "' (expected ascii, binary_little_endian or binary_big_endian)");
      }
      if (t.size() != 3 || t[2] != "1.0") {
        in.fail("unsupported PLY format version '" +
                (t.size() >= 3 ? excerpt(t[2], 60) : std::string()) + "' (only 1.0 is defined)");
      }
      have_format = true;
    } else if (key == "element") {
      if (t.size() != 3) in.fail("PLY header: malformed element line '" + excerpt(line, 60) + "'");
      Element e;
      e.name = std::string(t[1]);
      const char* b = t[2].data();
      const char* end = b + t[2].size();
      const auto r = std::from_chars(b, end, e.count);
      if (r.ec == std::errc::result_out_of_range) {
        in.fail("PLY header: element '" + excerpt(e.name, 60) + "' count " + excerpt(t[2], 60) +
                " is too large");
      }
      if (r.ec != std::errc() || r.ptr != end) {
        in.fail("PLY header: invalid count '" + excerpt(t[2], 60) + "' for element '" +
                excerpt(e.name, 60) + "'");
      }
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) in.fail("PLY header: property before any element");
      Property prop;
      if (t.size() >= 2 && t[1] == "list") {
        if (t.size() != 5)
          in.fail("PLY header: malformed list property '" + excerpt(line, 60) + "'");
        if (!parse_type(t[2], &prop.count_type))
          in.fail("unknown PLY property type '" + excerpt(t[2], 60) + "'");
        if (!parse_type(t[3], &prop.type))
          in.fail("unknown PLY property type '" + excerpt(t[3], 60) + "'");
        if (!is_integer(prop.count_type)) {
          in.fail("PLY header: list '" + excerpt(t[4], 60) + "' has a non-integer count type '" +
                  excerpt(t[2], 60) + "'");
        }
        prop.is_list = true;
        prop.name = std::string(t[4]);
      } else {
        if (t.size() != 3)
          in.fail("PLY header: malformed property line '" + excerpt(line, 60) + "'");
        if (!parse_type(t[1], &prop.type))
          in.fail("unknown PLY property type '" + excerpt(t[1], 60) + "'");
        prop.name = std::string(t[2]);
      }
      h.elements.back().props.push_back(std::move(prop));
    } else {
      in.fail("PLY header: unexpected line '" + excerpt(line, 60) + "'");
    }
  }
  if (!have_format) in.fail("PLY header has no 'format' line");
  return h;
}

// The fewest body bytes one instance of an element can take: binary, each scalar's size and each
// list's count; ascii, one character plus a separator per value.
uint64_t min_element_bytes(const Element& e, Format f) {
  uint64_t n = 0;
  for (const Property& p : e.props) {
    if (f == Format::kAscii)
      n += 2;
    else
      n += type_size(p.is_list ? p.count_type : p.type);
  }
  return n;
}

// Rejects element counts the file cannot possibly hold, before anything is allocated or read.
void check_counts(Input& in, const Header& h) {
  uint64_t max_body = in.max_body();
  max_body = max_body > in.offset() ? max_body - in.offset() : 0;
  uint64_t need = 0;
  for (const Element& e : h.elements) {
    const uint64_t per = min_element_bytes(e, h.format);
    uint64_t bytes = 0;
    const bool overflow =
        __builtin_mul_overflow(e.count, per, &bytes) || __builtin_add_overflow(need, bytes, &need);
    std::ostringstream s;
    if (overflow) {
      s << "header declares " << e.count << " '" << excerpt(e.name, 60)
        << "' elements, more data than any file can hold";
      in.fail(s.str());
    }
    if (need <= max_body + 1) continue;  // +1: the last ascii value needs no separator
    const bool budget_bound = in.max_body() >= in.limits().max_bytes;  // not the file's size
    if (budget_bound) {
      s << "header declares " << e.count << " '" << excerpt(e.name, 60) << "' elements, at least "
        << need << " bytes, more than the read budget of "
        << mib_text(double(in.limits().max_bytes)) << " (--max-memory-mb)";
    } else if (in.compressed()) {
      s << "header declares " << e.count << " '" << excerpt(e.name, 60)
        << "' elements, more than the compressed file can hold (at most " << kMaxGzipRatio
        << ":1 inflation is accepted, " << max_body << " bytes; at least " << need << " needed)";
    } else if (max_body < in.file_size() - std::min(in.file_size(), in.offset())) {
      s << "header declares " << e.count << " '" << excerpt(e.name, 60) << "' elements, at least "
        << need << " bytes, more than the read budget of "
        << mib_text(double(in.limits().max_bytes)) << " (--max-memory-mb)";
    } else {
      s << "truncated " << (h.format == Format::kAscii ? "ascii" : "binary")
        << " data: header declares " << e.count << " '" << excerpt(e.name, 60)
        << "' elements, but the file is too short (" << max_body
        << " bytes follow the header; at least " << need << " needed)";
    }
    in.fail(s.str());
  }
}

// Where the parts of the mesh are in the header.
struct Layout {
  size_t vertex = SIZE_MAX, face = SIZE_MAX;  // element numbers
  size_t x = 0, y = 0, z = 0;                 // property numbers in the vertex element
  size_t indices = 0;                         // property number in the face element
};

Layout find_layout(Input& in, const Header& h) {
  Layout l;
  for (size_t i = 0; i < h.elements.size(); ++i) {
    const Element& e = h.elements[i];
    if (e.name == "vertex") {
      if (l.vertex != SIZE_MAX) in.fail("PLY header has two 'vertex' elements");
      l.vertex = i;
    } else if (e.name == "face") {
      if (l.face != SIZE_MAX) in.fail("PLY header has two 'face' elements");
      l.face = i;
    }
  }
  if (l.vertex == SIZE_MAX) in.fail("PLY header has no 'vertex' element");
  if (l.face == SIZE_MAX) in.fail("PLY header has no 'face' element (no faces)");

  const Element& v = h.elements[l.vertex];
  const char* axes[3] = {"x", "y", "z"};
  size_t* slots[3] = {&l.x, &l.y, &l.z};
  for (int a = 0; a < 3; ++a) {
    size_t found = SIZE_MAX;
    for (size_t p = 0; p < v.props.size() && found == SIZE_MAX; ++p) {
      if (v.props[p].name == axes[a]) found = p;
    }
    if (found == SIZE_MAX) in.fail(std::string("vertex element lacks property '") + axes[a] + "'");
    if (v.props[found].is_list) in.fail(std::string("vertex property '") + axes[a] + "' is a list");
    *slots[a] = found;
  }

  const Element& f = h.elements[l.face];
  size_t found = SIZE_MAX;
  for (size_t p = 0; p < f.props.size() && found == SIZE_MAX; ++p) {
    if (f.props[p].name == "vertex_indices" || f.props[p].name == "vertex_index") found = p;
  }
  if (found == SIZE_MAX) in.fail("face element lacks a 'vertex_indices' (or 'vertex_index') list");
  if (!f.props[found].is_list) in.fail("face property '" + f.props[found].name + "' is not a list");
  if (!is_integer(f.props[found].type)) {
    in.fail("face list '" + f.props[found].name + "' has a non-integer index type");
  }
  l.indices = found;

  if (v.count > std::numeric_limits<uint32_t>::max()) {
    in.fail("too many vertices (" + std::to_string(v.count) + "; at most 4294967295 supported)");
  }
  if (h.elements[l.face].count == 0) in.fail("no faces (face element count is 0)");
  return l;
}

// Reads the body into a mesh, one element type at a time, in header order.
class BodyReader {
 public:
  BodyReader(Input& in, const Header& h, const Layout& l, Mesh& mesh)
      : in_(in),
        h_(h),
        l_(l),
        mesh_(mesh),
        swap_((h.format == Format::kBinaryLittle) != host_is_little_endian()),
        num_vertices_(h.elements[l.vertex].count),
        fan_(mesh, in.limits()) {}

  void run() {
    for (size_t i = 0; i < h_.elements.size(); ++i) {
      const Element& e = h_.elements[i];
      if (e.props.empty()) continue;  // takes no space in any format
      const int role = i == l_.vertex ? kVertex : (i == l_.face ? kFace : kOther);
      // The mesh the counts imply was checked to fit the budget (load_ply, before the body), so
      // it is reserved whole, compressed or not: a header that lies costs at most the budget (and
      // reserved pages that are never written are never resident). Faces of more than three
      // vertices grow the triangles further, within the budget (make_room).
      if (role == kVertex) mesh_.positions.reserve(e.count);
      if (role == kFace) mesh_.triangles.reserve(e.count);
      if (h_.format == Format::kAscii)
        read_ascii(e, role);
      else
        read_binary(e, role);
    }
    // Ascii values are read as a token stream, so a missing or extra value shifts everything
    // after it; leftover values at the end reveal that. (Trailing bytes after a binary body are
    // not examined: some writers pad.)
    std::string_view extra;
    if (h_.format == Format::kAscii && in_.next_token(&extra)) {
      in_.fail("ascii data continues after the last element ('" + excerpt(extra, 60) +
               "'): the element counts or property lists do not match the data");
    }
  }

 private:
  enum { kVertex, kFace, kOther };

  [[noreturn]] void truncated(const Element& e, uint64_t index) const {
    std::ostringstream s;
    s << "truncated " << (h_.format == Format::kAscii ? "ascii" : "binary")
      << " data: " << excerpt(e.name, 60) << " " << index << " of " << e.count;
    in_.fail(s.str());
  }

  // Checks one face index and adds it to the current polygon.
  void add_index(int64_t idx, uint64_t face) {
    if (idx < 0) {
      in_.fail("face " + std::to_string(face) + ": negative vertex index " + std::to_string(idx));
    }
    if (uint64_t(idx) >= num_vertices_) {
      in_.fail("face " + std::to_string(face) + ": vertex index " + std::to_string(idx) +
               " out of range (file has " + std::to_string(num_vertices_) + " vertices)");
    }
    fan_.add(uint32_t(idx));  // lists shorter than 3 add nothing
  }

  // ---- binary ----

  // Makes n bytes available or reports element `index` truncated.
  const unsigned char* need(size_t n, const Element& e, uint64_t index) {
    if (in_.ensure(n) < n) truncated(e, index);
    return in_.data();
  }

  void read_binary(const Element& e, int role) {
    bool fixed = true;
    size_t record = 0;
    for (const Property& p : e.props) {
      if (p.is_list)
        fixed = false;
      else
        record += type_size(p.type);
    }
    if (record > kBufferSize)
      in_.fail("element '" + excerpt(e.name, 60) + "' records are larger than 1 MiB");
    if (fixed)
      read_binary_fixed(e, role, record);
    else
      read_binary_lists(e, role);
  }

  // Elements without lists: whole records at a time.
  void read_binary_fixed(const Element& e, int role, size_t record) {
    size_t ox = 0, oy = 0, oz = 0;
    if (role == kVertex) {
      size_t off = 0;
      for (size_t p = 0; p < e.props.size(); ++p) {
        if (p == l_.x) ox = off;
        if (p == l_.y) oy = off;
        if (p == l_.z) oz = off;
        off += type_size(e.props[p].type);
      }
    }
    const Type tx = role == kVertex ? e.props[l_.x].type : Type::kFloat32;
    const Type ty = role == kVertex ? e.props[l_.y].type : Type::kFloat32;
    const Type tz = role == kVertex ? e.props[l_.z].type : Type::kFloat32;
    const uint64_t per_chunk = std::max<uint64_t>(1, kBufferSize / record);
    for (uint64_t i = 0; i < e.count;) {
      const uint64_t want = std::min<uint64_t>(per_chunk, e.count - i);
      const size_t got = in_.ensure(size_t(want * record)) / record;
      if (got == 0) truncated(e, i);
      const uint64_t n = std::min<uint64_t>(want, got);
      if (role == kVertex && float_xyz_only(e, record)) {
        // Little-endian float x, y, z records on a little-endian host: the bytes are the Vec3s.
        const size_t old = mesh_.positions.size();
        mesh_.positions.resize(old + n);
        std::memcpy(&mesh_.positions[old], in_.data(), size_t(n) * 12);
      } else if (role == kVertex) {
        const unsigned char* p = in_.data();
        for (uint64_t k = 0; k < n; ++k, p += record) {
          detail::make_room(mesh_, true, in_.limits(), in_.path());
          mesh_.positions.emplace_back(float(load_real(p + ox, tx, swap_)),
                                       float(load_real(p + oy, ty, swap_)),
                                       float(load_real(p + oz, tz, swap_)));
        }
      }
      in_.advance(size_t(n * record));
      i += n;
    }
  }

  bool float_xyz_only(const Element& e, size_t record) const {
    static_assert(sizeof(Vec3) == 12, "Vec3 is three packed floats");
    return !swap_ && record == 12 && e.props.size() == 3 && l_.x == 0 && l_.y == 1 && l_.z == 2 &&
           e.props[0].type == Type::kFloat32 && e.props[1].type == Type::kFloat32 &&
           e.props[2].type == Type::kFloat32;
  }

  // The common face layout (one list of 32-bit indices, a 1-byte count), triangles read straight
  // from the buffer: the same checks and the same triangles as the general path below, which
  // takes every other record (other counts, a record split by the buffer's end, truncation).
  void read_binary_triangles(const Element& e) {
    const Property& prop = e.props[0];
    const bool is_signed = prop.type == Type::kInt32;
    constexpr size_t kRecord = 13;  // count byte, three 4-byte indices
    for (uint64_t i = 0; i < e.count;) {
      const size_t avail = in_.ensure(kBufferSize);
      const unsigned char* p = in_.data();
      size_t used = 0;
      while (i < e.count && used + kRecord <= avail && p[used] == 3) {
        uint32_t v[3];
        std::memcpy(v, p + used + 1, 12);
        if (swap_)
          for (uint32_t& x : v) x = __builtin_bswap32(x);
        for (uint32_t x : v) {
          const int64_t idx = is_signed ? int64_t(int32_t(x)) : int64_t(x);
          if (idx < 0 || uint64_t(idx) >= num_vertices_)
            add_index(idx, i);  // fails with the message
        }
        // FanBuilder's rule for one triangle, inline: repeated vertices drop it; the count and
        // the memory budget are checked as it does.
        if (v[0] != v[1] && v[1] != v[2] && v[0] != v[2]) {
          const uint64_t t = mesh_.triangles.size();
          if (t >= detail::kMaxTriangles) {
            fan_.begin();  // the general rule, which throws the message
            fan_.add(v[0]);
            fan_.add(v[1]);
            fan_.add(v[2]);
          } else {
            detail::make_room(mesh_, false, in_.limits(), in_.path());
            mesh_.triangles.push_back({v[0], v[1], v[2]});
          }
        }
        used += kRecord;
        ++i;
      }
      in_.advance(used);
      if (i < e.count && used == 0) {  // this record takes the general path
        read_list_record(e, kFace, i, nullptr);
        ++i;
      }
    }
  }

  bool triangle_fast_path(const Element& e, int role) const {
    if (role != kFace || e.props.size() != 1 || l_.indices != 0) return false;
    const Property& p = e.props[0];
    return p.is_list && type_size(p.count_type) == 1 &&
           (p.type == Type::kInt32 || p.type == Type::kUInt32);
  }

  // Elements with list properties: property by property.
  void read_binary_lists(const Element& e, int role) {
    if (triangle_fast_path(e, role)) {
      read_binary_triangles(e);
      return;
    }
    float xyz[3] = {0, 0, 0};
    for (uint64_t i = 0; i < e.count; ++i) {
      read_list_record(e, role, i, xyz);
      if (role == kVertex) {
        detail::make_room(mesh_, true, in_.limits(), in_.path());
        mesh_.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
      }
    }
  }

  // Record i of an element with lists; xyz gets a vertex's coordinates (role kVertex).
  void read_list_record(const Element& e, int role, uint64_t i, float* xyz) {
    for (size_t p = 0; p < e.props.size(); ++p) {
      const Property& prop = e.props[p];
      if (!prop.is_list) {
        const size_t sz = type_size(prop.type);
        const unsigned char* d = need(sz, e, i);
        if (role == kVertex) {
          if (p == l_.x) xyz[0] = float(load_real(d, prop.type, swap_));
          if (p == l_.y) xyz[1] = float(load_real(d, prop.type, swap_));
          if (p == l_.z) xyz[2] = float(load_real(d, prop.type, swap_));
        }
        in_.advance(sz);
        continue;
      }
      const size_t csz = type_size(prop.count_type);
      const int64_t count = load_int(need(csz, e, i), prop.count_type, swap_);
      in_.advance(csz);
      if (count < 0) {
        in_.fail(excerpt(e.name, 60) + " " + std::to_string(i) + ": negative list count " +
                 std::to_string(count) + " for '" + excerpt(prop.name, 60) + "'");
      }
      const size_t isz = type_size(prop.type);
      const bool indices = role == kFace && p == l_.indices;
      if (indices) fan_.begin();
      // A count the rest of the input cannot hold is truncation, known before reading on.
      const uint64_t left = in_.max_body() > in_.offset() ? in_.max_body() - in_.offset() : 0;
      if (uint64_t(count) > left / isz) {
        std::ostringstream s;
        s << "truncated binary data: " << excerpt(e.name, 60) << " " << i << " of " << e.count
          << " (its list declares " << count << " '" << excerpt(prop.name, 60)
          << "' items, more than the " << left << " bytes the input can still hold)";
        in_.fail(s.str());
      }
      // Items in chunks that fit the buffer; a huge count just runs into truncation.
      for (uint64_t done = 0; done < uint64_t(count);) {
        const uint64_t n = std::min<uint64_t>(uint64_t(count) - done, kBufferSize / isz);
        const unsigned char* d = need(size_t(n * isz), e, i);
        if (indices) {
          for (uint64_t k = 0; k < n; ++k) add_index(load_int(d + k * isz, prop.type, swap_), i);
        }
        in_.advance(size_t(n * isz));
        done += n;
      }
    }
  }

  // ---- ascii ----

  std::string_view token(const Element& e, uint64_t index) {
    std::string_view t;
    if (!in_.next_token(&t)) truncated(e, index);
    return t;
  }

  [[noreturn]] void bad_value(const Element& e, uint64_t index, const Property& p,
                              std::string_view t, const char* what) const {
    in_.fail("bad ascii " + std::string(what) + " '" + excerpt(t, 60) + "' for '" +
             excerpt(p.name, 60) + "' of " + excerpt(e.name, 60) + " " + std::to_string(index));
  }

  float parse_float(std::string_view t, const Element& e, uint64_t index, const Property& p) {
    const char* b = t.data();
    const char* end = b + t.size();
    if (b < end && *b == '+') ++b;
    float v = 0;
    const auto r = std::from_chars(b, end, v);
    if (r.ptr != end || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range)) {
      bad_value(e, index, p, t, "number");
    }
    if (r.ec == std::errc::result_out_of_range) {
      // Underflow or overflow: let strtof pick 0 or +-inf (validate_mesh rejects the latter).
      const std::string copy(t);
      v = std::strtof(copy.c_str(), nullptr);
    }
    return v;
  }

  int64_t parse_int(std::string_view t, const Element& e, uint64_t index, const Property& p) {
    const char* b = t.data();
    const char* end = b + t.size();
    if (b < end && *b == '+') ++b;
    int64_t v = 0;
    const auto r = std::from_chars(b, end, v);
    if (r.ec != std::errc() || r.ptr != end) bad_value(e, index, p, t, "integer");
    return v;
  }

  void read_ascii(const Element& e, int role) {
    float xyz[3] = {0, 0, 0};
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t p = 0; p < e.props.size(); ++p) {
        const Property& prop = e.props[p];
        if (!prop.is_list) {
          const std::string_view t = token(e, i);
          if (role == kVertex) {
            if (p == l_.x)
              xyz[0] = parse_float(t, e, i, prop);
            else if (p == l_.y)
              xyz[1] = parse_float(t, e, i, prop);
            else if (p == l_.z)
              xyz[2] = parse_float(t, e, i, prop);
          }
          continue;
        }
        const int64_t count = parse_int(token(e, i), e, i, prop);
        if (count < 0) {
          in_.fail(excerpt(e.name, 60) + " " + std::to_string(i) + ": negative list count " +
                   std::to_string(count) + " for '" + excerpt(prop.name, 60) + "'");
        }
        const bool indices = role == kFace && p == l_.indices;
        if (indices) fan_.begin();
        const uint64_t left = in_.max_body() > in_.offset() ? in_.max_body() - in_.offset() : 0;
        if (uint64_t(count) > left / 2 + 1) {  // an ascii item takes at least 2 bytes
          std::ostringstream s;
          s << "truncated ascii data: " << excerpt(e.name, 60) << " " << i << " of " << e.count
            << " (its list declares " << count << " '" << excerpt(prop.name, 60)
            << "' items, more than the " << left << " bytes the input can still hold)";
          in_.fail(s.str());
        }
        for (int64_t k = 0; k < count; ++k) {
          const std::string_view t = token(e, i);
          if (indices) add_index(parse_int(t, e, i, prop), i);
        }
      }
      if (role == kVertex) {
        detail::make_room(mesh_, true, in_.limits(), in_.path());
        mesh_.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
      }
    }
  }

  Input& in_;
  const Header& h_;
  const Layout& l_;
  Mesh& mesh_;
  const bool swap_;
  const uint64_t num_vertices_;
  detail::FanBuilder fan_;
};

}  // namespace

namespace detail {

Mesh load_ply(const OpenFile& file, const ReadLimits& limits) {
  Input in(file, limits);
  const Header header = parse_header(in);
  const Layout layout = find_layout(in, header);
  check_counts(in, header);
  // Before anything is allocated: the vertices and (about one triangle a face) the faces.
  detail::check_mesh_budget(file.path, header.elements[layout.vertex].count,
                            header.elements[layout.face].count, limits,
                            "the mesh its header declares");

  Mesh mesh;
  mesh.source = file.path;
  BodyReader(in, header, layout, mesh).run();
  return mesh;
}

}  // namespace detail
}  // namespace oc
