#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

#include "implab/run.h"
#include "implab/scenario.h"
#include "implab/video.h"

namespace implab {

namespace {
[[noreturn]] void refuseVideo(const std::string& message) { throw ScenarioError("video", message); }

std::string join(const std::vector<int>& v, const char* last_sep) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += i + 1 == v.size() ? last_sep : ", ";
    out += std::to_string(v[i]);
  }
  return out;
}
}  // namespace

VideoFormat videoFormatForPath(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".mp4") return VideoFormat::kMp4;
  if (ext == ".webm") return VideoFormat::kWebm;
  if (ext == ".gif") return VideoFormat::kGif;
  refuseVideo("--video = '" + path + "' must end in .mp4 (H.264), .webm (VP9) or .gif");
}

void parseVideoSize(const std::string& text, int* width, int* height) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  const bool parsed = std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) == 3 && x == 'x';
  std::ostringstream allowed;
  allowed << "WIDTHxHEIGHT in pixels, both even, width " << kMinVideoWidth << " to "
          << kMaxVideoWidth << " and height " << kMinVideoHeight << " to " << kMaxVideoHeight
          << " (e.g. 1280x720, 640x360)";
  if (!parsed || w < kMinVideoWidth || w > kMaxVideoWidth || h < kMinVideoHeight ||
      h > kMaxVideoHeight || w % 2 != 0 || h % 2 != 0)
    refuseVideo("--size = '" + text + "' must be " + allowed.str());
  *width = w;
  *height = h;
}

VideoLayout parseVideoLayout(const std::string& text) {
  if (text == "scene") return VideoLayout::kScene;
  if (text == "scene+plots") return VideoLayout::kScenePlots;
  refuseVideo("--layout = '" + text + "' must be scene or scene+plots");
}

const char* videoLayoutName(VideoLayout layout) {
  return layout == VideoLayout::kScene ? "scene" : "scene+plots";
}

const char* videoFormatName(VideoFormat format) {
  switch (format) {
    case VideoFormat::kMp4: return "H.264 in MP4";
    case VideoFormat::kWebm: return "VP9 in WebM";
    case VideoFormat::kGif: return "GIF";
  }
  return "?";
}

long frameStride(int fps, double step) {
  if (fps < kMinVideoFps || fps > kMaxVideoFps)
    refuseVideo("--fps = " + std::to_string(fps) + " is out of range: allowed " +
                std::to_string(kMinVideoFps) + " to " + std::to_string(kMaxVideoFps) + " frames/s");
  const double ratio = 1.0 / (fps * step);
  const double stride = std::round(ratio);
  if (stride >= 1.0 && std::abs(ratio - stride) <= 1e-6 * stride) return long(stride);
  // Say which rates would do: the divisors of the step rate in the usual range.
  const double rate = 1.0 / step;
  std::vector<int> fit;
  for (int f = 10; f <= kMaxVideoFps; ++f) {
    const double r = rate / f;
    if (std::abs(r - std::round(r)) <= 1e-6 * r) fit.push_back(f);
  }
  std::ostringstream os;
  os << "--fps = " << fps << " does not divide the step rate of " << rate
     << " steps/s (sim.step = " << step << " s): a frame must be a whole number of steps, not "
     << ratio << "; frame rates from 10 to 120 that fit: ";
  os << (fit.empty() ? std::string("none from 10 to 120 (change sim.step)") : join(fit, " or "));
  refuseVideo(os.str());
}

FrameRange frameRange(double t0, double t1, int fps, double step) {
  const long stride = frameStride(fps, step);
  const long k0 = std::max(0L, std::lround(t0 / step));
  const long k1 = stepCount(t1, step);  // as runToEnd counts the run's steps
  FrameRange r;
  r.first_step = (k0 + stride - 1) / stride * stride;
  r.count = r.first_step < k1 ? (k1 - r.first_step + stride - 1) / stride : 0;
  return r;
}

void validate(const VideoSettings& v, double step, long frames) {
  if (v.format != videoFormatForPath(v.path))
    refuseVideo("--video = '" + v.path + "': its ending does not match the format");
  int w = 0, h = 0;
  parseVideoSize(std::to_string(v.width) + "x" + std::to_string(v.height), &w, &h);
  frameStride(v.fps, step);
  if (v.format != VideoFormat::kGif) return;
  if (100 % v.fps != 0)
    refuseVideo(
        "--fps = " + std::to_string(v.fps) +
        " cannot be kept by a GIF, whose frame delays are hundredths of a second: use 10, 20, "
        "25 or 50 (or an MP4 or WebM)");
  const double bytes = double(frames) * v.width * v.height * 4.0;
  if (bytes > kMaxGifFrameBytes) {
    std::ostringstream os;
    os.precision(3);
    os << "a GIF's palette is made from all its frames, which ffmpeg keeps in memory: " << frames
       << " frames of " << v.width << "x" << v.height << " need " << bytes / 1e9
       << " GB, more than the " << kMaxGifFrameBytes / 1e9
       << " GB allowed; use a smaller --size (e.g. 640x360), a lower --fps, a shorter run, or an "
          "MP4";
    refuseVideo(os.str());
  }
}

}  // namespace implab
