#include "mesh/input_limits.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "base/check.h"

namespace oc {

double default_max_memory_mb() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  double bytes = pages > 0 && page > 0 ? double(pages) * double(page) : 8.0 * 1073741824.0;
  // cgroup v2 limit ("max" when there is none).
  std::ifstream cg("/sys/fs/cgroup/memory.max");
  std::string v;
  if (cg >> v && v != "max") {
    char* end = nullptr;
    const double limit = std::strtod(v.c_str(), &end);
    if (end && *end == '\0' && limit > 0) bytes = std::min(bytes, limit);
  }
  return std::max(256.0, std::floor(bytes / 2.0 / 1048576.0));
}

ReadLimits read_limits_for_budget(double max_memory_mb) {
  ReadLimits l;
  const double bytes = max_memory_mb * 1048576.0;
  const uint64_t b = bytes >= 1.8e19 ? UINT64_MAX : uint64_t(bytes);
  l.max_bytes = b;
  l.max_mesh_bytes = b;
  l.bytes_per_vertex = 12 + kNormalisedCopyBytesPerVertex;  // the position and the build's copy
  l.budget_mb = max_memory_mb;
  return l;
}

ReadLimits default_read_limits() {
  return read_limits_for_budget(default_max_memory_mb());
}

std::string excerpt(std::string_view text, size_t max) {
  std::string out;
  for (char c : text.substr(0, max)) {
    const unsigned char u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  if (text.size() > max) out += "...";
  return out;
}

std::string printable_path(const std::string& path) {
  std::string out = path;
  for (char& c : out) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = '?';
  }
  return out;
}

int open_regular_file(const std::string& path, uint64_t* size) {
  const std::string name = printable_path(path);
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT) throw Error(name + ": cannot open: no such file");
    throw Error(name + ": cannot open: " + std::strerror(e));
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw Error(name + ": cannot open: " + std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    const char* what = S_ISDIR(st.st_mode)    ? "is a directory"
                       : S_ISFIFO(st.st_mode) ? "is a FIFO (named pipe)"
                       : S_ISCHR(st.st_mode)  ? "is a character device"
                       : S_ISBLK(st.st_mode)  ? "is a block device"
                       : S_ISSOCK(st.st_mode) ? "is a socket"
                                              : "is not a regular file";
    throw Error(name + ": " + what + ", not a regular file (refused: it could block or never end)");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  *size = uint64_t(st.st_size);
  return fd;
}

std::string read_small_file(const std::string& path, uint64_t max_bytes, const std::string& what) {
  const std::string name = printable_path(path);
  uint64_t size = 0;
  int fd = -1;
  try {
    fd = open_regular_file(path, &size);  // a FIFO or a device is refused, never read
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (" + what + ")");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  const std::string too_large = name + ": " + what + " larger than " + mib_text(double(max_bytes));
  if (size > max_bytes) throw Error(too_large);
  std::string text;
  text.reserve(size_t(size));
  char buf[65536];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw Error(name + ": read error: " + std::strerror(errno));
    if (got == 0) break;
    if (text.size() + size_t(got) > max_bytes) throw Error(too_large);
    text.append(buf, size_t(got));
  }
  return text;
}

std::string mib_text(double bytes) {
  std::ostringstream s;
  s.precision(bytes < 10 * 1048576.0 ? 2 : 0);
  s << std::fixed << bytes / 1048576.0 << " MiB";
  return s.str();
}

}  // namespace oc
