#include "implab/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace implab {

namespace {
constexpr size_t kFlushBytes = 1 << 16;

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(err));
}
}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  tmp_ = path_ + ".tmp-XXXXXX";
  fd_ = ::mkstemp(tmp_.data());
  if (fd_ < 0) fail("write", path_, errno);
  buffer_.reserve(kFlushBytes * 2);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_.c_str());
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
  flushBuffer();
  if (::fsync(fd_) != 0) fail("write", path_, errno);
  // mkstemp creates 0600; give the file the usual permissions of a new file. umask can only be
  // read by setting it, so that happens once, the first time (before the GUI starts threads).
  static const mode_t kMask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  ::fchmod(fd_, 0666 & ~kMask);
  if (::close(fd_) != 0) {
    fd_ = -1;
    fail("write", path_, errno);
  }
  fd_ = -1;
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail("replace", path_, errno);
  committed_ = true;
}

void writeFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile f(path);
  f.write(contents);
  f.commit();
}

}  // namespace implab
