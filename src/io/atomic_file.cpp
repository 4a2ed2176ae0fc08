// dqmotion io: safe result files (temporary + fsync + rename, exclusive locks); see
// atomic_file.hpp.
#include "dqm/io/atomic_file.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <stdlib.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <system_error>

namespace dqm::io {

namespace fs = std::filesystem;

namespace {

std::string reason(int err) {
  return std::error_code(err, std::generic_category()).message();
}

[[noreturn]] void fail(const std::string& what, int err) {
  throw std::runtime_error(what + ": " + reason(err));
}

fs::path folderOf(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

/// The path to replace: a symbolic link is followed (the file it names is replaced).
fs::path resolveTarget(const fs::path& target) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    const fs::path r = fs::weakly_canonical(target, ec);
    if (!ec) return r;
  }
  return target;
}

/// True when `p` exists and is not a regular file or a folder (a device, a FIFO, a socket).
bool isSpecial(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return false;
  return !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

void syncFolder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: some file systems do not open folders
  (void)::fsync(fd);
  ::close(fd);
}

/// The mode a new file gets (0666 less the umask, read without changing it: threads may be
/// creating files meanwhile), or the existing target's mode.
mode_t currentUmask() {
  mode_t mask = 022;
  if (FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      unsigned m = 0;
      if (std::sscanf(line, "Umask: %o", &m) == 1) {
        mask = static_cast<mode_t>(m);
        break;
      }
    }
    std::fclose(f);
  }
  return mask;
}

mode_t newFileMode(const fs::path& target) {
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return st.st_mode & 07777;
  return static_cast<mode_t>(0666 & ~currentUmask());
}

bool lockFd(int fd) {
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  fl.l_start = 0;
  fl.l_len = 0;
  if (::fcntl(fd, F_OFD_SETLK, &fl) == 0) return true;
  if (errno == EINVAL) return ::flock(fd, LOCK_EX | LOCK_NB) == 0;  // kernel without OFD locks
  return false;
}

}  // namespace

// ------------------------------------------------------------------------------- OutputLock

fs::path OutputLock::lockPathFor(const fs::path& target) {
  fs::path t = target;
  if (!t.has_filename()) t = t.parent_path();  // "out/" names the folder out
  return folderOf(t) / ("." + t.filename().string() + ".lock");
}

namespace {

// The locks this process holds, by lock file: a second OutputLock on the same target in this
// process shares the first (an OFD lock would conflict with it; in-process clashes are the
// callers' to rule out, e.g. the CLI's path checks).
struct Held {
  int fd;
  int count;
};
std::mutex& heldMutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, Held>& held() {
  static std::map<std::string, Held> h;
  return h;
}

}  // namespace

OutputLock::OutputLock(const fs::path& target) : path_(lockPathFor(resolveTarget(target))) {
  if (isSpecial(resolveTarget(target))) {  // /dev/null, a FIFO: nothing to replace or lock
    path_.clear();
    return;
  }
  std::lock_guard<std::mutex> guard(heldMutex());
  if (auto it = held().find(path_.string()); it != held().end()) {
    ++it->second.count;
    fd_ = it->second.fd;
    return;
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) fail("cannot create the lock file " + path_.string(), errno);
    if (!lockFd(fd)) {
      const int err = errno;
      ::close(fd);
      if (err == EAGAIN || err == EACCES || err == EWOULDBLOCK)
        throw OutputBusy("another writer is writing " + target.string() + " (lock " +
                         path_.string() + " is held); try again when it has finished");
      fail("cannot lock " + path_.string(), err);
    }
    // The lock file may have been removed by its previous holder between our open and lock:
    // then this lock guards nothing; retry on the file now at the path.
    struct stat a {
    }, b{};
    if (::fstat(fd, &a) == 0 && ::stat(path_.c_str(), &b) == 0 && a.st_dev == b.st_dev &&
        a.st_ino == b.st_ino) {
      fd_ = fd;
      held()[path_.string()] = {fd, 1};
      return;
    }
    ::close(fd);
  }
  throw OutputBusy("cannot lock " + path_.string() + ": its lock file keeps being replaced");
}

OutputLock::~OutputLock() {
  release();
}

OutputLock::OutputLock(OutputLock&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) {
  o.fd_ = -1;
}

OutputLock& OutputLock::operator=(OutputLock&& o) noexcept {
  if (this != &o) {
    release();
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    o.fd_ = -1;
  }
  return *this;
}

void OutputLock::release() noexcept {
  if (fd_ < 0) return;
  std::lock_guard<std::mutex> guard(heldMutex());
  fd_ = -1;
  auto it = held().find(path_.string());
  if (it == held().end() || --it->second.count > 0) return;
  ::unlink(path_.c_str());  // while still holding the lock (see the retry in the constructor)
  ::close(it->second.fd);
  held().erase(it);
}

// ------------------------------------------------------------------------------- AtomicFile

struct AtomicFile::Impl {
  fs::path target, temp;
  bool in_place = false;  // a device or FIFO: written directly
  bool committed = false;
  std::unique_ptr<OutputLock> lock;
  std::ofstream out;
  bool stream_opened = false;
  int write_errno = 0;  // the system's reason when a write through stream() failed
};

AtomicFile::AtomicFile(fs::path target) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.target = resolveTarget(target);
  if (isSpecial(m.target)) {
    m.in_place = true;
    m.temp = m.target;
    return;
  }
  std::error_code ec;
  if (fs::is_directory(m.target, ec))
    throw std::runtime_error("cannot write " + m.target.string() + ": it is a folder");
  const fs::path dir = folderOf(m.target);
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("cannot write " + m.target.string() + ": no folder " + dir.string());
  m.lock = std::make_unique<OutputLock>(m.target);
  const std::string ext = m.target.extension().string();
  std::string name = (dir / ("." + m.target.filename().string() + ".tmp-XXXXXX" + ext)).string();
  const int fd = ::mkstemps(name.data(), static_cast<int>(ext.size()));
  if (fd < 0) fail("cannot create a temporary file beside " + m.target.string(), errno);
  (void)::fchmod(fd, newFileMode(m.target));
  ::close(fd);
  m.temp = name;
}

AtomicFile::~AtomicFile() {
  if (impl_) discard();
}

AtomicFile::AtomicFile(AtomicFile&&) noexcept = default;
AtomicFile& AtomicFile::operator=(AtomicFile&&) noexcept = default;

std::ostream& AtomicFile::stream() {
  Impl& m = *impl_;
  if (!m.stream_opened) {
    m.out.open(m.temp, std::ios::binary | std::ios::trunc);
    if (!m.out) fail("cannot write " + m.temp.string(), errno);
    m.stream_opened = true;
  }
  return m.out;
}

const fs::path& AtomicFile::tempPath() const {
  return impl_->temp;
}
const fs::path& AtomicFile::target() const {
  return impl_->target;
}
bool AtomicFile::committed() const {
  return impl_->committed;
}

void AtomicFile::commit() {
  Impl& m = *impl_;
  if (m.committed) return;
  auto failed = [&](const std::string& what, int err) {
    discard();
    fail(what, err);
  };
  if (m.stream_opened) {
    errno = 0;
    m.out.flush();
    m.out.close();
    if (m.out.fail())
      failed("error writing " + m.target.string() + (m.write_errno || errno ? "" : " (disk full?)"),
             m.write_errno ? m.write_errno
             : errno      ? errno
                          : EIO);
  }
  if (m.in_place) {
    m.committed = true;
    return;
  }
  const int fd = ::open(m.temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) failed("error writing " + m.target.string(), errno);
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    failed("error writing " + m.target.string() + " (fsync)", err);
  }
  ::close(fd);
  if (::rename(m.temp.c_str(), m.target.c_str()) != 0)
    failed("cannot replace " + m.target.string(), errno);
  m.committed = true;
  syncFolder(folderOf(m.target));
  m.lock.reset();
}

void AtomicFile::discard() noexcept {
  Impl& m = *impl_;
  if (m.out.is_open()) m.out.close();
  if (!m.committed && !m.in_place && !m.temp.empty()) ::unlink(m.temp.c_str());
  m.lock.reset();
}

void writeFileAtomically(const fs::path& path, std::string_view text) {
  AtomicFile f(path);
  errno = 0;
  f.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!f.stream()) f.impl_->write_errno = errno;
  f.commit();
}

// ---------------------------------------------------------------------------- AtomicFileSet

AtomicFile& AtomicFileSet::add(const fs::path& target) {
  files_.push_back(std::make_unique<AtomicFile>(target));
  return *files_.back();
}

void AtomicFileSet::commit() {
  for (auto& f : files_) f->commit();
}

// ---------------------------------------------------------------------------- PartsManifest

fs::path PartsManifest::pathFor(const fs::path& out) {
  return folderOf(out) / ("." + out.filename().string() + ".parts");
}

PartsManifest::PartsManifest(fs::path out) : out_(std::move(out)), manifest_(pathFor(out_)) {
  std::ifstream in(manifest_);
  for (std::string line; std::getline(in, line);)
    // only plain names of this folder (a damaged manifest can name nothing else)
    if (!line.empty() && line.find('/') == std::string::npos && line != "." && line != "..")
      earlier_.push_back(line);
}

void PartsManifest::record(AtomicFileSet& files, const std::vector<fs::path>& written) {
  now_.clear();
  for (const auto& p : written) now_.push_back(p.filename().string());
  if (written.size() <= 1) {
    drop_manifest_ = true;
    return;
  }
  std::ostream& o = files.add(manifest_).stream();
  for (const auto& n : now_) o << n << "\n";
}

std::vector<fs::path> PartsManifest::finish() {
  std::vector<fs::path> removed;
  const std::set<std::string> now(now_.begin(), now_.end());
  std::error_code ec;
  for (const auto& n : earlier_) {
    if (now.count(n)) continue;
    const fs::path p = folderOf(out_) / n;
    if (fs::is_regular_file(p, ec) && fs::remove(p, ec)) removed.push_back(p);
  }
  if (drop_manifest_) fs::remove(manifest_, ec);
  return removed;
}

// ----------------------------------------------------------------------------- AtomicFolder

namespace {

std::vector<std::string> listFiles(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (!it->is_directory()) out.push_back(fs::relative(it->path(), dir).generic_string());
  std::sort(out.begin(), out.end());
  return out;
}

fs::path normalTarget(fs::path t) {
  if (!t.has_filename()) t = t.parent_path();
  return resolveTarget(t);
}

}  // namespace

AtomicFolder::AtomicFolder(fs::path target)
    : target_(normalTarget(std::move(target))), lock_(target_) {
  std::error_code ec;
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec))
    throw std::runtime_error("cannot write the folder " + target_.string() +
                             ": a file has that name");
  std::string name =
      (folderOf(target_) / ("." + target_.filename().string() + ".tmp-XXXXXX")).string();
  if (::mkdtemp(name.data()) == nullptr)
    fail("cannot create a temporary folder beside " + target_.string(), errno);
  (void)::chmod(name.c_str(), static_cast<mode_t>(0777 & ~currentUmask()));
  temp_ = name;
}

AtomicFolder::~AtomicFolder() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
}

FolderReplacement AtomicFolder::commit() {
  FolderReplacement r;
  std::error_code ec;
  r.existed = fs::is_directory(target_, ec);
  const auto fresh = listFiles(temp_);
  if (r.existed) {
    const std::set<std::string> now(fresh.begin(), fresh.end());
    for (const auto& f : listFiles(target_)) (now.count(f) ? r.replaced : r.removed).push_back(f);
  }
  // everything written inside reaches the disk before the folder is moved
  for (const auto& f : fresh) {
    const int fd = ::open((temp_ / f).c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      (void)::fsync(fd);
      ::close(fd);
    }
  }
  syncFolder(temp_);
  if (!r.existed) {
    if (::rename(temp_.c_str(), target_.c_str()) != 0) {
      const int err = errno;
      fs::remove_all(temp_, ec);
      fail("cannot move the results into " + target_.string(), err);
    }
  } else if (::renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) ==
             0) {
    fs::remove_all(temp_, ec);  // now the old folder
  } else {
    // no atomic exchange on this file system: move the old folder aside, then the new one in
    std::string old =
        (folderOf(target_) / ("." + target_.filename().string() + ".old-XXXXXX")).string();
    if (::mkdtemp(old.data()) == nullptr || ::rename(target_.c_str(), old.c_str()) != 0) {
      const int err = errno;
      fs::remove_all(temp_, ec);
      fs::remove(old, ec);
      fail("cannot replace " + target_.string(), err);
    }
    if (::rename(temp_.c_str(), target_.c_str()) != 0) {
      const int err = errno;
      (void)::rename(old.c_str(), target_.c_str());
      fs::remove_all(temp_, ec);
      fail("cannot replace " + target_.string(), err);
    }
    fs::remove_all(old, ec);
  }
  committed_ = true;
  syncFolder(folderOf(target_));
  return r;
}

void copyFileAtomically(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + from.string() + "': " + std::strerror(errno));
  AtomicFile out(to);
  // (<< of a buffer that yields nothing sets failbit: an empty file is copied by not writing)
  if (in.peek() != std::ifstream::traits_type::eof()) out.stream() << in.rdbuf();
  if (in.bad() || !out.stream())
    throw std::runtime_error("copying '" + from.string() + "' to '" + to.string() + "' failed");
  out.commit();
}

}  // namespace dqm::io
