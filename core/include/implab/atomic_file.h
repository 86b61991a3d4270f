// Files that are written completely or not at all: the data goes to a temporary file beside the
// target, which is flushed to disk and renamed over the target only on commit(). A failure at any
// point (unwritable folder, full disk) throws std::runtime_error naming the path and the reason,
// and leaves any earlier file at that path untouched.
#pragma once

#include <string>
#include <string_view>

namespace implab {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws if the temporary file cannot be created
  ~AtomicFile();                          // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view data);  // buffered; throws on a write error
  void commit();                      // flush, fsync, rename; throws on failure
  const std::string& path() const { return path_; }

 private:
  void flushBuffer();
  std::string path_, tmp_;
  std::string buffer_;
  int fd_ = -1;
  bool committed_ = false;
};

void writeFileAtomically(const std::string& path, std::string_view contents);

}  // namespace implab
