#include "implab/ffmpeg_encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace implab {

namespace {
constexpr int kStderrTailLines = 8;

// ffmpeg's arguments for one video, after the program name.
std::vector<std::string> ffmpegArguments(const VideoSettings& v, const OutputTarget& target,
                                         const std::string& out) {
  // QImage::Format_RGB32 is a 32-bit 0xffRRGGBB word: B, G, R, X in memory on little-endian.
  constexpr bool little = std::endian::native == std::endian::little;
  std::vector<std::string> a = {"-hide_banner",
                                "-loglevel",
                                "error",
                                "-nostats",
                                "-y",
                                "-f",
                                "rawvideo",
                                "-pix_fmt",
                                little ? "bgr0" : "0rgb",
                                "-video_size",
                                std::to_string(v.width) + "x" + std::to_string(v.height),
                                "-framerate",
                                std::to_string(v.fps),
                                "-i",
                                "pipe:0"};
  auto add = [&a](std::initializer_list<const char*> more) {
    a.insert(a.end(), more.begin(), more.end());
  };
  switch (v.format) {
    case VideoFormat::kMp4:
      // yuv420p: what ordinary players (browsers, phones, QuickTime) decode.
      add({"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-tune", "animation", "-pix_fmt",
           "yuv420p", "-movflags"});
      // A stream cannot seek back to write the index at the start: fragments instead.
      a.push_back((target.kind == TargetKind::kFile) ? "+faststart" : "frag_keyframe+empty_moov");
      add({"-f", "mp4"});
      break;
    case VideoFormat::kWebm:
      add({"-c:v", "libvpx-vp9", "-pix_fmt", "yuv420p", "-crf", "32", "-b:v", "0", "-deadline",
           "realtime", "-cpu-used", "8", "-row-mt", "1", "-f", "webm"});
      break;
    case VideoFormat::kGif:
      // One palette for the whole video, from every frame; ordered dithering keeps the flat
      // colours of the drawing flat and does not crawl from frame to frame.
      add({"-filter_complex",
           "[0:v]split[a][b];[a]palettegen=stats_mode=full[p];"
           "[b][p]paletteuse=dither=bayer:bayer_scale=5",
           "-f", "gif"});
      break;
  }
  a.push_back("file:" + out);  // "file:" so that a name with ':' or a leading '-' is a file
  return a;
}

mode_t newFileMode() {
  // umask can only be read by setting it; once, before threads write files.
  static const mode_t kMask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return 0666 & ~kMask;
}

std::string exitDescription(int status) {
  if (status >= 128) return "killed by signal " + std::to_string(status - 128);
  return "exit status " + std::to_string(status);
}
}  // namespace

std::optional<std::string> findOnPath(const std::string& name) {
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "/usr/local/bin:/usr/bin:/bin";
  size_t begin = 0;
  while (begin <= path.size()) {
    size_t end = path.find(':', begin);
    if (end == std::string::npos) end = path.size();
    const std::string dir = end > begin ? path.substr(begin, end - begin) : ".";
    const std::string candidate = dir + "/" + name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    begin = end + 1;
  }
  return std::nullopt;
}

std::string ffmpegMissingReason() {
  if (findOnPath("ffmpeg")) return "";
  return "--video needs the program ffmpeg, which is not on PATH: install the Debian package "
         "ffmpeg (sudo apt-get install ffmpeg)";
}

FfmpegEncoder::FfmpegEncoder(const std::string& ffmpeg, const VideoSettings& v)
    : settings_(v), target_(resolveOutputTarget(v.path)) {
  try {
    start(ffmpeg);
  } catch (...) {
    if (stderr_fd_ >= 0) ::close(stderr_fd_);
    throw;
  }
}

void FfmpegEncoder::start(const std::string& ffmpeg) {
  // The temporary beside the target (same file system, so the rename is atomic).
  if ((target_.kind == TargetKind::kFile)) {
    tmp_ = target_.resolved + ".tmp-XXXXXX";
    const int fd = ::mkostemp(tmp_.data(), O_CLOEXEC);
    if (fd < 0)
      throw std::runtime_error("cannot write '" + settings_.path + "': " + std::strerror(errno));
    ::close(fd);
  } else {
    tmp_ = target_.resolved;
  }
  args_ = ffmpegArguments(settings_, target_, tmp_);

  // ffmpeg's stderr: an unlinked file, read back only when something fails.
  std::string err_name = (std::filesystem::temp_directory_path() / "implab-ffmpeg-XXXXXX").string();
  stderr_fd_ = ::mkostemp(err_name.data(), O_CLOEXEC);
  if (stderr_fd_ >= 0) ::unlink(err_name.c_str());

  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0)
    failed(std::string("cannot make a pipe: ") + std::strerror(errno));
  stdin_fd_ = pipe_fds[1];

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  if (stderr_fd_ >= 0) posix_spawn_file_actions_adddup2(&actions, stderr_fd_, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  sigaddset(&defaults, SIGINT);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(ffmpeg.c_str()));
  for (std::string& s : args_) argv.push_back(s.data());
  argv.push_back(nullptr);
  const int rc = ::posix_spawn(&pid_, ffmpeg.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(pipe_fds[0]);
  if (rc != 0) {
    pid_ = -1;
    failed("cannot start '" + ffmpeg + "': " + std::strerror(rc));
  }
}

FfmpegEncoder::~FfmpegEncoder() {
  if (!done_) abort();
  if (stderr_fd_ >= 0) ::close(stderr_fd_);
}

void FfmpegEncoder::writeFrame(const void* pixels, size_t bytes) {
  if (done_) throw std::logic_error("FfmpegEncoder::writeFrame after finish or abort");
  if (bytes != size_t(settings_.width) * size_t(settings_.height) * 4)
    throw std::logic_error("FfmpegEncoder::writeFrame: a frame of the wrong size");
  // SIGPIPE blocked while writing, so an ffmpeg that died is an EPIPE here, not our death.
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  const char* p = static_cast<const char*>(pixels);
  size_t left = bytes;
  int err = 0;
  while (left > 0) {
    const ssize_t n = ::write(stdin_fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : EIO;
      break;
    }
    p += n;
    left -= size_t(n);
  }
  if (err == EPIPE) {  // take the pending SIGPIPE before unblocking it
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (err != 0) {
    ::close(stdin_fd_);
    stdin_fd_ = -1;
    const int status = wait();
    failed("ffmpeg stopped after " + std::to_string(frames_) + " frames (" +
           exitDescription(status) + ")");
  }
  ++frames_;
}

void FfmpegEncoder::finish() {
  if (done_) throw std::logic_error("FfmpegEncoder::finish twice");
  ::close(stdin_fd_);
  stdin_fd_ = -1;
  const int status = wait();
  if (status != 0) failed("ffmpeg failed (" + exitDescription(status) + ")");
  if ((target_.kind == TargetKind::kFile)) {
    // ffmpeg has closed the file; make it durable and give it a new file's permissions.
    const int fd = ::open(tmp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0 || ::fchmod(fd, newFileMode()) != 0) {
      const int e = errno;
      if (fd >= 0) ::close(fd);
      failed(std::string("cannot write the video: ") + std::strerror(e));
    }
    ::close(fd);
    if (std::rename(tmp_.c_str(), target_.resolved.c_str()) != 0)
      failed("cannot replace '" + target_.resolved + "': " + std::strerror(errno));
  }
  done_ = true;
}

void FfmpegEncoder::abort() noexcept {
  if (done_) return;
  done_ = true;
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  stdin_fd_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    wait();
  }
  if ((target_.kind == TargetKind::kFile) && !tmp_.empty()) ::unlink(tmp_.c_str());
}

int FfmpegEncoder::wait() {
  if (pid_ <= 0) return 0;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

void FfmpegEncoder::failed(const std::string& what) {
  const std::string tail = stderrTail();
  abort();  // kills ffmpeg if it still runs, removes the temporary
  std::string msg = "cannot write '" + settings_.path + "': " + what;
  if (!tail.empty()) msg += "; ffmpeg said:\n" + tail;
  throw std::runtime_error(msg);
}

std::string FfmpegEncoder::stderrTail() const {
  if (stderr_fd_ < 0) return "";
  std::string all;
  char buf[4096];
  off_t at = 0;
  for (;;) {
    const ssize_t n = ::pread(stderr_fd_, buf, sizeof buf, at);
    if (n <= 0) break;
    all.append(buf, size_t(n));
    at += n;
  }
  while (!all.empty() && (all.back() == '\n' || all.back() == '\r')) all.pop_back();
  size_t start = all.size();
  for (int lines = 0; lines < kStderrTailLines && start != std::string::npos && start > 0; ++lines)
    start = all.rfind('\n', start - 1);
  std::string tail = start == std::string::npos ? all : all.substr(start + 1);
  std::string indented = "  ";
  for (char c : tail) {
    indented += c;
    if (c == '\n') indented += "  ";
  }
  return tail.empty() ? "" : indented;
}

}  // namespace implab
