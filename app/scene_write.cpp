// The scene file writer beside the reader (app/scene_io.cpp): what the viewer hands to a batch
// render. Every unit is the reader's: world units (normalised model frame), degrees for the fov.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/render_job.h"
#include "app/settings_json.h"
#include "mesh/mesh.h"

namespace oc {

namespace {

using nlohmann::json;

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string scene_json(const RenderJob& job) {
  json j = job_fields_json(job);  // every row of the field tables (app/job_fields.h)
  if (!job.model.empty())
    j["model"] = std::filesystem::absolute(job.model).lexically_normal().string();
  if (!job.build.grid_name.empty()) j["grid"] = job.build.grid_name;
  // A volume built at its grid's voxel size: no resolution, so that reading it back does the same.
  if (job.build.resolution_from_grid && is_volume_path(job.model)) j.erase("resolution");
  return j.dump(2) + "\n";
}

std::string render_command(const std::string& exe, const std::string& scene_path, uint32_t spp,
                           const std::string& out) {
  return quoted(exe) + " render --scene " + quoted(scene_path) + " --spp " + std::to_string(spp) +
         " --out " + quoted(out);
}

}  // namespace oc
