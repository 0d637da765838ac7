// The last few models opened in the viewer (File section), most recent first, without
// duplicates. Kept in a small text file (one absolute path a line) under $XDG_STATE_HOME/octocloud
// or ~/.local/state/octocloud, so the list survives a restart; without a writable place it stays
// in memory. GL-free, UI thread only.
#pragma once

#include <string>
#include <vector>

namespace oc {

class RecentModels {
 public:
  static constexpr size_t kMax = 8;
  // file: where the list is kept ("" keeps it in memory only). Reads what is there; a missing
  // or unreadable file is an empty list.
  explicit RecentModels(std::string file);
  // $XDG_STATE_HOME/octocloud/recent-models, else $HOME/.local/state/octocloud/recent-models,
  // else "" (no place).
  static std::string default_file();

  // Puts path (made absolute) first; writes the file. A failed write keeps the list in memory
  // and is returned as a message ("" when written or nothing to write).
  std::string add(const std::string& path);
  const std::vector<std::string>& paths() const { return paths_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> paths_;
};

}  // namespace oc
