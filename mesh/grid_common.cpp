// The checks both volume readers share (mesh/density_grid.h).
#include <cmath>
#include <sstream>

#include "base/check.h"
#include "mesh/density_grid.h"

namespace oc::detail {

size_t choose_grid(const std::string& path, const std::vector<std::string>& floats,
                   const std::vector<std::pair<std::string, std::string>>& all,
                   const GridSelection& select) {
  auto listing = [&] {
    std::ostringstream s;
    for (size_t i = 0; i < all.size(); ++i)
      s << (i ? ", " : "") << "'" << excerpt(all[i].first, 64) << "' (" << all[i].second << ")";
    return s.str();
  };
  if (all.empty()) throw Error(path + ": the file holds no grids");
  const std::string want = select.name.empty() ? "density" : select.name;
  for (size_t i = 0; i < floats.size(); ++i)
    if (floats[i] == want) return i;
  for (const auto& g : all)
    if (g.first == want)
      throw Error(path + ": grid '" + excerpt(want, 64) + "' holds " + g.second +
                  " values, not float densities (grids: " + listing() + ")");
  if (!select.name.empty())
    throw Error(path + ": no grid named '" + excerpt(want, 64) + "' (grids: " + listing() + ")");
  if (floats.size() == 1) return 0;
  if (floats.empty())
    throw Error(path + ": no float grid to render as a density (grids: " + listing() + ")");
  throw Error(path + ": no grid named 'density' and " + std::to_string(floats.size()) +
              " float grids: pick one with --grid NAME (grids: " + listing() + ")");
}

double uniform_voxel_size(const std::string& path, const double m[3][3]) {
  const double s = m[0][0];
  bool ok = std::isfinite(s) && s > 0.0;
  for (int i = 0; i < 3 && ok; ++i)
    for (int j = 0; j < 3 && ok; ++j) {
      const double want = i == j ? s : 0.0;
      // A uniform scale written in doubles reads back exactly; allow only rounding noise.
      if (!(std::fabs(m[i][j] - want) <= 1e-12 * s)) ok = false;
    }
  if (!ok) {
    std::ostringstream t;
    t.precision(6);
    t << path << ": the grid's transform is not a uniform positive scale and a translation "
      << "(linear part [" << m[0][0] << " " << m[0][1] << " " << m[0][2] << "; " << m[1][0] << " "
      << m[1][1] << " " << m[1][2] << "; " << m[2][0] << " " << m[2][1] << " " << m[2][2]
      << "]): rotated, sheared, mirrored or non-uniformly scaled grids are not supported; "
      << "resample it to an axis-aligned grid first";
    throw Error(t.str());
  }
  return s;
}

void check_density_value(const std::string& path, const std::string& grid, float v, int32_t i,
                         int32_t j, int32_t k) {
  if (std::isfinite(v) && v >= 0.0f) return;
  std::ostringstream s;
  s << path << ": grid '" << excerpt(grid, 64) << "' has a density of " << v << " at voxel (" << i
    << ", " << j << ", " << k << "): densities must be finite and not negative";
  throw Error(s.str());
}

void check_grid_budget(const std::string& path, const std::string& grid, uint64_t voxels,
                       const ReadLimits& limits) {
  const double bytes = double(density_grid_bytes(1)) * double(voxels);
  if (bytes <= double(limits.max_mesh_bytes)) return;
  std::ostringstream s;
  s << path << ": grid '" << excerpt(grid, 64) << "' has " << voxels << " active voxels, "
    << mib_text(bytes) << " to load, over the memory budget of "
    << mib_text(double(limits.max_mesh_bytes));
  if (limits.budget_mb > 0)
    s << " (--max-memory-mb " << limits.budget_mb << "; it needs at least --max-memory-mb "
      << uint64_t(std::ceil(bytes / 1048576.0)) << ")";
  throw Error(s.str());
}

}  // namespace oc::detail
