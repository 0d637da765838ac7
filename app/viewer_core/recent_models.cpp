#include "app/viewer_core/recent_models.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "app/atomic_file.h"

namespace oc {

RecentModels::RecentModels(std::string file) : file_(std::move(file)) {
  if (file_.empty()) return;
  std::ifstream in(file_);
  std::string line;
  while (paths_.size() < kMax && std::getline(in, line))
    if (!line.empty() && std::find(paths_.begin(), paths_.end(), line) == paths_.end())
      paths_.push_back(line);
}

std::string RecentModels::default_file() {
  namespace fs = std::filesystem;
  const char* state = std::getenv("XDG_STATE_HOME");
  if (state && state[0] == '/') return (fs::path(state) / "octocloud" / "recent-models").string();
  const char* home = std::getenv("HOME");
  if (home && home[0] == '/')
    return (fs::path(home) / ".local" / "state" / "octocloud" / "recent-models").string();
  return "";
}

std::string RecentModels::add(const std::string& path_in) {
  if (path_in.empty()) return "";
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::absolute(path_in, ec);
  const std::string path = ec ? path_in : abs.lexically_normal().string();
  if (path.find('\n') != std::string::npos) return "";  // one path a line: not kept
  paths_.erase(std::remove(paths_.begin(), paths_.end(), path), paths_.end());
  paths_.insert(paths_.begin(), path);
  if (paths_.size() > kMax) paths_.resize(kMax);
  if (file_.empty()) return "";
  try {
    std::filesystem::create_directories(std::filesystem::path(file_).parent_path(), ec);
    std::string text;
    for (const std::string& p : paths_) text += p + "\n";
    write_file_atomic(file_, text.data(), text.size());
  } catch (const std::exception& e) {
    return std::string("recent models not saved: ") + e.what();
  }
  return "";
}

}  // namespace oc
