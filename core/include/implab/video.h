// A run's video: what the user asks for (`run --video FILE --fps N --size WxH --layout L`, or the
// desktop program's Export video dialog), checked in one place before anything runs.
//
// Frame i shows the state at t = i / fps exactly: it is taken every frameStride() steps, so the
// frame rate must divide the step rate 1 / sim.step (50 fps at h = 1e-4 s: one frame per 200
// steps). A video of [t0, t1) holds the frames whose times fall in it, frameCount() of them:
// (t1 − t0) × fps when both ends are frame times.
#pragma once

#include <string>

namespace implab {

enum class VideoFormat {
  kMp4,   // H.264 (libx264), yuv420p, in MP4
  kWebm,  // VP9 (libvpx-vp9), yuv420p, in WebM
  kGif,   // a palette made from the whole video (palettegen + paletteuse)
};

enum class VideoLayout {
  kScene,       // the arm, the wall and the force arrow
  kScenePlots,  // the scene on the left, X, Y and the force growing on the right
};

struct VideoSettings {
  std::string path;                        // FILE.mp4, FILE.webm or FILE.gif
  VideoFormat format = VideoFormat::kMp4;  // from the path's ending (videoFormatForPath)
  int fps = 50;                            // [frames/s]
  int width = 1280, height = 720;          // [px], even
  VideoLayout layout = VideoLayout::kScenePlots;
};

constexpr int kMinVideoFps = 1, kMaxVideoFps = 120;
constexpr int kMinVideoWidth = 160, kMaxVideoWidth = 3840;
constexpr int kMinVideoHeight = 120, kMaxVideoHeight = 2160;
// A GIF's palette is made from every frame, which ffmpeg holds in memory until the end.
constexpr double kMaxGifFrameBytes = 1e9;  // [bytes]

// Each throws ScenarioError (field "video") naming the value and what is allowed.
VideoFormat videoFormatForPath(const std::string& path);  // by its ending: .mp4, .webm, .gif
void parseVideoSize(const std::string& text, int* width, int* height);  // "1280x720"
VideoLayout parseVideoLayout(const std::string& text);                  // "scene", "scene+plots"
const char* videoLayoutName(VideoLayout layout);
const char* videoFormatName(VideoFormat format);  // "H.264 in MP4", ...

// Steps between two frames; throws unless the frame rate divides the step rate.
long frameStride(int fps, double step);
// Step indices of [t0, t1) in the frame grid: the first frame's step and how many frames.
struct FrameRange {
  long first_step = 0;  // a multiple of the stride
  long count = 0;
};
FrameRange frameRange(double t0, double t1, int fps, double step);

// All of the above for a video of `frames` frames at this step, and the GIF's limits (its frame
// delays are hundredths of a second; its frames must fit kMaxGifFrameBytes).
void validate(const VideoSettings& v, double step, long frames);

}  // namespace implab
