// The output layer: every file a command writes goes through it. Host only.
//
// Atomic: the data goes to a temporary file beside the target, which is flushed, synced and
// renamed over the target only when every write succeeded. A failure (full disk, read-only or
// missing folder) throws oc::Error naming the file and the reason, removes the temporary file and
// leaves an existing target as it was: never an empty or partial file. A target that exists and
// is not a regular file (/dev/full, /dev/null, a FIFO) is written in place, every write checked.
//
// The temporary's name is short and of its own (".oc-HHHHHHHH-XXXXXX.tmp": H, a hash of the
// target's name), so it fits whatever name the target has; it is locked while being written.
// A temporary of an earlier run that was killed (unlocked, same hash) is named on stderr and
// removed when the same target is written next. SIGINT/SIGTERM handlers remove the live
// temporaries (remove_temporaries_now(), async-signal-safe).
//
// What the user had is kept: --out naming a symbolic link writes the link's target (the link
// stays); the target's mode, and its owner where the process may set it, carry over to the new
// file; a target with other hard links, a read-only target, one owned by another user that the
// rename could not keep, and one in a sticky folder that only its owner may replace are refused,
// by check_writable before any work starts.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace oc {

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);  // throws when it cannot be created
  ~AtomicFile();                                 // not committed: the temporary file is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  FILE* get() const { return file_; }
  void write(const void* data, size_t size);  // throws on a short write
  // Flush, sync, close, rename; throws on failure. Inside an OutputGroup the rename waits for the
  // group's commit.
  void commit();

 private:
  [[noreturn]] void fail(const std::string& what, int err);
  std::string path_;    // as the user named it (messages)
  std::string target_;  // where the data goes: path_, or the target of the link path_ names
  std::string temp_;    // empty: writing in place (not a regular file)
  FILE* file_ = nullptr;
  // The stream writes through this (fopencookie), so the reason of the first failed write is
  // kept: callers write with fprintf, and stdio's later flush no longer knows it.
  struct Sink {
    int fd = -1;
    int first_errno = 0;
  } sink_;
  void open_stream(int fd);  // file_ over fd through sink_; throws
  int slot_ = -1;            // in the registry of live temporaries
};

void write_file_atomic(const std::string& path, const void* data, size_t size);

// Every output of one command together: while a group is open on this thread, AtomicFile::commit
// finishes each file but leaves it under its temporary name; commit() renames them all, and a
// group closed without commit() removes them, so a late failure (the stats after the image, a
// part's description) leaves none of the new outputs and every old one as it was.
class OutputGroup {
 public:
  OutputGroup();
  ~OutputGroup();  // not committed: the finished temporaries are removed
  OutputGroup(const OutputGroup&) = delete;
  OutputGroup& operator=(const OutputGroup&) = delete;
  void commit();  // renames every file into place, in the order they were finished

 private:
  friend class AtomicFile;
  struct Pending {
    std::string temp, target, name;
    int slot;
  };
  std::vector<Pending> pending_;
  OutputGroup* outer_ = nullptr;
};

// Fails early, creating nothing, when `path` could not be written or its rename would lose what
// the user had: its folder is missing or not writable, it is a folder, its name is too long for
// the file system, or the target (through a link) is read-only, has other hard links, is owned
// by another user, or sits in a sticky folder that only its owner may change.
void check_writable(const std::string& path);

// Removes every live temporary file of this process (async-signal-safe: for signal handlers).
void remove_temporaries_now();

// SIGINT/SIGTERM for commands with nothing to keep on an interrupt (export-leaves, merge): the
// live temporaries are removed, one line says so, and the process exits with 130. The previous
// handlers come back when it goes out of scope.
class RemoveTemporariesOnSignal {
 public:
  RemoveTemporariesOnSignal();
  ~RemoveTemporariesOnSignal();
  RemoveTemporariesOnSignal(const RemoveTemporariesOnSignal&) = delete;
  RemoveTemporariesOnSignal& operator=(const RemoveTemporariesOnSignal&) = delete;

 private:
  struct Saved;
  Saved* saved_;
};

}  // namespace oc
