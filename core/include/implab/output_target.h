// Where an output file really goes, by the project's rules for special targets:
//   - a symbolic link is followed: the file it names is replaced atomically, the link stays;
//   - a FIFO or a character device (a pipe, /dev/stdout) is written directly, as a stream;
//   - a directory, or a path whose folder does not exist, is refused.
// A writer that cannot write through AtomicFile itself (ffmpeg writes the video) asks here for the
// resolved path and whether it is a regular file (temporary beside it, then rename) or a stream.
#pragma once

#include <string>

namespace implab {

struct OutputTarget {
  std::string path;     // the file to write, links resolved
  bool regular = true;  // a regular file, existing or to be created; false: a stream
};

// Throws std::runtime_error "cannot write 'PATH': REASON" for a refused target.
OutputTarget resolveOutputTarget(const std::string& path);

}  // namespace implab
