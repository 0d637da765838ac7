#include "app/temporary_folder.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

TemporaryFolder::TemporaryFolder(const std::string& stem) {
  std::error_code ec;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  if (ec) throw Error("no temporary folder ($TMPDIR or /tmp) for " + stem + ": " + ec.message());
  std::string t = (tmp / (stem + "-XXXXXX")).string();
  if (!mkdtemp(t.data()))
    throw Error("cannot create a temporary folder " + printable_path(t) + ": " +
                std::strerror(errno));
  path_ = t;
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace oc
