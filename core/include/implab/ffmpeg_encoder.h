// Encodes raw frames into a video file by piping them to an ffmpeg child process (Debian's
// ffmpeg package): H.264 (libx264, yuv420p) in MP4, VP9 (libvpx-vp9, yuv420p) in WebM, or a GIF
// whose palette is made from the whole video (palettegen and paletteuse in one filter graph).
//
//   frames ─► pipe ─► ffmpeg -f rawvideo -pix_fmt bgr0|0rgb ... ─► FILE.tmp-XXXXXX ─► rename
//                        └── stderr ─► an unlinked temporary file (quoted when ffmpeg fails)
//
// The file appears only when complete: ffmpeg writes a temporary beside the target, renamed over
// it when ffmpeg exits 0. Special targets follow atomic_file.h's rules (resolveOutputTarget): a
// symlink's file is replaced, a FIFO or character device is written directly (MP4 then fragmented,
// as it cannot seek back). A failure (ffmpeg missing its target, exiting non-zero, dying) throws
// std::runtime_error with ffmpeg's last lines and leaves no file; abort() (a cancelled export)
// kills ffmpeg and removes the temporary. Qt-free: posix_spawn, a pipe, waitpid.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "implab/atomic_file.h"
#include "implab/video.h"

namespace implab {

// The executable `name` on PATH (a regular, executable file), or nothing.
std::optional<std::string> findOnPath(const std::string& name);

// Why a video cannot be made here, or "" when ffmpeg is on PATH: names the Debian package.
std::string ffmpegMissingReason();

class FfmpegEncoder {
 public:
  // Resolves the target, creates the temporary and starts ffmpeg; throws std::runtime_error.
  FfmpegEncoder(const std::string& ffmpeg, const VideoSettings& v);
  ~FfmpegEncoder();  // abort() unless finished
  FfmpegEncoder(const FfmpegEncoder&) = delete;
  FfmpegEncoder& operator=(const FfmpegEncoder&) = delete;

  // One frame of width × height pixels, each a 32-bit word 0xffRRGGBB in the machine's byte order
  // (QImage::Format_RGB32), rows top to bottom without padding. Throws if ffmpeg has stopped.
  void writeFrame(const void* pixels, size_t bytes);
  // Ends the input, waits for ffmpeg and moves the file into place; throws on failure.
  void finish();
  // Kills ffmpeg and removes the temporary; never throws.
  void abort() noexcept;

  long framesWritten() const { return frames_; }
  const OutputTarget& target() const { return target_; }
  // The arguments ffmpeg is started with (after the program name), for messages and tests.
  const std::vector<std::string>& arguments() const { return args_; }

 private:
  void start(const std::string& ffmpeg);
  int wait();  // waits for the child; its exit status, or 128 + signal
  [[noreturn]] void failed(const std::string& what);
  std::string stderrTail() const;

  VideoSettings settings_;
  OutputTarget target_;
  std::string tmp_;  // the file ffmpeg writes (target_.resolved itself for a stream)
  std::vector<std::string> args_;
  pid_t pid_ = -1;
  int stdin_fd_ = -1;   // our end of ffmpeg's standard input
  int stderr_fd_ = -1;  // what ffmpeg printed
  long frames_ = 0;
  bool done_ = false;
};

}  // namespace implab
