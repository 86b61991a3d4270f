#include "implab/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace implab {

namespace {
constexpr size_t kFlushBytes = 1 << 16;
constexpr int kMaxLinks = 40;  // as the kernel's own limit on a chain of symbolic links

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(err));
}

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error("cannot write '" + path + "': " + why);
}

// A path that does not exist yet can be created only in a folder that does.
void requireFolder(const std::string& path, const std::filesystem::path& target) {
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : ".";
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) {
    if (errno == ENOENT) fail(path, "the folder '" + folder + "' does not exist");
    fail("write", path, errno);
  }
  if (!S_ISDIR(st.st_mode)) fail(path, "'" + folder + "' is not a folder");
}

// N when `p` is /proc/self/fd/N or /proc/<our pid>/fd/N (which /dev/stdout and /dev/fd/N lead
// to), −1 otherwise.
int descriptorOf(const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::canonical(p.parent_path(), ec);
  if (ec || folder != std::filesystem::path("/proc") / std::to_string(::getpid()) / "fd") return -1;
  const std::string name = p.filename().string();
  int fd = -1;
  const auto r = std::from_chars(name.data(), name.data() + name.size(), fd);
  return r.ec == std::errc() && r.ptr == name.data() + name.size() ? fd : -1;
}

// The descriptor that `path` leads to through its links, if it is one of ours; −1 otherwise.
int descriptorBehind(const std::string& path) {
  std::filesystem::path p(path);
  for (int links = 0; links <= kMaxLinks; ++links) {
    const int fd = descriptorOf(p);
    if (fd >= 0) return fd;
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return -1;
    std::error_code ec;
    const std::filesystem::path to = std::filesystem::read_symlink(p, ec);
    if (ec) return -1;
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  return -1;
}

// The folder's own entry holds the rename: flush it too, so a crash keeps the new file. A folder
// that cannot be opened or synced (some file systems) only loses that extra guarantee.
void syncFolder(const std::filesystem::path& target) {
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : ".";
  const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return;
  ::fsync(dfd);
  ::close(dfd);
}
}  // namespace

OutputTarget resolveOutputTarget(const std::string& path) {
  if (path.empty()) fail(path, "the path is empty");
  // /dev/stdout, /dev/fd/N, /proc/self/fd/N: an open descriptor of the process, used as it is even
  // when it names a file (the shell's `>>` must stay an append, not become a replacement).
  if (descriptorBehind(path) >= 0) return {path, TargetKind::kSpecial};
  // What the path finally names, links followed by the kernel (so /proc/self/fd/1 naming a pipe
  // is a pipe, though its link text "pipe:[…]" is no path).
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) fail("write", path, EISDIR);
    if (!S_ISREG(st.st_mode)) return {path, TargetKind::kSpecial};
  } else if (errno != ENOENT) {
    fail("write", path, errno);  // a link loop, no permission, a file used as a folder, ...
  }
  // A regular file, or nothing yet (maybe at the end of a dangling link): the name that the
  // temporary replaces is the last link's target, found link by link.
  std::filesystem::path p(path);
  for (int links = 0;;) {
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno != ENOENT) fail("write", path, errno);
      requireFolder(path, p);
      return {p.string(), TargetKind::kFile};
    }
    if (S_ISLNK(st.st_mode)) {
      if (++links > kMaxLinks) fail("write", path, ELOOP);
      std::error_code ec;
      const std::filesystem::path to = std::filesystem::read_symlink(p, ec);
      if (ec) fail("write", path, ec.value());
      p = to.is_absolute() ? to : p.parent_path() / to;  // relative to the link's own folder
      continue;
    }
    if (S_ISREG(st.st_mode)) return {p.string(), TargetKind::kFile};
    if (S_ISDIR(st.st_mode)) fail("write", path, EISDIR);
    return {p.string(), TargetKind::kSpecial};
  }
}

namespace {
// The temporaries in flight, for removePendingTemporaries(). A slot is claimed (free → busy),
// filled, then published (→ ready); a signal handler reads only ready slots. Files beyond the
// table's size are still removed by their destructors, just not by a signal handler.
constexpr int kPendingSlots = 32;
struct PendingSlot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 ready
  char path[4096];
};
PendingSlot g_pending[kPendingSlots];

int registerPending(const std::string& tmp) {
  if (tmp.size() >= sizeof(PendingSlot::path)) return -1;
  for (int i = 0; i < kPendingSlots; ++i) {
    int expected = 0;
    if (!g_pending[i].state.compare_exchange_strong(expected, 1, std::memory_order_acquire))
      continue;
    std::memcpy(g_pending[i].path, tmp.c_str(), tmp.size() + 1);
    g_pending[i].state.store(2, std::memory_order_release);
    return i;
  }
  return -1;
}

void unregisterPending(int slot) {
  if (slot >= 0) g_pending[slot].state.store(0, std::memory_order_release);
}
}  // namespace

void removePendingTemporaries() noexcept {
  for (PendingSlot& slot : g_pending)
    if (slot.state.load(std::memory_order_acquire) == 2) ::unlink(slot.path);
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  target_ = resolveOutputTarget(path_);
  if (target_.kind == TargetKind::kSpecial) {
    const int descriptor = descriptorBehind(target_.resolved);
    if (descriptor >= 0) {
      // Our own descriptor (/dev/stdout, ...): shared as it is, with its offset and its O_APPEND.
      fd_ = ::fcntl(descriptor, F_DUPFD_CLOEXEC, 0);
      if (fd_ < 0) fail("write", path_, errno);
    } else {
      // No O_CREAT, no O_TRUNC: a device or a FIFO is used as it is, never replaced.
      do {
        fd_ = ::open(target_.resolved.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
      } while (fd_ < 0 && errno == EINTR);
      if (fd_ < 0) fail("write", path_, errno);
      struct stat st {};
      if (::fstat(fd_, &st) != 0 || S_ISREG(st.st_mode) || S_ISDIR(st.st_mode)) {
        ::close(fd_);
        fd_ = -1;
        fail(path_, "it changed while it was being opened");
      }
    }
  } else {
    struct stat st {};
    if (::stat(target_.resolved.c_str(), &st) == 0 && S_ISREG(st.st_mode))
      mode_ = st.st_mode & 07777;
    tmp_ = target_.resolved + ".tmp-XXXXXX";
    fd_ = ::mkstemp(tmp_.data());
    if (fd_ < 0) {
      tmp_.clear();
      fail("write", path_, errno);
    }
    pending_slot_ = registerPending(tmp_);
  }
  buffer_.reserve(kFlushBytes * 2);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !tmp_.empty()) ::unlink(tmp_.c_str());
  unregisterPending(pending_slot_);
}

void AtomicFile::flushBuffer() {
  const char* p = buffer_.data();
  size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write", path_, n < 0 ? errno : ENOSPC);
    p += n;
    left -= static_cast<size_t>(n);
  }
  buffer_.clear();
}

void AtomicFile::write(std::string_view data) {
  if (committed_) throw std::logic_error("AtomicFile::write after commit");
  buffer_.append(data);
  if (buffer_.size() >= kFlushBytes) flushBuffer();
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile::commit twice");
  flushBuffer();
  if (target_.kind == TargetKind::kSpecial) {  // nothing to sync or rename: the data is there
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0 && errno != EINTR) fail("write", path_, errno);
    committed_ = true;
    return;
  }
  if (::fsync(fd_) != 0) fail("write", path_, errno);
  // mkstemp creates 0600; a replaced file keeps its own permissions, a new one gets the usual
  // ones. umask can only be read by setting it, so that happens once, the first time (before the
  // GUI starts threads).
  static const mode_t kMask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  ::fchmod(fd_, mode_ != 0 ? static_cast<mode_t>(mode_) : (0666 & ~kMask));
  if (::close(fd_) != 0) {
    fd_ = -1;
    fail("write", path_, errno);
  }
  fd_ = -1;
  if (std::rename(tmp_.c_str(), target_.resolved.c_str()) != 0) fail("replace", path_, errno);
  unregisterPending(pending_slot_);
  pending_slot_ = -1;
  committed_ = true;
  syncFolder(target_.resolved);
}

OutputStream::OutputStream(const std::string& path) {
  if (path != "-") file_ = std::make_unique<AtomicFile>(path);
}

OutputStream::~OutputStream() = default;

void OutputStream::write(std::string_view data) {
  if (file_) return file_->write(data);
  buffer_.append(data);
  if (buffer_.size() < kFlushBytes) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), stdout) != buffer_.size())
    throw std::runtime_error("cannot write to standard output");
  buffer_.clear();
}

void OutputStream::commit() {
  if (file_) return file_->commit();
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), stdout) != buffer_.size() ||
      std::fflush(stdout) != 0)
    throw std::runtime_error("cannot write to standard output");
  buffer_.clear();
}

void writeFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile f(path);
  f.write(contents);
  f.commit();
}

namespace {
// Where a write to p lands: its links followed as the writer follows them (a dangling link to its
// target too), as an absolute path with its folders' links followed.
std::filesystem::path landingOf(const std::string& p, std::error_code& ec) {
  std::filesystem::path where = p;
  try {
    where = resolveOutputTarget(p).resolved;
  } catch (const std::exception&) {  // a path the writer refuses: as it is written
  }
  return std::filesystem::weakly_canonical(std::filesystem::absolute(where, ec), ec);
}

// Whether two outputs go into one stream (standard output, a FIFO, a terminal): their bytes would
// mix. "-" is standard output; /dev/null takes anything.
bool sameStream(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  if (a.empty() || b.empty()) return false;
  const std::string x = a == "-" ? "/dev/stdout" : a, y = b == "-" ? "/dev/stdout" : b;
  std::error_code ec;
  if (!fs::exists(x, ec) || !fs::exists(y, ec)) return false;
  if (!fs::equivalent(x, y, ec) || ec) return false;
  return !(fs::equivalent(x, "/dev/null", ec) && !ec);
}
}  // namespace

bool sameFile(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  if (a.empty() || b.empty() || a == "-" || b == "-") return false;
  std::error_code ec_a, ec_b;
  const fs::file_status sa = fs::status(a, ec_a), sb = fs::status(b, ec_b);
  const bool there_a = fs::exists(sa), there_b = fs::exists(sb);
  if ((there_a && !fs::is_regular_file(sa)) || (there_b && !fs::is_regular_file(sb))) return false;
  if (there_a != there_b) return false;
  std::error_code ec;
  if (there_a) return fs::equivalent(a, b, ec) && !ec;
  const fs::path ca = landingOf(a, ec_a), cb = landingOf(b, ec_b);
  return !ec_a && !ec_b && ca == cb;
}

void refuseSameFiles(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs) {
  auto remedy = [](const NamedFile& f) {
    return f.remedy.empty() ? "give " + f.what + " another file" : f.remedy;
  };
  for (size_t i = 0; i < outputs.size(); ++i) {
    const NamedFile& o = outputs[i];
    for (const NamedFile& in : inputs)
      if (sameFile(o.path, in.path))
        throw std::invalid_argument(o.what + " '" + o.path + "' is the file of " + in.what + " '" +
                                    in.path + "': writing it would replace it; " + remedy(o));
    for (size_t j = 0; j < i; ++j) {
      const NamedFile& p = outputs[j];
      if (sameFile(o.path, p.path))
        throw std::invalid_argument(p.what + " '" + p.path + "' and " + o.what + " '" + o.path +
                                    "' are the same file: one would replace the other; " +
                                    remedy(o));
      if (sameStream(o.path, p.path))
        throw std::invalid_argument(p.what + " '" + p.path + "' and " + o.what + " '" + o.path +
                                    "' go into one stream: their bytes would mix; " + remedy(o));
    }
  }
}

}  // namespace implab
