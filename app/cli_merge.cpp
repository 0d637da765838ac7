// `octocloud merge --out X parts...`: the parts of one render (app/render_part.h) into the
// image a single run gives. Each part covers a band of rows times a range of samples; together
// they must cover every row of one band (the whole image, or e.g. one tile from its sample
// ranges) with the same samples exactly once. A row that one part covers is
// copied bit for bit; a row that several sample ranges cover is their mean weighted by samples
// (double sums, one rounding to float).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "app/atomic_file.h"
#include "app/cli.h"
#include "app/image_io.h"
#include "app/render_part.h"
#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

namespace {

struct Part {
  std::string path;
  PartInfo info;
};

std::string describe(const Part& p) {
  std::ostringstream s;
  s << printable_path(p.path) << " (rows " << p.info.row_begin << ".."
    << p.info.row_begin + p.info.rows - 1 << ", samples " << p.info.spp_begin << ".."
    << int64_t(p.info.spp_end) - 1 << ")";
  return s.str();
}

// Every part against the first: the same image and the same render inputs.
void check_same_render(const std::vector<Part>& parts) {
  const Part& a = parts.front();
  for (const Part& b : parts) {
    if (b.info.width != a.info.width || b.info.height != a.info.height)
      throw Error("cannot merge: " + printable_path(b.path) + " is a part of a " +
                  std::to_string(b.info.width) + "x" + std::to_string(b.info.height) + " image, " +
                  printable_path(a.path) + " of a " + std::to_string(a.info.width) + "x" +
                  std::to_string(a.info.height) + " one");
    const std::string d = first_difference(a.info.render, b.info.render);
    if (!d.empty()) {
      std::string hint;
      if (d.rfind("scene.light_estimator", 0) == 0)
        hint =
            " (the automatic choice follows --spp: give every part the same --spp, or "
            "--light-cache on|off)";
      throw Error("cannot merge: " + printable_path(b.path) + " and " + printable_path(a.path) +
                  " are parts of different renders: render." + d + hint);
    }
  }
}

// The parts must tile rows [row_begin, row_end) x samples [begin, end) without overlap or gap.
void check_coverage(const std::vector<Part>& parts, int row_begin, int row_end, uint32_t begin,
                    uint32_t end) {
  for (size_t i = 0; i < parts.size(); ++i) {
    const PartInfo& p = parts[i].info;
    if (p.spp_end == p.spp_begin)
      throw Error("cannot merge: " + printable_path(parts[i].path) +
                  " holds no samples (interrupted before its first pass)");
    for (size_t k = i + 1; k < parts.size(); ++k) {
      const PartInfo& q = parts[k].info;
      const bool rows = p.row_begin < q.row_begin + q.rows && q.row_begin < p.row_begin + p.rows;
      const bool samples = p.spp_begin < q.spp_end && q.spp_begin < p.spp_end;
      if (rows && samples)
        throw Error("cannot merge: " + describe(parts[i]) + " and " + describe(parts[k]) +
                    " overlap (the same samples of the same rows twice)");
    }
  }
  const int height = parts.front().info.height;
  // With no overlap, a row has all the samples exactly when its parts' sample counts add up.
  std::vector<uint64_t> per_row(size_t(height) + 1, 0);
  for (const Part& p : parts) {
    per_row[size_t(p.info.row_begin)] += p.info.spp_end - p.info.spp_begin;
    per_row[size_t(p.info.row_begin + p.info.rows)] -= p.info.spp_end - p.info.spp_begin;
  }
  uint64_t have = 0;
  for (int y = 0; y < row_begin; ++y) have += per_row[size_t(y)];
  for (int y = row_begin; y < row_end; ++y) {
    have += per_row[size_t(y)];
    if (have == end - begin) continue;
    int last = y;  // the run of rows short of samples, for the message
    uint64_t run = have;
    while (last + 1 < row_end && run + per_row[size_t(last + 1)] != end - begin) {
      run += per_row[size_t(last + 1)];
      ++last;
    }
    std::ostringstream s;
    s << "cannot merge: rows " << y << ".." << last << " have " << have << " of the samples "
      << begin << ".." << end - 1 << " the parts cover elsewhere (a part is missing";
    for (const Part& p : parts)
      if (p.info.spp_asked_end > p.info.spp_end)
        s << "; " << printable_path(p.path) << " was interrupted at sample " << p.info.spp_end
          << " of " << p.info.spp_begin << ".." << p.info.spp_asked_end - 1;
    s << ")";
    throw Error(s.str());
  }
}

}  // namespace

int run_merge(const MergeFlags& f) {
  RemoveTemporariesOnSignal signals;  // an interrupted merge leaves no temporary behind
  if (f.parts.empty()) throw Error("merge needs part images");
  const double budget = memory_budget_flag(f.max_memory_mb, f.o_mm);  // refused before any reading
  const ImageFormat out_format = image_format_of(f.out);
  if (out_format == ImageFormat::Unknown)
    throw Error(printable_path(f.out) + ": unsupported image format (use .pfm or .png)");
  check_writable(f.out);
  if (is_linear_image(out_format)) check_writable(part_info_path(f.out));

  std::vector<Part> parts;
  for (const std::string& path : f.parts) {
    if (!is_linear_image(image_format_of(path)))
      throw Error(printable_path(path) +
                  ": a part must be a linear image as `render --tile/--spp-range` writes (.pfm)");
    parts.push_back(Part{path, read_part_info(part_info_path(path))});
  }
  for (size_t i = 0; i < parts.size(); ++i)
    for (size_t k = i + 1; k < parts.size(); ++k)
      if (parts[i].path == parts[k].path)
        throw Error("cannot merge: " + printable_path(parts[i].path) + " is named twice");
  check_same_render(parts);
  uint32_t begin = UINT32_MAX, end = 0;
  for (const Part& p : parts) {
    begin = std::min(begin, p.info.spp_begin);
    end = std::max(end, p.info.spp_end);
  }
  // The merged band: from the first part's first row to the last part's last (all rows when
  // the parts are the tiles of the whole image).
  int row_begin = parts.front().info.height, row_end = 0;
  for (const Part& p : parts) {
    row_begin = std::min(row_begin, p.info.row_begin);
    row_end = std::max(row_end, p.info.row_begin + p.info.rows);
  }
  if (!f.partial && (row_begin > 0 || row_end < parts.front().info.height))
    throw Error("cannot merge: the parts cover rows " + std::to_string(row_begin) + ".." +
                std::to_string(row_end - 1) + " of the image's " +
                std::to_string(parts.front().info.height) +
                " (a tile is missing; --partial merges a band of rows)");
  check_coverage(parts, row_begin, row_end, begin, end);

  // Every part's image against its description, from the headers alone, before anything is
  // allocated for the pixels (and again when read: the file may have changed since).
  auto check_size = [](const Part& p, int w, int h) {
    if (w != p.info.width || h != p.info.rows)
      throw Error("cannot merge: " + printable_path(p.path) + " is " + std::to_string(w) + "x" +
                  std::to_string(h) + ", its description says " + std::to_string(p.info.width) +
                  "x" + std::to_string(p.info.rows));
  };
  uint64_t largest_part = 0;
  for (const Part& p : parts) {
    int w = 0, h = 0;
    read_image_size(p.path, w, h);
    check_size(p, w, h);
    largest_part = std::max(largest_part, uint64_t(w) * uint64_t(h));
  }
  const int width = parts.front().info.width, height = row_end - row_begin;  // of the band
  // The memory budget: the merged band (a float and a double sum a channel), one part image at
  // a time, and the PNG's bytes.
  const uint64_t band = uint64_t(width) * uint64_t(height);
  const uint64_t need = band * 3 * (sizeof(float) + sizeof(double)) + band * 4 +
                        largest_part * 3 * sizeof(float) + uint64_t(height) * sizeof(int);
  if (double(need) > budget * 1048576.0)
    throw Error("cannot merge: the " + std::to_string(width) + "x" + std::to_string(height) +
                " image needs " + mib_text(double(need)) + ", over the memory budget of " +
                mib_text(budget * 1048576.0) + " (--max-memory-mb " +
                std::to_string(int64_t(std::ceil(double(need) / 1048576.0))) + " would fit)");
  const size_t row_floats = size_t(width) * 3;
  std::vector<float> out(row_floats * size_t(height), 0.0f);
  std::vector<double> sums(row_floats * size_t(height), 0.0);
  std::vector<int> parts_per_row(size_t(height), 0);
  for (const Part& p : parts)
    for (int y = 0; y < p.info.rows; ++y) ++parts_per_row[size_t(p.info.row_begin - row_begin + y)];
  double dropped = 0;
  for (const Part& p : parts) {
    int w = 0, h = 0;
    const std::vector<float> rgb = read_image(p.path, w, h);
    check_size(p, w, h);
    const double n = double(p.info.spp_end - p.info.spp_begin);
    for (int y = 0; y < h; ++y) {
      const size_t row = size_t(p.info.row_begin - row_begin + y);  // in the band
      const float* src = rgb.data() + size_t(y) * row_floats;
      if (parts_per_row[row] == 1) {  // the part's own bits
        std::copy(src, src + row_floats, out.begin() + long(row * row_floats));
      } else {
        double* s = sums.data() + row * row_floats;
        for (size_t k = 0; k < row_floats; ++k) s[k] += double(src[k]) * n;
      }
    }
    dropped += p.info.dropped_samples;
  }
  const double total = double(end - begin);
  for (size_t row = 0; row < size_t(height); ++row)
    if (parts_per_row[row] > 1)
      for (size_t k = 0; k < row_floats; ++k)
        out[row * row_floats + k] = float(sums[row * row_floats + k] / total);

  const PartInfo& first = parts.front().info;
  const nlohmann::json frame = first.render.value("frame", nlohmann::json::object());
  const Aov aov = parse_enum(kAovNames, frame.value("aov", std::string("beauty")), "aov");
  OutputGroup outputs;  // the image and its description together, or neither
  write_image(f.out, out, width, height, png_scale_for(aov, first.exposure, out));
  if (is_linear_image(out_format)) {  // the merged image is itself a part: it merges again
    PartInfo m = first;
    m.row_begin = row_begin;
    m.rows = height;
    // The tile the parts share (sample ranges of one tile), else the whole image's (0 of 1), else
    // none (-1 of 0: a band that is no single tile).
    bool one_tile = true;
    for (const Part& p : parts)
      one_tile = one_tile && p.info.tile_index == first.tile_index &&
                 p.info.tile_count == first.tile_count && p.info.row_begin == first.row_begin &&
                 p.info.rows == first.rows;
    if (!one_tile) {
      const bool whole = row_begin == 0 && row_end == first.height;
      m.tile_index = whole ? 0 : -1;
      m.tile_count = whole ? 1 : 0;
    }
    m.spp_begin = begin;
    m.spp_end = end;
    m.spp_asked_end = end;
    m.dropped_samples = dropped;
    for (const Part& p : parts)
      if (p.info.backend != m.backend) m.backend = "mixed";
    for (const Part& p : parts)
      if (p.info.device != m.device) m.device = "mixed";
    write_part_info(part_info_path(f.out), m);
  }
  outputs.commit();
  std::cerr << "merged " << parts.size() << " parts into " << width << "x" << height;
  if (height != parts.front().info.height)
    std::cerr << " (rows " << row_begin << ".." << row_end - 1 << " of "
              << parts.front().info.height << ")";
  std::cerr << " at " << end - begin << " spp (samples " << begin << ".." << end - 1 << ")\n";
  if (dropped > 0)
    std::cerr << "note: the parts dropped " << dropped
              << " NaN/inf samples; a pixel that lost samples is weighted by its part's sample "
                 "count, not by the samples it kept\n";
  std::cout << f.out << "\n";
  return 0;
}

}  // namespace oc
