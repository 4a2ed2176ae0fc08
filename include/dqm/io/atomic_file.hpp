// dqmotion io: safe result files — written whole or not at all, one writer at a time (issue 19).
//
// Every file dqmotion writes goes through AtomicFile:
//
//   io::AtomicFile f(target);        // locks the target, opens <dir>/.<name>.tmp-XXXXXX<ext>
//   f.stream() << ...;               // or: a library that wants a path writes f.tempPath()
//   f.commit();                      // flush + fsync, rename over the target, fsync the folder
//
// Until commit() the target is untouched: a failure (a full disk, an exception, a signal that
// ends the process by unwinding) leaves the previous file as it was, and the destructor of an
// uncommitted AtomicFile removes the temporary (a SIGKILL can leave a hidden .<name>.tmp-* file,
// never a fragment under the target's name). The temporary keeps the target's extension, so
// writers that choose a container by the name (OpenCV's VideoWriter, PNG encoders) work on
// tempPath(). Streaming writers (the tracker's JSONL and overlay video) can write the temporary
// as they go and commit() when they stop — normally or on SIGINT/SIGTERM — so that the target
// only ever holds a complete result (io::LandmarkJsonlWriter does so: the tracker's JSONL).
//
// Exclusive outputs: an AtomicFile holds an OutputLock on its target for its lifetime. The lock
// is an open-file-description lock (fcntl F_OFD_SETLK, which also conflicts with POSIX record
// locks such as CMake's file(LOCK)) on the hidden lock file <dir>/.<name>.lock; a second writer
// to the same target in another process fails at once with OutputBusy. Within one process the
// lock is shared (counted): a command may hold an OutputLock on its output for the whole run and
// still write it through an AtomicFile. The lock file is removed on release (a writer that opened
// a lock file being removed notices and retries on the new one).
//
// Targets that are not regular files (/dev/null, /dev/stdout, a FIFO) cannot be replaced: they
// are written in place, unlocked. A symbolic link is followed: the file it names is replaced.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dqm::io {

/// Another writer holds the lock on this output.
class OutputBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An exclusive lock on an output path (see the file comment); released by the destructor.
class OutputLock {
 public:
  /// Locks `target` (a file or a folder that may not exist yet; its parent folder must exist).
  /// Throws OutputBusy when another writer holds it, std::runtime_error when the lock file
  /// cannot be created.
  explicit OutputLock(const std::filesystem::path& target);
  ~OutputLock();
  OutputLock(OutputLock&& o) noexcept;
  OutputLock& operator=(OutputLock&& o) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  /// The lock file, <dir>/.<name>.lock.
  static std::filesystem::path lockPathFor(const std::filesystem::path& target);

 private:
  void release() noexcept;
  int fd_ = -1;
  std::filesystem::path path_;
};

/// One result file written through a temporary beside it (see the file comment).
class AtomicFile {
 public:
  /// Locks `target` and creates the temporary. The target's folder must exist. Throws
  /// OutputBusy (another writer) or std::runtime_error (cannot create the temporary).
  explicit AtomicFile(std::filesystem::path target);
  /// Without commit(): removes the temporary; the target stays as it was.
  ~AtomicFile();
  AtomicFile(AtomicFile&&) noexcept;
  AtomicFile& operator=(AtomicFile&&) noexcept;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The stream into the temporary (binary). Do not mix with writes to tempPath().
  std::ostream& stream();
  /// The temporary, for writers that need a path; it keeps the target's extension.
  const std::filesystem::path& tempPath() const;
  /// The file that commit() replaces.
  const std::filesystem::path& target() const;
  /// Flush and fsync the temporary, rename it over the target, fsync the folder. Throws
  /// std::runtime_error naming the target (with the system's reason) on any failure, after
  /// removing the temporary; the target is then untouched.
  void commit();
  /// Remove the temporary now (what the destructor does without commit()).
  void discard() noexcept;
  bool committed() const;

 private:
  friend void writeFileAtomically(const std::filesystem::path&, std::string_view);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Write `text` to `path` through an AtomicFile.
void writeFileAtomically(const std::filesystem::path& path, std::string_view text);

/// Copy the file `from` to `to` through an AtomicFile (a temporary beside `to`, synced, renamed):
/// an interrupted or failed copy leaves `to` as it was. Throws std::runtime_error naming both
/// files (with the system's reason), OutputBusy when another writer holds `to`.
void copyFileAtomically(const std::filesystem::path& from, const std::filesystem::path& to);

/// Several result files committed together: every file is written to its temporary first, and
/// only when all are written are they renamed into place, so a failure while writing any of them
/// leaves every target as it was.
class AtomicFileSet {
 public:
  /// Adds a file (locks it, creates its temporary) and returns it to write.
  AtomicFile& add(const std::filesystem::path& target);
  /// Commits every file, in the order added.
  void commit();

 private:
  std::vector<std::unique_ptr<AtomicFile>> files_;
};

/// The part files written for one output name (OUT-<part>.csv, one per track) are listed in
/// <dir>/.<name>.parts, so that a later write of the same name removes the earlier parts it no
/// longer produces: old and new parts never mix.
///
///   PartsManifest m(out);          // reads the earlier list
///   m.record(files, paths);        // the new list joins the set (committed with the parts)
///   files.commit();
///   auto removed = m.finish();     // the earlier parts not written now, removed
class PartsManifest {
 public:
  explicit PartsManifest(std::filesystem::path out);
  /// The manifest of `out`: <dir>/.<name>.parts.
  static std::filesystem::path pathFor(const std::filesystem::path& out);
  /// Adds the list of `written` to `files` when there are several; a single file needs none
  /// (an earlier manifest is then removed by finish()).
  void record(AtomicFileSet& files, const std::vector<std::filesystem::path>& written);
  /// After the set is committed: removes the earlier parts that were not written now and returns
  /// them.
  std::vector<std::filesystem::path> finish();

 private:
  std::filesystem::path out_, manifest_;
  std::vector<std::string> earlier_, now_;
  bool drop_manifest_ = false;
};

/// What replacing a folder did: the files of the old folder (relative names) that the new one
/// replaced, and those the new one no longer has (removed with the old folder).
struct FolderReplacement {
  bool existed = false;
  std::vector<std::string> replaced, removed;
};

/// A result folder built in a fresh hidden folder beside the target (<parent>/.<name>.tmp-XXXXXX)
/// and moved into place whole by commit() (an atomic exchange where the file system allows it),
/// so old and new results never mix. Holds an OutputLock on the target while alive; without
/// commit() the temporary folder and everything in it are removed.
class AtomicFolder {
 public:
  explicit AtomicFolder(std::filesystem::path target);
  ~AtomicFolder();
  AtomicFolder(const AtomicFolder&) = delete;
  AtomicFolder& operator=(const AtomicFolder&) = delete;

  /// The temporary folder to write the results into.
  const std::filesystem::path& path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Moves the temporary folder to the target; an existing target is replaced whole (and
  /// removed). Returns what was replaced. Throws std::runtime_error on failure (the temporary is
  /// then removed and the old folder kept).
  FolderReplacement commit();

 private:
  std::filesystem::path target_, temp_;
  OutputLock lock_;
  bool committed_ = false;
};

}  // namespace dqm::io
