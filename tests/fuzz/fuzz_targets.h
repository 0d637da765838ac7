// The fuzz targets' bodies, shared by the libFuzzer binaries (tests/fuzz/fuzz_*.cpp) and the
// unit test that replays every seed and every input that ever failed (FuzzRegressions). Each
// returns normally for accepted input and for a clean refusal (oc::Error); anything else (a
// crash, a sanitizer report, another exception) is a finding.
#pragma once

#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/render_job.h"
#include "base/check.h"
#include "mesh/mesh.h"
#include "tests/fuzz/fuzz_common.h"

namespace oc::fuzz {

inline int run_obj(const uint8_t* data, size_t size) {
  try {
    oc::Mesh m =
        oc::detail::load_obj(oc::fuzz::as_file(data, size, "fuzz.obj"), oc::fuzz::limits());
    oc::validate_mesh(m);
  } catch (const oc::Error&) {
  }
  return 0;
}

inline int run_ply(const uint8_t* data, size_t size) {
  try {
    oc::Mesh m =
        oc::detail::load_ply(oc::fuzz::as_file(data, size, "fuzz.ply"), oc::fuzz::limits());
    oc::validate_mesh(m);
  } catch (const oc::Error&) {
  }
  return 0;
}

// The first byte picks the mode: even, the rest of the input is gzip-compressed here first (so
// mutations reach the PLY parser behind zlib and the inflation limits); odd, the rest is taken as
// the compressed file itself (zlib's corrupt, truncated and concatenated streams).
inline int run_ply_gz(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool raw = data[0] & 1;
  ++data;
  --size;
  std::vector<uint8_t> gz;
  if (!raw) {
    z_stream z{};
    if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) return 0;
    gz.resize(deflateBound(&z, uLong(size)) + 32);
    z.next_in = const_cast<Bytef*>(data);
    z.avail_in = uInt(size);
    z.next_out = gz.data();
    z.avail_out = uInt(gz.size());
    const int rc = deflate(&z, Z_FINISH);
    gz.resize(gz.size() - z.avail_out);
    deflateEnd(&z);
    if (rc != Z_STREAM_END) return 0;
    data = gz.data();
    size = gz.size();
  }
  try {
    oc::Mesh m =
        oc::detail::load_ply(oc::fuzz::as_file(data, size, "fuzz.ply.gz"), oc::fuzz::limits());
    oc::validate_mesh(m);
  } catch (const oc::Error&) {
  }
  return 0;
}

inline int run_scene(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    oc::RenderJob job;
    oc::load_scene_text(text, "/fuzz/scenes/scene.json", job);
    oc::validate_job(job);
  } catch (const oc::Error&) {
  }
  return 0;
}

// `merge` over fuzzed parts. The input: one flag byte (bit 0: --partial), then up to three parts,
// each two chunks of [4-byte little-endian length][bytes]: the part's description (IMAGE.json)
// and its image (a PFM). They are written into a folder of this process's own and merged with a
// 64 MiB budget: every corrupt, lying or inconsistent part must be refused with oc::Error.
inline int run_part(const uint8_t* data, size_t size) {
  struct Folder {  // removed when the process ends
    std::string path;
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder{[] {
    const char* t = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(t && *t ? t : "/tmp") /
                              ("oc-fuzz-part-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }()};
  const std::string& dir = folder.path;
  if (size == 0) return 0;
  const bool partial = data[0] & 1;
  size_t at = 1;
  auto chunk = [&](std::string& out) {
    if (size - at < 4) return false;
    uint32_t n = uint32_t(data[at]) | uint32_t(data[at + 1]) << 8 | uint32_t(data[at + 2]) << 16 |
                 uint32_t(data[at + 3]) << 24;
    at += 4;
    n = uint32_t(std::min<size_t>(n, size - at));
    out.assign(reinterpret_cast<const char*>(data + at), n);
    at += n;
    return true;
  };
  oc::MergeFlags f;
  f.out = dir + "/merged.pfm";
  f.partial = partial;
  f.max_memory_mb = 64;
  for (int k = 0; k < 3; ++k) {
    std::string info, image;
    if (!chunk(info) || !chunk(image)) break;
    const std::string path = dir + "/part" + std::to_string(k) + ".pfm";
    for (const auto& [name, bytes] : {std::pair{path + ".json", &info}, std::pair{path, &image}}) {
      FILE* out = std::fopen(name.c_str(), "wb");
      if (!out) std::abort();
      if (!bytes->empty() && std::fwrite(bytes->data(), 1, bytes->size(), out) != bytes->size())
        std::abort();
      std::fclose(out);
    }
    f.parts.push_back(path);
  }
  // merge's own lines (and the merged path) are not the fuzzer's business.
  std::ostringstream sink;
  std::streambuf* const old_out = std::cout.rdbuf(sink.rdbuf());
  std::streambuf* const old_err = std::cerr.rdbuf(sink.rdbuf());
  try {
    oc::run_merge(f);
  } catch (const oc::Error&) {
  }
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  return 0;
}

}  // namespace oc::fuzz
