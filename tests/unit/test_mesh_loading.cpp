// Mesh loaders (mesh/mesh_load.cpp, mesh_obj.cpp, mesh_ply.cpp): small files written to a
// temporary directory, the bundled bunny, and (when fetched) the Stanford dragon.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "base/check.h"
#include "mesh/mesh.h"

namespace {

namespace fs = std::filesystem;
using Tri = std::array<uint32_t, 3>;

// ---- writing test files ---------------------------------------------------------------------

enum class Fmt { kAscii, kLittle, kBig };

const char* format_name(Fmt f) {
  switch (f) {
    case Fmt::kAscii:
      return "ascii";
    case Fmt::kLittle:
      return "binary_little_endian";
    case Fmt::kBig:
      return "binary_big_endian";
  }
  return "";
}

// Builds a PLY body value by value in any of the three encodings.
class Body {
 public:
  explicit Body(Fmt f) : f_(f) {}

  // type: a PLY type name; v: the value (converted to that type).
  Body& put(const std::string& type, double v) {
    if (f_ == Fmt::kAscii) {
      char buf[64];
      if (type == "float" || type == "float32") {
        std::snprintf(buf, sizeof buf, "%.9g ", double(float(v)));
      } else if (type == "double" || type == "float64") {
        std::snprintf(buf, sizeof buf, "%.17g ", v);
      } else {
        std::snprintf(buf, sizeof buf, "%lld ", static_cast<long long>(v));
      }
      out_ += buf;
      return *this;
    }
    if (type == "char" || type == "int8")
      raw(int8_t(v));
    else if (type == "uchar" || type == "uint8")
      raw(uint8_t(v));
    else if (type == "short" || type == "int16")
      raw(int16_t(v));
    else if (type == "ushort" || type == "uint16")
      raw(uint16_t(v));
    else if (type == "int" || type == "int32")
      raw(int32_t(v));
    else if (type == "uint" || type == "uint32")
      raw(uint32_t(v));
    else if (type == "float" || type == "float32")
      raw(float(v));
    else if (type == "double" || type == "float64")
      raw(double(v));
    else {
      ADD_FAILURE() << "test bug: unknown type " << type;
    }
    return *this;
  }
  Body& list(const std::string& count_type, const std::string& item_type,
             const std::vector<double>& items) {
    put(count_type, double(items.size()));
    for (double v : items) put(item_type, v);
    return *this;
  }
  Body& end() {  // end of one element instance
    if (f_ == Fmt::kAscii) out_ += "\n";
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  template <class T>
  void raw(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    const uint16_t one = 1;
    unsigned char host_le;
    std::memcpy(&host_le, &one, 1);
    const bool swap = (f_ == Fmt::kLittle) != (host_le == 1);
    for (size_t i = 0; i < sizeof(T); ++i) out_ += char(b[swap ? sizeof(T) - 1 - i : i]);
  }
  Fmt f_;
  std::string out_;
};

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device rd;
    for (int attempt = 0;; ++attempt) {
      path_ = fs::temp_directory_path() /
              ("octocloud-mesh-" + std::string(info ? info->name() : "test") + "-" +
               std::to_string(::getpid()) + "-" + std::to_string(rd()));
      if (fs::create_directory(path_)) break;
      if (attempt > 100) throw std::runtime_error("cannot create a temp dir");
    }
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = (path_ / name).string();
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    EXPECT_TRUE(out.good()) << p;
    return p;
  }
  std::string write_gz(const std::string& name, const std::string& bytes) const {
    const std::string p = (path_ / name).string();
    gzFile f = gzopen(p.c_str(), "wb");
    EXPECT_NE(f, nullptr) << p;
    if (!f) return p;
    if (!bytes.empty()) {
      EXPECT_EQ(gzwrite(f, bytes.data(), unsigned(bytes.size())), int(bytes.size()));
    }
    EXPECT_EQ(gzclose(f), Z_OK);
    return p;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The message of the oc::Error that loading `path` throws ("" and a test failure if none).
std::string load_error(const std::string& path,
                       const oc::ReadLimits& limits = oc::default_read_limits()) {
  try {
    oc::load_mesh(path, limits);
  } catch (const oc::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected oc::Error, got another exception: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "loading " << path << " did not throw";
  return "";
}

bool contains(const std::string& s, const std::string& sub) {
  return s.find(sub) != std::string::npos;
}

// Loading `path` fails with one line that names the file and contains every fragment.
#define EXPECT_LOAD_ERROR(file, ...) \
  EXPECT_LOAD_ERROR_WITHIN(oc::default_read_limits(), file, __VA_ARGS__)
#define EXPECT_LOAD_ERROR_WITHIN(limits, file, ...)                                  \
  do {                                                                               \
    const std::string oc_path_ = (file);                                             \
    const std::string oc_msg_ = load_error(oc_path_, limits);                        \
    EXPECT_TRUE(contains(oc_msg_, fs::path(oc_path_).filename().string()))           \
        << "message does not name the file: " << oc_msg_;                            \
    EXPECT_FALSE(contains(oc_msg_, "\n")) << "message is not one line: " << oc_msg_; \
    for (const char* oc_frag_ : {__VA_ARGS__}) {                                     \
      EXPECT_TRUE(contains(oc_msg_, oc_frag_))                                       \
          << "message lacks '" << oc_frag_ << "': " << oc_msg_;                      \
    }                                                                                \
  } while (0)

// ---- the reference tetrahedron --------------------------------------------------------------

const std::vector<oc::Vec3> kTetraPositions = {
    {0.1f, -2.5f, 3.0f}, {1.75f, 0.0f, -0.3f}, {-1.0f, 0.001f, 2.0f}, {0.0f, 0.5f, 12345.678f}};
const std::vector<Tri> kTetraTriangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

// The same tetrahedron as hand-written ascii text (decimal literals, not printf output).
const char* kTetraAscii =
    "ply\n"
    "format ascii 1.0\n"
    "comment tetrahedron\n"
    "element vertex 4\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "element face 4\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0.1 -2.5 3\n"
    "1.75 0 -0.3\n"
    "-1 0.001 2\n"
    "0 0.5 12345.678\n"
    "3 0 2 1\n"
    "3 0 1 3\n"
    "3 0 3 2\n"
    "3 1 2 3\n";

std::string tetra_header(Fmt f) {
  return std::string("ply\nformat ") + format_name(f) +
         " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string tetra_vertex_body(Fmt f) {
  Body b(f);
  for (const oc::Vec3& p : kTetraPositions)
    b.put("float", p.x).put("float", p.y).put("float", p.z).end();
  return b.str();
}

std::string tetra_face_body(Fmt f) {
  Body b(f);
  for (const Tri& t : kTetraTriangles)
    b.list("uchar", "int", {double(t[0]), double(t[1]), double(t[2])}).end();
  return b.str();
}

std::string tetra_ply(Fmt f) {
  return tetra_header(f) + tetra_vertex_body(f) + tetra_face_body(f);
}

void expect_tetra(const oc::Mesh& m) {
  ASSERT_EQ(m.positions.size(), kTetraPositions.size());
  for (size_t i = 0; i < kTetraPositions.size(); ++i) {
    EXPECT_EQ(m.positions[i].x, kTetraPositions[i].x) << "vertex " << i;
    EXPECT_EQ(m.positions[i].y, kTetraPositions[i].y) << "vertex " << i;
    EXPECT_EQ(m.positions[i].z, kTetraPositions[i].z) << "vertex " << i;
  }
  EXPECT_EQ(m.triangles, kTetraTriangles);
}

void expect_same(const oc::Mesh& a, const oc::Mesh& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t i = 0; i < a.positions.size(); ++i) {
    EXPECT_EQ(a.positions[i].x, b.positions[i].x);
    EXPECT_EQ(a.positions[i].y, b.positions[i].y);
    EXPECT_EQ(a.positions[i].z, b.positions[i].z);
  }
  EXPECT_EQ(a.triangles, b.triangles);
}

const Fmt kAllFormats[] = {Fmt::kAscii, Fmt::kLittle, Fmt::kBig};

// ---- OBJ ------------------------------------------------------------------------------------

TEST(MeshLoadObj, QuadAndTriangle) {
  TempDir dir;
  const std::string path = dir.write("quad.obj",
                                     "# a quad and a triangle\n"
                                     "o test\n"
                                     "v 0 0 0\n"
                                     "v 1 0 0\n"
                                     "v 1 1 0\n"
                                     "v 0 1 0\n"
                                     "v 2 0.5 0.25\n"
                                     "vt 0 0\n"
                                     "vn 0 0 1\n"
                                     "f 1 2 3 4\n"
                                     "f 2/1/1 5/1/1 3/1/1\n");
  const oc::Mesh m = oc::load_mesh(path);
  EXPECT_EQ(m.source, path);
  ASSERT_EQ(m.positions.size(), 5u);
  EXPECT_EQ(m.positions[4].x, 2.0f);
  EXPECT_EQ(m.positions[4].y, 0.5f);
  EXPECT_EQ(m.positions[4].z, 0.25f);
  // The quad is fanned from its first vertex, then the triangle as written (0-based).
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {1, 4, 2}}));
}

TEST(MeshLoadObj, PolygonsFannedRelativeIndicesGroupsAndCrlf) {
  TempDir dir;
  const std::string path = dir.write("poly.OBJ",  // extension match is case-insensitive
                                     "v 0 0 0\r\n"
                                     "v 1 0 0\r\n"
                                     "v 1.5 1 0\r\n"
                                     "v 0.5 1.5 0\r\n"
                                     "v -0.5 1 0\r\n"
                                     "g pentagon\r\n"
                                     "f 1//1 2//1 3//1 4//1 5//1\r\n"
                                     "g relative\r\n"
                                     "v 0 0 1\r\n"
                                     "f -1 -5 -4\r\n"
                                     "f 1 1 2\r\n");  // repeats a vertex: dropped
  const oc::Mesh m = oc::load_mesh(path);
  ASSERT_EQ(m.positions.size(), 6u);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {5, 1, 2}}));
}

TEST(MeshLoadObj, Bunny) {
  const oc::Mesh m = oc::load_mesh(std::string(OC_ASSET_DIR) + "/bunny.obj");
  // The npm bunny has no degenerate triangles, so none are dropped: all 3674 faces survive.
  EXPECT_EQ(m.positions.size(), 1839u);
  EXPECT_EQ(m.triangles.size(), 3674u);
  // First vertex and last face of the package's data (index.js), 0-based here.
  EXPECT_EQ(m.positions[0].x, 1.301895f);
  EXPECT_EQ(m.positions[0].y, 0.122622f);
  EXPECT_EQ(m.positions[0].z, 2.550061f);
  EXPECT_EQ(m.triangles.back(), (Tri{816, 589, 1838}));
}

// ---- PLY: formats, types, skipping ------------------------------------------------------------

TEST(MeshLoadPly, TetrahedronIdenticalInAllFormats) {
  TempDir dir;
  const oc::Mesh ascii = oc::load_mesh(dir.write("tetra_ascii.ply", kTetraAscii));
  expect_tetra(ascii);
  const oc::Mesh le = oc::load_mesh(dir.write("tetra_le.ply", tetra_ply(Fmt::kLittle)));
  expect_tetra(le);
  const oc::Mesh be = oc::load_mesh(dir.write("tetra_be.ply", tetra_ply(Fmt::kBig)));
  expect_tetra(be);
  expect_same(ascii, le);
  expect_same(ascii, be);
  // The two binary bodies really differ (byte order); they only decode to the same mesh.
  EXPECT_NE(tetra_vertex_body(Fmt::kLittle), tetra_vertex_body(Fmt::kBig));
  EXPECT_NE(tetra_face_body(Fmt::kLittle), tetra_face_body(Fmt::kBig));
}

TEST(MeshLoadPly, CrlfHeaderAndUpperCaseExtension) {
  TempDir dir;
  std::string text = kTetraAscii;
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  expect_tetra(oc::load_mesh(dir.write("TETRA.PLY", crlf)));
  std::string bin_header = tetra_header(Fmt::kLittle);
  std::string bin_crlf;
  for (char c : bin_header) {
    if (c == '\n') bin_crlf += '\r';
    bin_crlf += c;
  }
  expect_tetra(
      oc::load_mesh(dir.write("tetra_crlf.Ply", bin_crlf + tetra_vertex_body(Fmt::kLittle) +
                                                    tetra_face_body(Fmt::kLittle))));
}

// Extra vertex properties (before, between and after x/y/z, including a list), extra elements
// before and after the mesh elements, and extra face properties around vertex_indices.
std::string extras_ply(Fmt f) {
  std::string h = std::string("ply\nformat ") + format_name(f) + " 1.0\n" +
                  "comment extra properties and elements\n"
                  "obj_info written by test_mesh_loading\n"
                  "element material 2\n"
                  "property uchar r\n"
                  "property list uchar float coeffs\n"
                  "element vertex 4\n"
                  "property float nx\n"
                  "property float x\n"
                  "property double y\n"
                  "property uchar red\n"
                  "property list ushort short junk\n"
                  "property float z\n"
                  "property float32 nz\n"
                  "element edge 3\n"
                  "property int vertex1\n"
                  "property int vertex2\n"
                  "property uchar crease\n"
                  "element face 4\n"
                  "property list uchar float texcoord\n"
                  "property uchar flags\n"
                  "property list uint int vertex_indices\n"
                  "property int8 tag\n"
                  "element marker 3\n"
                  "element trailer 2\n"
                  "property list uint uchar blob\n"
                  "end_header\n";
  Body b(f);
  b.put("uchar", 7).list("uchar", "float", {1.5, 2.5, 3.5}).end();
  b.put("uchar", 9).list("uchar", "float", {}).end();
  for (size_t i = 0; i < kTetraPositions.size(); ++i) {
    const oc::Vec3& p = kTetraPositions[i];
    b.put("float", 0.25 * double(i))
        .put("float", p.x)
        .put("double", double(p.y))
        .put("uchar", 200 + i);
    b.list("ushort", "short", std::vector<double>(i, -3.0));  // 0..3 items
    b.put("float", p.z).put("float32", -1.0).end();
  }
  b.put("int", 0).put("int", 1).put("uchar", 255).end();
  b.put("int", 1).put("int", 2).put("uchar", 0).end();
  b.put("int", 2).put("int", 3).put("uchar", 1).end();
  for (const Tri& t : kTetraTriangles) {
    b.list("uchar", "float", {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}).put("uchar", 3);
    b.list("uint", "int", {double(t[0]), double(t[1]), double(t[2])}).put("int8", -7).end();
  }
  b.list("uint", "uchar", {1, 2, 3, 4, 5}).end();
  b.list("uint", "uchar", {}).end();
  return h + b.str();
}

TEST(MeshLoadPly, ExtraPropertiesAndElementsSkippedInAllFormats) {
  TempDir dir;
  for (Fmt f : kAllFormats) {
    SCOPED_TRACE(format_name(f));
    expect_tetra(
        oc::load_mesh(dir.write(std::string("extras_") + format_name(f) + ".ply", extras_ply(f))));
  }
}

TEST(MeshLoadPly, GzipLoadsTheSame) {
  TempDir dir;
  expect_tetra(oc::load_mesh(dir.write_gz("tetra_ascii.ply.gz", kTetraAscii)));
  for (Fmt f : kAllFormats) {
    SCOPED_TRACE(format_name(f));
    const std::string plain = dir.write(std::string("x_") + format_name(f) + ".ply", extras_ply(f));
    const std::string gz =
        dir.write_gz(std::string("x_") + format_name(f) + ".PLY.GZ", extras_ply(f));
    EXPECT_NE(read_bytes(gz), read_bytes(plain));  // really compressed
    const oc::Mesh a = oc::load_mesh(plain);
    const oc::Mesh b = oc::load_mesh(gz);
    expect_tetra(b);
    expect_same(a, b);
  }
  // gzread passes uncompressed data through, and a .ply may also hold gzip data.
  expect_tetra(oc::load_mesh(dir.write("plain_named.ply.gz", tetra_ply(Fmt::kBig))));
  const std::string gz = read_bytes(dir.write_gz("tmp.ply.gz", tetra_ply(Fmt::kLittle)));
  expect_tetra(oc::load_mesh(dir.write("gz_named.ply", gz)));
}

// Every scalar type and both spellings of each, for coordinates and for list counts/indices;
// polygons fan-triangulated, short lists and repeated-vertex triangles dropped.
TEST(MeshLoadPly, AnyScalarTypesAndPolygonFans) {
  TempDir dir;
  const char* xyz_types[][3] = {{"char", "uchar", "short"},     {"ushort", "int", "uint"},
                                {"float", "double", "int8"},    {"uint8", "int16", "uint16"},
                                {"int32", "uint32", "float32"}, {"float64", "float", "float"}};
  const char* list_types[][2] = {{"uchar", "int"},  {"ushort", "uint"}, {"uint", "ushort"},
                                 {"int8", "uint8"}, {"int16", "int16"}, {"int32", "uint32"}};
  // Small integers fit every coordinate type exactly.
  const std::vector<std::array<double, 3>> pos = {{0, 1, 2},   {3, 4, 5},    {6, 7, 8},
                                                  {9, 10, 11}, {12, 13, 14}, {15, 16, 17}};
  const std::vector<std::vector<double>> faces = {
      {0, 1, 2, 3},     // quad -> (0 1 2) (0 2 3)
      {1, 2, 3, 4, 5},  // pentagon -> (1 2 3) (1 3 4) (1 4 5)
      {0, 1},           // fewer than 3 indices: skipped
      {0, 0, 1},        // repeated vertex: dropped
      {0, 1, 1, 2},     // (0 1 1) dropped, (0 1 2) kept
      {},               // empty list: skipped
  };
  const std::vector<Tri> expected = {{0, 1, 2}, {0, 2, 3}, {1, 2, 3},
                                     {1, 3, 4}, {1, 4, 5}, {0, 1, 2}};
  for (size_t k = 0; k < std::size(xyz_types); ++k) {
    for (Fmt f : kAllFormats) {
      SCOPED_TRACE(std::string(format_name(f)) + " " + xyz_types[k][0] + "/" + xyz_types[k][1] +
                   "/" + xyz_types[k][2] + " list " + list_types[k][0] + " " + list_types[k][1]);
      std::string h = std::string("ply\nformat ") + format_name(f) + " 1.0\nelement vertex 6\n" +
                      "property " + xyz_types[k][0] + " x\nproperty " + xyz_types[k][1] +
                      " y\nproperty " + xyz_types[k][2] + " z\nelement face 6\nproperty list " +
                      list_types[k][0] + " " + list_types[k][1] +
                      (k % 2 ? " vertex_index\n" : " vertex_indices\n") + "end_header\n";
      Body b(f);
      for (const auto& p : pos)
        b.put(xyz_types[k][0], p[0]).put(xyz_types[k][1], p[1]).put(xyz_types[k][2], p[2]).end();
      for (const auto& face : faces) b.list(list_types[k][0], list_types[k][1], face).end();
      const oc::Mesh m = oc::load_mesh(dir.write("types.ply", h + b.str()));
      ASSERT_EQ(m.positions.size(), pos.size());
      for (size_t i = 0; i < pos.size(); ++i) {
        EXPECT_EQ(m.positions[i].x, float(pos[i][0]));
        EXPECT_EQ(m.positions[i].y, float(pos[i][1]));
        EXPECT_EQ(m.positions[i].z, float(pos[i][2]));
      }
      EXPECT_EQ(m.triangles, expected);
    }
  }
}

// The binary readers' fast paths (float x, y, z vertices copied whole; uchar-count 32-bit index
// triangles read straight from the buffer) against the general ascii path: a file of several
// MiB, so records straddle the 1 MiB buffer's refills, with quads, a pentagon, degenerate
// triangles (dropped) and empty lists among the triangles, int and uint indices, both byte
// orders, plain and gzip.
TEST(MeshLoadPly, LargeBinaryFastPathsMatchTheGeneralPath) {
  TempDir dir;
  const uint32_t nv = 200003;
  std::mt19937 rng(7);
  std::vector<std::vector<double>> faces;
  for (uint32_t i = 0; i < 400009; ++i) {
    const uint32_t a = rng() % nv, b = rng() % nv, c = rng() % nv;
    if (i % 997 == 5)
      faces.push_back({double(a), double(b), double(c), double(rng() % nv)});  // a quad
    else if (i % 1999 == 7)
      faces.push_back({double(a), double(b), double(c), double(a), double(b)});  // a pentagon
    else if (i % 1499 == 3)
      faces.push_back({double(a), double(a), double(c)});  // degenerate: dropped
    else if (i % 4999 == 11)
      faces.push_back({});  // an empty list
    else
      faces.push_back({double(a), double(b), double(c)});
  }
  for (const std::string index_type : {"int", "uint"}) {
    oc::Mesh reference;
    for (Fmt f : kAllFormats) {
      std::string ply = std::string("ply\nformat ") + format_name(f) + " 1.0\nelement vertex " +
                        std::to_string(nv) +
                        "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                        std::to_string(faces.size()) + "\nproperty list uchar " + index_type +
                        " vertex_indices\nend_header\n";
      Body body(f);
      for (uint32_t v = 0; v < nv; ++v)
        body.put("float", 0.001 * v).put("float", -0.5 * v).put("float", 1.0 / (v + 1)).end();
      for (const auto& face : faces) body.list("uchar", index_type, face).end();
      ply += body.str();
      const std::string name = std::string("big-") + index_type + "-" + format_name(f) + ".ply";
      const oc::Mesh m = oc::load_mesh(dir.write(name, ply));
      EXPECT_GT(m.triangles.size(), 400000u);
      if (f == Fmt::kAscii) {
        reference = m;
        continue;
      }
      SCOPED_TRACE(name);
      expect_same(m, reference);
      expect_same(oc::load_mesh(dir.write_gz(name + ".gz", ply)), reference);
    }
  }
}

// An index out of range or negative deep inside the fast path fails with the face's number.
TEST(MeshLoadPly, FastPathIndexErrorsNameTheFace) {
  TempDir dir;
  for (const std::string bad : {"7", "-1"}) {
    std::string ply =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty "
        "float y\nproperty float z\nelement face 300000\nproperty list uchar int "
        "vertex_indices\nend_header\n";
    Body body(Fmt::kLittle);
    for (int v = 0; v < 3; ++v) body.put("float", v).put("float", v * v).put("float", 1);
    for (int i = 0; i < 300000; ++i)
      body.list("uchar", "int", {0, 1, i == 123456 ? std::stod(bad) : 2.0});
    ply += body.str();
    const std::string err = load_error(dir.write("bad.ply", ply));
    EXPECT_TRUE(contains(err, "face 123456")) << err;
    EXPECT_TRUE(contains(err, bad == "7" ? "out of range" : "negative")) << err;
  }
}

TEST(MeshLoadPly, FacesBeforeVerticesAndNegativeCoordinateTypes) {
  TempDir dir;
  for (Fmt f : kAllFormats) {
    SCOPED_TRACE(format_name(f));
    const std::string h = std::string("ply\nformat ") + format_name(f) +
                          " 1.0\nelement face 1\nproperty list uchar short vertex_indices\n"
                          "element vertex 3\nproperty char x\nproperty short y\nproperty int z\n"
                          "end_header\n";
    Body b(f);
    b.list("uchar", "short", {2, 1, 0}).end();
    b.put("char", -128).put("short", -32768).put("int", -2147483647).end();
    b.put("char", 127).put("short", 32767).put("int", 5).end();
    b.put("char", 0).put("short", 1).put("int", -1).end();
    const oc::Mesh m = oc::load_mesh(dir.write("order.ply", h + b.str()));
    ASSERT_EQ(m.positions.size(), 3u);
    EXPECT_EQ(m.positions[0].x, -128.0f);
    EXPECT_EQ(m.positions[0].y, -32768.0f);
    EXPECT_EQ(m.positions[0].z, -2147483647.0f);
    EXPECT_EQ(m.positions[1].x, 127.0f);
    EXPECT_EQ(m.triangles, (std::vector<Tri>{{2, 1, 0}}));
  }
}

TEST(MeshLoadPly, AsciiAcceptsFreeFormWhitespaceAndNumberSpellings) {
  TempDir dir;
  const std::string path = dir.write("free.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 3\n"
                                     "property float x\nproperty float y\nproperty double z\n"
                                     "element face 1\nproperty list uchar uint vertex_indices\n"
                                     "end_header\n"
                                     "  +1.5e0\t-2E-1 3.\n"
                                     "1e-50 .25 -0\n"  // 1e-50 underflows float: 0
                                     "7 8\n9\n"        // values may wrap across lines
                                     "3 0 1 2");       // no trailing newline
  const oc::Mesh m = oc::load_mesh(path);
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.positions[0].x, 1.5f);
  EXPECT_EQ(m.positions[0].y, -0.2f);
  EXPECT_EQ(m.positions[0].z, 3.0f);
  EXPECT_EQ(m.positions[1].x, 0.0f);
  EXPECT_EQ(m.positions[1].y, 0.25f);
  EXPECT_EQ(m.positions[2].z, 9.0f);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}}));
}

// ---- bad input ------------------------------------------------------------------------------

TEST(MeshLoadErrors, MissingFile) {
  TempDir dir;
  EXPECT_LOAD_ERROR(dir.path("nope.ply"), "no such file");
  EXPECT_LOAD_ERROR(dir.path("nope.obj"), "no such file");
  EXPECT_LOAD_ERROR(dir.path("nope.ply.gz"), "no such file");
  fs::create_directory(dir.path("folder.obj"));
  EXPECT_LOAD_ERROR(dir.path("folder.obj"), "directory");
}

TEST(MeshLoadErrors, EmptyFile) {
  TempDir dir;
  EXPECT_LOAD_ERROR(dir.write("empty.ply", ""), "empty file");
  EXPECT_LOAD_ERROR(dir.write("empty.obj", ""), "empty file");
  EXPECT_LOAD_ERROR(dir.write_gz("empty.ply.gz", ""), "empty file");
}

TEST(MeshLoadErrors, GarbageBytes) {
  TempDir dir;
  std::mt19937 rng(1234);
  std::string garbage(8192, '\0');
  for (char& c : garbage) c = char(rng() & 0xff);
  garbage[0] = 'X';  // surely not 'ply' nor the gzip magic
  EXPECT_LOAD_ERROR(dir.write("garbage.ply", garbage), "missing 'ply' magic");
  EXPECT_LOAD_ERROR(dir.write("garbage.ply.gz", garbage), "missing 'ply' magic");
  EXPECT_LOAD_ERROR(dir.write_gz("garbage2.ply.gz", garbage), "missing 'ply' magic");
  EXPECT_LOAD_ERROR(dir.write("garbage.obj", garbage), "not a text OBJ file");
  EXPECT_LOAD_ERROR(dir.write("text.ply", "solid cube\nfacet normal 0 0 1\n"),
                    "missing 'ply' magic");
  // "ply" followed by binary junk instead of a header.
  EXPECT_LOAD_ERROR(dir.write("junk_header.ply", "ply\n" + garbage), "header");
  // A text file without any OBJ statements.
  EXPECT_LOAD_ERROR(dir.write("prose.obj", "this is not\na mesh\n"), "no faces");
}

TEST(MeshLoadErrors, CorruptAndTruncatedGzip) {
  TempDir dir;
  const std::string gz = read_bytes(dir.write_gz("ok.ply.gz", extras_ply(Fmt::kLittle)));
  ASSERT_GT(gz.size(), 40u);
  EXPECT_LOAD_ERROR(dir.write("cut.ply.gz", gz.substr(0, gz.size() / 2)), "truncated");
  std::string corrupt = gz;
  for (size_t i = 12; i < corrupt.size() - 8; i += 7) corrupt[i] = char(corrupt[i] ^ 0x5a);
  EXPECT_LOAD_ERROR(dir.write("corrupt.ply.gz", corrupt), "gzip");
}

TEST(MeshLoadErrors, TruncatedBinary) {
  TempDir dir;
  for (Fmt f : {Fmt::kLittle, Fmt::kBig}) {
    SCOPED_TRACE(format_name(f));
    const std::string header = tetra_header(f);
    const std::string verts = tetra_vertex_body(f);
    const std::string faces = tetra_face_body(f);
    // Cut inside vertex 2 (each vertex is 12 bytes): too short for the header's counts, which is
    // found before reading. Compressed, the size bound is loose, so reading finds the exact spot.
    EXPECT_LOAD_ERROR(dir.write("cut_v.ply", header + verts.substr(0, 2 * 12 + 5)),
                      "truncated binary data", "4 'vertex' elements", "file is too short");
    EXPECT_LOAD_ERROR(dir.write("cut_v0.ply", header), "truncated binary data",
                      "file is too short");
    EXPECT_LOAD_ERROR(dir.write_gz("cut_v.ply.gz", header + verts.substr(0, 2 * 12 + 5)),
                      "truncated binary data: vertex 2 of 4");
    EXPECT_LOAD_ERROR(dir.write_gz("cut_v0.ply.gz", header),
                      "truncated binary data: vertex 0 of 4");
    // Cut inside face 3 (each face is 1 + 3 * 4 bytes), once in the count, once in the indices.
    EXPECT_LOAD_ERROR(dir.write("cut_f.ply", header + verts + faces.substr(0, 3 * 13 + 6)),
                      "truncated binary data: face 3 of 4");
    EXPECT_LOAD_ERROR(dir.write("cut_f2.ply", header + verts + faces.substr(0, 3 * 13)),
                      "truncated binary data: face 3 of 4");
    // Truncation inside a skipped element is caught too.
    const std::string extras = extras_ply(f);
    EXPECT_LOAD_ERROR(dir.write("cut_extra.ply", extras.substr(0, extras.size() - 3)),
                      "truncated binary data: trailer 1 of 2");
  }
}

TEST(MeshLoadErrors, TruncatedAscii) {
  TempDir dir;
  std::string text = kTetraAscii;
  EXPECT_LOAD_ERROR(dir.write("cut_f.ply", text.substr(0, text.rfind("3 1 2 3"))),
                    "truncated ascii data: face 3 of 4");
  EXPECT_LOAD_ERROR(dir.write("cut_f2.ply", text.substr(0, text.size() - 3)),
                    "truncated ascii data: face 3 of 4");
  EXPECT_LOAD_ERROR(dir.write("cut_v.ply", text.substr(0, text.find("-1 0.001"))),
                    "truncated ascii data", "file is too short");
  EXPECT_LOAD_ERROR(dir.write_gz("cut_v.ply.gz", text.substr(0, text.find("-1 0.001"))),
                    "truncated ascii data: vertex 2 of 4");
  // A missing vertex line: the values shift (a face line is read as a vertex and so on), which
  // here still parses but leaves values over at the end.
  std::string missing = text;
  missing.erase(missing.find("1.75 0 -0.3\n"), std::strlen("1.75 0 -0.3\n"));
  EXPECT_LOAD_ERROR(dir.write("missing_line.ply", missing), "continues after the last element");
  EXPECT_LOAD_ERROR(dir.write("extra_line.ply", text + "3 0 1 2\n"),
                    "continues after the last element");
  EXPECT_NO_THROW(oc::load_mesh(dir.write("trailing_space.ply", text + "\n \t\r\n")));
  EXPECT_LOAD_ERROR(dir.write("no_body.ply", text.substr(0, text.find("end_header") + 11)),
                    "truncated ascii data", "4 'vertex' elements", "file is too short");
  EXPECT_LOAD_ERROR(dir.write_gz("no_body.ply.gz", text.substr(0, text.find("end_header") + 11)),
                    "truncated ascii data: vertex 0 of 4");
}

TEST(MeshLoadErrors, BadAsciiValues) {
  TempDir dir;
  std::string text = kTetraAscii;
  std::string bad = text;
  bad.replace(bad.find("1.75"), 4, "1.7x");
  EXPECT_LOAD_ERROR(dir.write("badnum.ply", bad), "bad ascii number '1.7x'", "vertex 1");
  bad = text;
  bad.replace(bad.find("3 0 1 3"), 7, "3 0 1.5 3");
  EXPECT_LOAD_ERROR(dir.write("badidx.ply", bad), "bad ascii integer '1.5'", "face 1");
}

TEST(MeshLoadErrors, NonFiniteCoordinates) {
  TempDir dir;
  std::string text = kTetraAscii;
  for (const char* v : {"nan", "-inf", "inf", "1e50"}) {
    SCOPED_TRACE(v);
    std::string bad = text;
    bad.replace(bad.find("0.001"), 5, v);
    EXPECT_LOAD_ERROR(dir.write("nan.ply", bad), "vertex 2", "non-finite");
  }
  for (Fmt f : {Fmt::kLittle, Fmt::kBig}) {
    Body b(f);
    b.put("float", 0).put("float", 0).put("float", 0).end();
    b.put("float", 1).put("float", std::numeric_limits<double>::infinity()).put("float", 0).end();
    b.put("float", 0).put("float", 1).put("float", std::nan("")).end();
    b.put("float", 0).put("float", 0).put("float", 1).end();
    EXPECT_LOAD_ERROR(dir.write("inf.ply", tetra_header(f) + b.str() + tetra_face_body(f)),
                      "vertex 1", "non-finite");
  }
  EXPECT_LOAD_ERROR(dir.write("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"), "vertex 2",
                    "non-finite");
  EXPECT_LOAD_ERROR(dir.write("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 -inf\nf 1 2 3\n"), "vertex 3",
                    "non-finite");
  EXPECT_LOAD_ERROR(dir.write("big.obj", "v 0 0 0\nv 1 0 0\nv 0 1 1e39\nf 1 2 3\n"), "vertex 3",
                    "float range");
  EXPECT_LOAD_ERROR(dir.write("word.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n"), "vertex 2",
                    "bad coordinate 'zero'");
  EXPECT_LOAD_ERROR(dir.write("short.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), "vertex 2",
                    "fewer than 3");
}

TEST(MeshLoadErrors, OutOfRangeIndex) {
  TempDir dir;
  for (Fmt f : kAllFormats) {
    SCOPED_TRACE(format_name(f));
    Body b(f);
    b.list("uchar", "int", {0, 2, 1}).end().list("uchar", "int", {0, 4, 3}).end();
    b.list("uchar", "int", {0, 3, 2}).end().list("uchar", "int", {1, 2, 3}).end();
    EXPECT_LOAD_ERROR(dir.write("range.ply", tetra_header(f) + tetra_vertex_body(f) + b.str()),
                      "face 1", "vertex index 4 out of range", "4 vertices");
  }
  EXPECT_LOAD_ERROR(dir.write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 9\n"),
                    "face 1", "vertex index 9 out of range");
}

TEST(MeshLoadErrors, NegativeIndex) {
  TempDir dir;
  for (Fmt f : kAllFormats) {
    SCOPED_TRACE(format_name(f));
    Body b(f);
    b.list("uchar", "int", {0, 2, 1}).end().list("uchar", "int", {0, 1, 3}).end();
    b.list("uchar", "int", {0, -1, 2}).end().list("uchar", "int", {1, 2, 3}).end();
    EXPECT_LOAD_ERROR(dir.write("neg.ply", tetra_header(f) + tetra_vertex_body(f) + b.str()),
                      "face 2", "negative vertex index -1");
  }
  // A negative list count in a signed count type.
  Body b(Fmt::kLittle);
  b.put("char", -3).put("int", 0).put("int", 1).put("int", 2).end();
  const std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list char int vertex_indices\nend_header\n";
  EXPECT_LOAD_ERROR(dir.write("negcount.ply", h + tetra_vertex_body(Fmt::kLittle) + b.str()),
                    "face 0", "negative list count -3");
  // OBJ: a relative index pointing before the first vertex.
  EXPECT_LOAD_ERROR(dir.write("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -5 1 2\n"), "face 0",
                    "negative");
  // OBJ: index 0 does not exist (indices are 1-based).
  EXPECT_LOAD_ERROR(dir.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "face 0",
                    "vertex index 0");
}

TEST(MeshLoadErrors, NoFaces) {
  TempDir dir;
  EXPECT_LOAD_ERROR(dir.write("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "no faces");
  EXPECT_LOAD_ERROR(dir.write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nf 1 2\n"),
                    "no faces");
  for (Fmt f : kAllFormats) {
    SCOPED_TRACE(format_name(f));
    std::string h = tetra_header(f);
    h.replace(h.find("element face 4"), 14, "element face 0");
    EXPECT_LOAD_ERROR(dir.write("nofaces.ply", h + tetra_vertex_body(f)), "no faces");
    // A point cloud: no face element at all.
    const std::string cloud = std::string("ply\nformat ") + format_name(f) +
                              " 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                              "property float z\nend_header\n" +
                              tetra_vertex_body(f);
    EXPECT_LOAD_ERROR(dir.write("cloud.ply", cloud), "no 'face' element");
    // Faces that are all degenerate leave no triangles.
    Body b(f);
    for (int i = 0; i < 4; ++i) b.list("uchar", "int", {1, 1, 2}).end();
    EXPECT_LOAD_ERROR(dir.write("degenerate.ply", tetra_header(f) + tetra_vertex_body(f) + b.str()),
                      "no triangles");
  }
}

TEST(MeshLoadErrors, UnknownExtension) {
  TempDir dir;
  for (const char* name : {"mesh.stl", "mesh.ply.zip", "mesh", "mesh.gz", "obj", "mesh.plygz"}) {
    SCOPED_TRACE(name);
    EXPECT_LOAD_ERROR(dir.write(name, kTetraAscii), "unsupported model format",
                      ".obj, .ply, .ply.gz");
  }
}

TEST(MeshLoadErrors, BadHeaders) {
  TempDir dir;
  const std::string t = kTetraAscii;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = t;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_LOAD_ERROR(dir.write("fmt.ply", with("format ascii", "format binary_middle_endian")),
                    "unknown PLY format 'binary_middle_endian'");
  EXPECT_LOAD_ERROR(dir.write("nofmt.ply", with("format ascii 1.0\n", "")), "no 'format' line");
  EXPECT_LOAD_ERROR(dir.write("type.ply", with("property float y", "property float128 y")),
                    "unknown PLY property type 'float128'");
  EXPECT_LOAD_ERROR(dir.write("ltype.ply", with("list uchar int", "list uchar long")),
                    "unknown PLY property type 'long'");
  EXPECT_LOAD_ERROR(dir.write("ctype.ply", with("list uchar int", "list float int")),
                    "non-integer count type");
  EXPECT_LOAD_ERROR(dir.write("itype.ply", with("list uchar int", "list uchar float")),
                    "non-integer index type");
  EXPECT_LOAD_ERROR(dir.write("noy.ply", with("property float y", "property float w")),
                    "vertex element lacks property 'y'");
  EXPECT_LOAD_ERROR(dir.write("nolist.ply", with("vertex_indices", "corners")),
                    "face element lacks a 'vertex_indices'");
  EXPECT_LOAD_ERROR(dir.write("scalar.ply", with("property list uchar int vertex_indices",
                                                 "property int vertex_indices")),
                    "'vertex_indices' is not a list");
  EXPECT_LOAD_ERROR(dir.write("novertex.ply", with("element vertex 4", "element point 4")),
                    "no 'vertex' element");
  EXPECT_LOAD_ERROR(dir.write("noend.ply", t.substr(0, t.find("end_header"))), "end_header");
  EXPECT_LOAD_ERROR(dir.write("keyword.ply", with("comment tetrahedron", "colour blue")),
                    "unexpected line 'colour blue'");
  EXPECT_LOAD_ERROR(dir.write("prop.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n"),
                    "property before any element");
  EXPECT_LOAD_ERROR(dir.write("count.ply", with("element vertex 4", "element vertex -4")),
                    "invalid count '-4'");
  EXPECT_LOAD_ERROR(dir.write("count2.ply", with("element vertex 4", "element vertex 4x")),
                    "invalid count '4x'");
  EXPECT_LOAD_ERROR(
      dir.write("count3.ply", with("element vertex 4", "element vertex 99999999999999999999999")),
      "too large");
  EXPECT_LOAD_ERROR(dir.write("count4.ply", with("element vertex 4", "element vertex 5000000000")),
                    "too many vertices");
  EXPECT_LOAD_ERROR(dir.write("longline.ply", "ply\ncomment " + std::string(100000, 'a') + "\n"),
                    "header line longer than 64 KiB");
}

// Counts far beyond the data must fail at once, without allocating or looping over the count.
TEST(MeshLoadErrors, HugeCountsTinyBodyFailFast) {
  TempDir dir;
  const auto start = std::chrono::steady_clock::now();
  for (Fmt f : kAllFormats) {
    SCOPED_TRACE(format_name(f));
    std::string h = tetra_header(f);
    h.replace(h.find("element vertex 4"), 16, "element vertex 2000000000");
    const std::string body = tetra_vertex_body(f) + tetra_face_body(f);
    EXPECT_LOAD_ERROR(dir.write("huge.ply", h + body), "2000000000 'vertex' elements",
                      "file is too short");
    EXPECT_LOAD_ERROR(dir.write_gz("huge.ply.gz", h + body), "2000000000 'vertex' elements",
                      "more than the compressed file can hold");
    // count * bytes-per-vertex overflows 64 bits.
    std::string h2 = tetra_header(f);
    h2.replace(h2.find("element face 4"), 14, "element face 18446744073709551615");
    EXPECT_LOAD_ERROR(dir.write("overflow.ply", h2 + body), "18446744073709551615 'face' elements",
                      "more data than any file can hold");
  }
  for (Fmt f : {Fmt::kLittle, Fmt::kBig}) {
    SCOPED_TRACE(format_name(f));
    // A plausible count in the header, but one list claims 4 billion indices.
    Body b(f);
    b.put("uint", 4000000000.0).put("int", 0).put("int", 1).put("int", 2).end();
    std::string h = tetra_header(f);
    h.replace(h.find("element face 4"), 14, "element face 1");
    h.replace(h.find("list uchar int"), 14, "list uint int");
    EXPECT_LOAD_ERROR(dir.write("hugelist.ply", h + tetra_vertex_body(f) + b.str()),
                      "truncated binary data: face 0 of 1");
  }
  std::string t = kTetraAscii;
  t.replace(t.find("3 1 2 3"), 7, "4000000000 1 2 3");
  EXPECT_LOAD_ERROR(dir.write("hugelist_ascii.ply", t), "truncated ascii data: face 3 of 4");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 2.0);
}

// A gzip header makes the count bound loose (1000x); within it, allocation is still capped and
// the truncation is found at the end of the real data.
TEST(MeshLoadErrors, PlausibleCountInGzipStillTruncates) {
  TempDir dir;
  std::string h = tetra_header(Fmt::kLittle);
  h.replace(h.find("element vertex 4"), 16, "element vertex 5000");
  EXPECT_LOAD_ERROR(dir.write_gz("short.ply.gz", h + tetra_vertex_body(Fmt::kLittle)),
                    "truncated binary data: vertex 4 of 5000");
}

// ---- validate_mesh on meshes built by hand ----------------------------------------------------

std::string validate_error(const oc::Mesh& m) {
  try {
    oc::validate_mesh(m);
  } catch (const oc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(MeshValidate, AcceptsAndRejects) {
  oc::Mesh m;
  m.source = "hand.mesh";
  m.positions = kTetraPositions;
  m.triangles = kTetraTriangles;
  EXPECT_NO_THROW(oc::validate_mesh(m));
  m.triangles.push_back({1, 1, 2});  // degenerate triangles are allowed in a mesh
  EXPECT_NO_THROW(oc::validate_mesh(m));

  oc::Mesh bad = m;
  bad.positions[3].y = std::numeric_limits<float>::quiet_NaN();
  std::string msg = validate_error(bad);
  EXPECT_TRUE(contains(msg, "hand.mesh") && contains(msg, "vertex 3") &&
              contains(msg, "non-finite"))
      << msg;

  bad = m;
  bad.positions[0].x = -std::numeric_limits<float>::infinity();
  msg = validate_error(bad);
  EXPECT_TRUE(contains(msg, "vertex 0") && contains(msg, "non-finite")) << msg;

  bad = m;
  bad.triangles[2][1] = 4;
  msg = validate_error(bad);
  EXPECT_TRUE(contains(msg, "triangle 2") && contains(msg, "vertex 4") &&
              contains(msg, "out of range"))
      << msg;

  bad = m;
  bad.triangles.clear();
  msg = validate_error(bad);
  EXPECT_TRUE(contains(msg, "hand.mesh") && contains(msg, "no triangles")) << msg;

  bad = oc::Mesh();
  msg = validate_error(bad);
  EXPECT_TRUE(contains(msg, "no triangles")) << msg;
}

// ---- the Stanford dragon (scripts/fetch-assets.sh; not committed) -----------------------------

TEST(MeshLoadPly, StanfordDragonIfFetched) {
  struct Expect {
    const char* file;
    size_t vertices, faces, triangles;
  };
  // All faces are triangles with three distinct vertices, so none is dropped: triangles == faces.
  const Expect dragons[] = {
      {"dragon_vrip.ply.gz", 437645, 871414, 871414},
      {"dragon_vrip_res2.ply.gz", 100250, 202520, 202520},
      {"dragon_vrip_res3.ply.gz", 22998, 47794, 47794},
      {"dragon_vrip_res4.ply.gz", 5205, 11102, 11102},
  };
  size_t found = 0;
  for (const Expect& d : dragons) {
    const std::string path = std::string(OC_ASSET_DIR) + "/" + d.file;
    if (!fs::exists(path)) continue;
    ++found;
    SCOPED_TRACE(d.file);
    const auto start = std::chrono::steady_clock::now();
    const oc::Mesh m = oc::load_mesh(path);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(m.positions.size(), d.vertices);
    EXPECT_EQ(m.triangles.size(), d.triangles);
    EXPECT_LT(seconds, 10.0);
    std::printf("[ info     ] %s: %zu vertices, %zu triangles (%zu faces) in %.3f s\n", d.file,
                m.positions.size(), m.triangles.size(), d.faces, seconds);
  }
  if (found == 0) GTEST_SKIP() << "dragon files not present; run scripts/fetch-assets.sh";
}

// ---- reliability (issue 10): hostile inputs refused at once, bounded, never misread ----------

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(MeshLoadReliability, FifoAndDevicesRefusedWithoutBlocking) {
  TempDir dir;
  const std::string fifo = dir.path("pipe.obj");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_LOAD_ERROR(fifo, "FIFO", "not a regular file");
  const std::string fifo_ply = dir.path("pipe.ply.gz");
  ASSERT_EQ(mkfifo(fifo_ply.c_str(), 0600), 0);
  EXPECT_LOAD_ERROR(fifo_ply, "FIFO");
  // /dev/zero and /dev/urandom named like models: refused, not read endlessly.
  fs::create_symlink("/dev/zero", dir.path("x.obj"));
  EXPECT_LOAD_ERROR(dir.path("x.obj"), "character device", "not a regular file");
  fs::create_symlink("/dev/urandom", dir.path("x.ply"));
  EXPECT_LOAD_ERROR(dir.path("x.ply"), "character device");
  EXPECT_LT(seconds_since(t0), 1.0);
}

TEST(MeshLoadReliability, ObjIndicesNeverWrap) {
  TempDir dir;
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  // 4294967295 used to be read as -1 (the last vertex), 4294967299 as 3.
  EXPECT_LOAD_ERROR(dir.write("wrap1.obj", v + "f 1 2 4294967295\n"), "face 0", "4294967295",
                    "out of range");
  EXPECT_LOAD_ERROR(dir.write("wrap2.obj", v + "f 1 2 4294967299\n"), "face 0", "4294967299",
                    "out of range");
  EXPECT_LOAD_ERROR(dir.write("wrap3.obj", v + "f 1 2 18446744073709551619/1/1\n"), "face 0",
                    "out of range");
  EXPECT_LOAD_ERROR(dir.write("wrap4.obj", v + "f 1 2 -4294967297\n"), "face 0", "negative");
  EXPECT_LOAD_ERROR(dir.write("word.obj", v + "f 1 2 x3\n"), "face 0", "bad vertex index 'x3'");
  EXPECT_LOAD_ERROR(dir.write("frac.obj", v + "f 1 2 3.5\n"), "face 0", "bad vertex index");
  // In range: a forward reference to a vertex defined later is still accepted.
  const oc::Mesh m = oc::load_mesh(dir.write("fwd.obj", "f 1 2 3\n" + v));
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}}));
}

TEST(MeshLoadReliability, Utf8BomSkipped) {
  TempDir dir;
  const std::string body = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n";
  const oc::Mesh plain = oc::load_mesh(dir.write("plain.obj", body));
  const oc::Mesh bom = oc::load_mesh(dir.write("bom.obj", "\xEF\xBB\xBF" + body));
  EXPECT_EQ(bom.positions.size(), 4u);
  EXPECT_EQ(bom.triangles, plain.triangles);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(bom.positions[i].x, plain.positions[i].x);
  // The bundled bunny with a BOM: the same mesh (it used to lose its first vertex).
  const std::string bunny = read_bytes(std::string(OC_ASSET_DIR) + "/bunny.obj");
  const oc::Mesh a = oc::load_mesh(std::string(OC_ASSET_DIR) + "/bunny.obj");
  const oc::Mesh b = oc::load_mesh(dir.write("bunny_bom.obj", "\xEF\xBB\xBF" + bunny));
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.positions.size(), b.positions.size());
}

TEST(MeshLoadReliability, PlyFormatVersion) {
  TempDir dir;
  std::string t = kTetraAscii;
  t.replace(t.find("ascii 1.0"), 9, "ascii 2.0");
  EXPECT_LOAD_ERROR(dir.write("v2.ply", t), "unsupported PLY format version '2.0'");
  std::string none = kTetraAscii;
  none.replace(none.find("ascii 1.0"), 9, "ascii");
  EXPECT_LOAD_ERROR(dir.write("noversion.ply", none), "format version");
}

TEST(MeshLoadReliability, BillionIndexFaceFailsFastInConstantMemory) {
  TempDir dir;
  const std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  std::string body(36, '\0');
  const uint32_t count = 1000000000u;
  body.append(reinterpret_cast<const char*>(&count), 4);
  body.append(4000, '\0');
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_LOAD_ERROR(dir.write("billion.ply", h + body), "face 0 of 1", "1000000000");
  // The same inside a gzip stream whose zeros would inflate to 4 GB.
  EXPECT_LOAD_ERROR(dir.write_gz("billion.ply.gz", h + body), "face 0 of 1", "1000000000");
  std::string ascii = kTetraAscii;
  ascii += "1000000000 0 1 2 3 0 1 2 3\n";
  ascii.replace(ascii.find("element face 4"), 14, "element face 5");
  EXPECT_LOAD_ERROR(dir.write("billion_ascii.ply", ascii), "face 4 of 5", "1000000000");
  EXPECT_LT(seconds_since(t0), 1.0);
  // A genuine polygon of 200000 indices is fanned (no per-polygon buffer): 199998 triangles.
  std::string big =
      "ply\nformat ascii 1.0\nelement vertex 200000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list int int vertex_indices\nend_header\n";
  for (int i = 0; i < 200000; ++i) big += std::to_string(i) + " " + std::to_string(i % 7) + " 0\n";
  big += "200000";
  for (int i = 0; i < 200000; ++i) big += " " + std::to_string(i);
  big += "\n";
  const oc::Mesh m = oc::load_mesh(dir.write("bigpoly.ply", big));
  EXPECT_EQ(m.triangles.size(), 199998u);
  EXPECT_EQ(m.triangles.back(), (Tri{0, 199998, 199999}));
}

TEST(MeshLoadReliability, GzipBombRefused) {
  TempDir dir;
  // 64 MiB of zeros (about 64 KiB compressed) behind a header that declares them as vertices.
  const uint64_t n = 64u << 20;
  const std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                        std::to_string(n / 12) +
                        "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
                        "property list uchar int vertex_indices\nend_header\n";
  const std::string bomb = h + std::string(n, '\0');
  const std::string path = dir.write_gz("bomb.ply.gz", bomb);
  ASSERT_LT(fs::file_size(path), n / 200);
  // Timed: the two refusals only, not the test's own compression of the files (which took over
  // 3 s on a loaded 2-core machine and made this flaky).
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_LOAD_ERROR(path, "100:1");
  double refusal_seconds = seconds_since(t0);
  // An unused element hiding the same zeros: the header claims little, the inflation is
  // stopped while reading.
  const std::string hidden =
      "ply\nformat binary_little_endian 1.0\nelement pad 1\nproperty list uint uchar data\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  std::string body;
  const uint32_t pad = uint32_t(n);
  body.append(reinterpret_cast<const char*>(&pad), 4);
  body.append(n, '\0');
  const std::string hidden_path = dir.write_gz("hidden.ply.gz", hidden + body);
  t0 = std::chrono::steady_clock::now();
  EXPECT_LOAD_ERROR(hidden_path, "pad 0 of 1", "67108864", "more than the");
  refusal_seconds += seconds_since(t0);
  EXPECT_LT(refusal_seconds, 3.0);
}

TEST(MeshLoadReliability, MemoryBudget) {
  TempDir dir;
  const oc::ReadLimits tight = oc::read_limits_for_budget(0.01);  // 10485 bytes
  // The tetrahedron (48 + 48 bytes) fits.
  EXPECT_EQ(oc::load_mesh(dir.write("tetra.ply", kTetraAscii), tight).triangles.size(), 4u);
  // A header declaring 1000 vertices is refused before its body is read.
  std::string many = kTetraAscii;
  many.replace(many.find("element vertex 4"), 16, "element vertex 1000");
  for (int i = 0; i < 996; ++i) many += "0 0 0\n";
  EXPECT_LOAD_ERROR_WITHIN(tight, dir.write("many.ply", many), "the mesh its header declares",
                           "1000 vertices", "over the memory budget", "--max-memory-mb");
  // OBJ: refused as the vertices arrive.
  std::string obj;
  for (int i = 0; i < 1000; ++i) obj += "v " + std::to_string(i) + " 0 0\n";
  obj += "f 1 2 3\n";
  EXPECT_LOAD_ERROR_WITHIN(tight, dir.write("many.obj", obj), "over the memory budget");
  // The read budget: a file larger than the budget is not read to its end.
  std::string comments(20000, '#');
  comments += "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_LOAD_ERROR_WITHIN(tight, dir.write("long.obj", comments), "larger than the memory budget");
  EXPECT_EQ(oc::load_mesh(dir.path("long.obj")).triangles.size(), 1u);
}

}  // namespace
