#include "app/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

namespace {

// ---- The registry of live temporaries, read by signal handlers (no allocation, no locks). ----
constexpr int kSlots = 64;
constexpr size_t kSlotPath = 4096;
char g_temp_paths[kSlots][kSlotPath];
std::atomic<int> g_temp_state[kSlots];  // 0 free, 1 being written, 2 live
static_assert(std::atomic<int>::is_always_lock_free, "read from a signal handler");

int register_temporary(const std::string& path) {
  if (path.size() >= kSlotPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_temp_state[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_temp_paths[i], path.c_str(), path.size() + 1);
      g_temp_state[i].store(2);
      return i;
    }
  }
  return -1;  // more than 64 files at once: still removed by the destructors, not by a signal
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_temp_state[slot].store(0);
}

// ---- Names. ----
std::string folder_of(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

std::string base_of(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// The temporaries of one target share ".oc-HHHHHHHH-" (FNV-1a of the target's file name).
std::string temp_prefix(const std::string& target) {
  uint32_t h = 2166136261u;
  for (unsigned char c : base_of(target)) {
    h ^= c;
    h *= 16777619u;
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, ".oc-%08x-", h);
  return buf;
}

// Where a write to `path` lands: path itself, or, when it is a symbolic link, the file at the end
// of its chain (which need not exist yet: the link is then completed, not replaced).
std::string resolve_target(const std::string& path) {
  std::string p = path;
  for (int depth = 0; depth < 40; ++depth) {
    struct stat st;
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::vector<char> buf(size_t(PATH_MAX) + 1);
    const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size() - 1);
    if (n < 0) return p;
    std::string next(buf.data(), size_t(n));
    if (!next.empty() && next[0] != '/')
      next = (std::filesystem::path(folder_of(p)) / next).string();
    p = next;
  }
  throw Error(printable_path(path) + ": cannot write there: too many levels of symbolic links");
}

void check_name_length(const std::string& shown, const std::string& path) {
  const size_t name = base_of(path).size();
  const long name_max = ::pathconf(folder_of(path).c_str(), _PC_NAME_MAX);
  const size_t limit = name_max > 0 ? size_t(name_max) : 255;
  if (name > limit)
    throw Error(shown + ": cannot write there: the file name is " + std::to_string(name) +
                " bytes, longer than the " + std::to_string(limit) + " the file system allows");
  if (path.size() >= size_t(PATH_MAX))
    throw Error(shown + ": cannot write there: the path is " + std::to_string(path.size()) +
                " bytes, longer than the system allows");
}

// Whether this process may write the file (root included: a read-only file is the user's
// statement that it is not to be replaced, which root's access() would overlook).
bool may_write(const std::string& path, const struct stat& st) {
  if (::geteuid() == 0) return (st.st_mode & 0222) != 0;
  return ::access(path.c_str(), W_OK) == 0;
}

// Removes the unlocked temporaries an earlier, killed run left for this target, naming each.
void remove_stale_temporaries(const std::string& target) {
  const std::string dir = folder_of(target), prefix = temp_prefix(target);
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() != prefix.size() + 10 || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - 4, 4, ".tmp") != 0)
      continue;
    const std::string path = (std::filesystem::path(dir) / name).string();
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) continue;
    struct stat st;
    // Locked: another run is writing it now. Unlocked: its writer is gone.
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_EX | LOCK_NB) == 0 &&
        ::unlink(path.c_str()) == 0)
      std::cerr << "octocloud: removed " << printable_path(path) << " ("
                << mib_text(double(st.st_size))
                << "), a temporary file an earlier run that was stopped left for "
                << printable_path(base_of(target)) << "\n";
    ::close(fd);
  }
  ::closedir(d);
}

thread_local OutputGroup* t_group = nullptr;

extern "C" void remove_temporaries_and_exit(int) {
  remove_temporaries_now();
  const char msg[] = "\noctocloud: interrupted; nothing written\n";
  ssize_t ignored = ::write(2, msg, sizeof msg - 1);
  (void)ignored;
  ::_exit(130);
}

}  // namespace

void remove_temporaries_now() {
  for (int i = 0; i < kSlots; ++i)
    if (g_temp_state[i].load() == 2) ::unlink(g_temp_paths[i]);
}

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  const std::string name = printable_path(path);
  target_ = resolve_target(path);
  struct stat st;
  const bool exists = ::stat(target_.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw Error(name + ": is a directory");
  if (exists && !S_ISREG(st.st_mode)) {
    // O_NONBLOCK: a FIFO without a reader fails (ENXIO) instead of blocking.
    const int fd = ::open(target_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) fail("cannot open for writing", errno);
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);  // a reader is there: block as usual
    open_stream(fd);
    return;
  }
  check_name_length(name, target_);
  remove_stale_temporaries(target_);
  const std::string templ =
      (std::filesystem::path(folder_of(target_)) / (temp_prefix(target_) + "XXXXXX.tmp")).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const int fd = ::mkstemps(buf.data(), 4);
  if (fd < 0) fail("cannot write there (folder " + printable_path(folder_of(target_)) + ")", errno);
  temp_.assign(buf.data());
  slot_ = register_temporary(temp_);
  ::flock(fd, LOCK_EX);  // "being written": not stale for another run
  if (exists) {
    // What the user had: the mode, and the owner where this process may set it.
    ::fchmod(fd, st.st_mode & 07777);
    if ((st.st_uid != ::geteuid() || st.st_gid != ::getegid()) &&
        ::fchown(fd, st.st_uid, st.st_gid) != 0) {
      const int e = errno;
      ::close(fd);
      fail("cannot keep the owner of the file it replaces", e);
    }
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);  // as a plain open would create it (mkstemp uses 0600)
  }
  open_stream(fd);
}

namespace {

ssize_t sink_write(void* cookie, const char* data, size_t size) {
  auto* sink = static_cast<int*>(cookie);  // {fd, first_errno}
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(sink[0], data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (sink[1] == 0) sink[1] = n < 0 ? errno : ENOSPC;
      return done > 0 ? ssize_t(done) : -1;
    }
    done += size_t(n);
  }
  return ssize_t(done);
}

int sink_close(void* cookie) {
  return ::close(static_cast<int*>(cookie)[0]);
}

}  // namespace

void AtomicFile::open_stream(int fd) {
  static_assert(sizeof(Sink) == 2 * sizeof(int), "the cookie is read as {fd, first_errno}");
  sink_.fd = fd;
  sink_.first_errno = 0;
  cookie_io_functions_t io{};
  io.write = sink_write;
  io.close = sink_close;
  file_ = ::fopencookie(&sink_, "wb", io);
  if (!file_) {
    const int e = errno;
    ::close(fd);
    fail("cannot open for writing", e);
  }
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!temp_.empty()) ::unlink(temp_.c_str());
  unregister_temporary(slot_);
}

void AtomicFile::fail(const std::string& what, int err) {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!temp_.empty()) {
    ::unlink(temp_.c_str());
    temp_.clear();
  }
  unregister_temporary(slot_);
  slot_ = -1;
  if (err == 0) err = sink_.first_errno;  // the reason stdio no longer has
  throw Error(printable_path(path_) + ": " + what +
              (err ? std::string(": ") + std::strerror(err) : std::string()));
}

void AtomicFile::write(const void* data, size_t size) {
  if (size == 0) return;
  errno = 0;
  if (std::fwrite(data, 1, size, file_) != size) fail("write failed", errno);
}

void AtomicFile::commit() {
  errno = 0;
  if (std::fflush(file_) != 0 || std::ferror(file_)) fail("write failed", errno);
  if (!temp_.empty() && ::fsync(sink_.fd) != 0) fail("write failed (sync)", errno);
  // The lock outlives the FILE until the rename (a dup shares it).
  const int lock_fd = temp_.empty() ? -1 : ::dup(sink_.fd);
  FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) {
    const int e = errno;
    if (lock_fd >= 0) ::close(lock_fd);
    fail("write failed (close)", e);
  }
  if (temp_.empty()) return;
  if (t_group) {  // renamed with the group's other outputs
    t_group->pending_.push_back({temp_, target_, path_, slot_});
    if (lock_fd >= 0) ::close(lock_fd);  // the registry and the group own it now
    temp_.clear();
    slot_ = -1;
    return;
  }
  const int rc = std::rename(temp_.c_str(), target_.c_str());
  const int e = errno;
  if (lock_fd >= 0) ::close(lock_fd);
  if (rc != 0) fail("cannot rename the finished file into place", e);
  temp_.clear();
  unregister_temporary(slot_);
  slot_ = -1;
}

void write_file_atomic(const std::string& path, const void* data, size_t size) {
  AtomicFile f(path);
  f.write(data, size);
  f.commit();
}

OutputGroup::OutputGroup() : outer_(t_group) {
  t_group = this;
}

OutputGroup::~OutputGroup() {
  for (const Pending& p : pending_) {
    ::unlink(p.temp.c_str());
    unregister_temporary(p.slot);
  }
  t_group = outer_;
}

void OutputGroup::commit() {
  t_group = outer_;  // nothing more joins this group
  while (!pending_.empty()) {
    const Pending p = pending_.front();
    if (std::rename(p.temp.c_str(), p.target.c_str()) != 0)
      throw Error(printable_path(p.name) +
                  ": cannot rename the finished file into place: " + std::strerror(errno));
    unregister_temporary(p.slot);
    pending_.erase(pending_.begin());
  }
}

void check_writable(const std::string& path) {
  const std::string name = printable_path(path);
  const std::string target = resolve_target(path);
  struct stat st;
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw Error(name + ": cannot write there: is a directory");
    if (!S_ISREG(st.st_mode)) {
      const int fd = ::open(target.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
      if (fd < 0) throw Error(name + ": cannot write there: " + std::strerror(errno));
      ::close(fd);
      return;
    }
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", unsigned(st.st_mode & 07777));
    if (!may_write(target, st))
      throw Error(name + ": is read-only (mode " + mode +
                  "): not replaced; make it writable or choose another name");
    if (st.st_nlink > 1)
      throw Error(name + ": has " + std::to_string(st.st_nlink) +
                  " hard links; replacing it would split them (remove the other links or choose "
                  "another name)");
    if (::geteuid() != 0 && st.st_uid != ::geteuid())
      throw Error(name + ": is owned by another user (uid " + std::to_string(st.st_uid) +
                  "); the new file would be yours: not replaced");
    struct stat dir;
    if (::stat(folder_of(target).c_str(), &dir) == 0 && (dir.st_mode & S_ISVTX) &&
        ::geteuid() != 0 && st.st_uid != ::geteuid() && dir.st_uid != ::geteuid())
      throw Error(name + ": is in a sticky folder where only its owner may replace it");
  }
  check_name_length(name, target);
  const std::string dir = folder_of(target);
  if (::stat(dir.c_str(), &st) != 0)
    throw Error(name + ": cannot write there: folder " + printable_path(dir) + ": " +
                std::strerror(errno));
  if (!S_ISDIR(st.st_mode))
    throw Error(name + ": cannot write there: " + printable_path(dir) + " is not a folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw Error(name + ": cannot write there: folder " + printable_path(dir) + ": " +
                std::strerror(errno));
}

struct RemoveTemporariesOnSignal::Saved {
  struct sigaction old_int {
  }, old_term{};
};

RemoveTemporariesOnSignal::RemoveTemporariesOnSignal() : saved_(new Saved) {
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_exit;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &saved_->old_int);
  sigaction(SIGTERM, &sa, &saved_->old_term);
}

RemoveTemporariesOnSignal::~RemoveTemporariesOnSignal() {
  sigaction(SIGINT, &saved_->old_int, nullptr);
  sigaction(SIGTERM, &saved_->old_term, nullptr);
  delete saved_;
}

}  // namespace oc
