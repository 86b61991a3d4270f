// The one writer of every output file (CSV and JSON records, figures, screenshots, scenario files,
// statistics). What it does depends on what the path names once symbolic links are followed
// (chains too, up to 40 links):
//   - nothing yet, or a regular file: the data goes to a temporary file beside it, which is
//     flushed to disk and renamed over it only on commit(), so the file is complete or absent and
//     a failure leaves any earlier file untouched. Through a link the temporary sits beside the
//     link's final target and replaces that; the link stays a link. A replaced file keeps its
//     permissions; a new one gets 0666 less the umask.
//   - a FIFO, a character or block device or any other non-regular file: it is opened for writing
//     as it is (nothing is created, truncated or renamed) and the data goes straight to it, in
//     blocks of 64 KiB as it is written; a FIFO blocks until a reader opens it, as the shell's
//     `>` does. What was written before a failure cannot be taken back. An open descriptor of the
//     process (/dev/stdout, /dev/fd/N, /proc/self/fd/N) is written in place too, whatever it is.
//   - a directory, a path in a folder that does not exist, a link loop: an error, nothing created.
// Every failure throws std::runtime_error "cannot write 'PATH': reason" with the path as given.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace implab {

enum class TargetKind {
  kFile,     // missing or a regular file (through links or not): replaced atomically
  kSpecial,  // FIFO, device, ...: written in place
};

struct OutputTarget {
  std::string resolved;  // the path with every symbolic link followed
  TargetKind kind = TargetKind::kFile;
};

// What writing to `path` would do, without creating or opening anything; throws the writer's
// errors (a directory, a missing folder, a link loop, ...). Lets a caller refuse a bad path before
// a long run, or decide whether a record belongs beside the file.
OutputTarget resolveOutputTarget(const std::string& path);

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws if the target cannot be opened or created
  ~AtomicFile();                          // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view data);  // buffered; throws on a write error
  void commit();                      // flush, then fsync and rename (or close); throws on failure
  const std::string& path() const { return path_; }
  // True when the output is (or becomes) a regular file, directly or through links; false for a
  // FIFO, a device, ...
  bool isFile() const { return target_.kind == TargetKind::kFile; }

 private:
  void flushBuffer();
  std::string path_, tmp_;
  OutputTarget target_;
  std::string buffer_;
  int fd_ = -1;
  unsigned mode_ = 0;  // permissions of the file being replaced, or 0 for a new file
  bool committed_ = false;
  int pending_slot_ = -1;  // in removePendingTemporaries()'s table while the temporary exists
};

// A streamed output named on a command line: a file (AtomicFile's rules) or "-" for standard
// output. The CLI's run, sweep and merge stream their rows through it.
class OutputStream {
 public:
  explicit OutputStream(const std::string& path);  // throws as AtomicFile does
  ~OutputStream();
  void write(std::string_view data);  // buffered; throws on a write error
  void commit();                      // AtomicFile::commit, or standard output flushed; throws
  bool toStdout() const { return !file_; }
  bool isFile() const { return file_ && file_->isFile(); }  // a record may go beside it

 private:
  std::unique_ptr<AtomicFile> file_;  // null: standard output
  std::string buffer_;                // standard output's
};

// One whole output: AtomicFile, write, commit.
void writeFileAtomically(const std::string& path, std::string_view contents);

// A file a command names: one it reads or one it writes, and what it is to the user ("--scenario",
// "the record beside --csv"); remedy is what to do about a clash (default: "give <what> another
// file").
struct NamedFile {
  std::string path;
  std::string what;
  std::string remedy = {};
};

// Whether two paths name the same regular file, however each is spelt (relative or absolute, "..",
// symbolic links followed, hard links): for files that exist, by their identity; for files not
// there yet, by their paths made absolute with the links of their folders followed. A path that is
// empty, "-", or names a FIFO, a device or a directory is never the same file as another.
bool sameFile(const std::string& a, const std::string& b);

// Refuses, before anything is written, an output that is the same file (sameFile) as one of the
// inputs or as another output; throws std::invalid_argument naming both and the remedy:
//   --csv 'tune.json' is the file of --scenario: writing it would replace it; give --csv ...
//   --csv and --json are both 'x.csv': one would replace the other; give ...
void refuseSameFiles(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs);

// Removes the temporary file of every AtomicFile not yet committed or destroyed. Async-signal-safe
// (unlink(2) only, over a fixed table): for a front end's SIGINT / SIGTERM handler, so that an
// interrupted run leaves the user's files as they were and no partial temporary beside them.
// (Destructors do the same on every other way out.)
void removePendingTemporaries() noexcept;

}  // namespace implab
