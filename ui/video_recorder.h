// A run's video while it is simulated: every step's snapshot goes in (add), and each step of the
// frame grid inside [t0, t1) becomes a frame, drawn by FrameRenderer and piped to ffmpeg by
// FfmpegEncoder. Rendering is offline: as fast as the machine draws, never paced by the clock.
// Shared by `impedance-lab-cli run --video` and the desktop program's Export video, which replays
// the run headless (recordReplay).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "frame_renderer.h"
#include "implab/ffmpeg_encoder.h"
#include "implab/run.h"
#include "implab/video.h"

namespace implab::ui {

class VideoRecorder {
 public:
  // Starts ffmpeg (ffmpeg: its path); throws std::runtime_error if the target is refused or
  // ffmpeg does not start, ScenarioError if the settings are invalid for this scenario.
  VideoRecorder(const VideoSettings& v, const Scenario& sc, double t0, double t1,
                const std::string& ffmpeg);
  ~VideoRecorder();  // aborts (no file) unless finished

  // Returns true when this snapshot made a frame. Throws std::runtime_error if ffmpeg fails.
  // The scene, its header and the predicted force are drawn with sim's values in force: a live
  // change or a ramp (moving the wall, a new Kt) shows from its step on.
  bool add(const Snapshot& s, const Simulator& sim);

  long frames() const { return frames_; }
  long frameTotal() const { return range_.count; }
  bool complete() const { return frames_ >= range_.count; }
  double drawSeconds() const { return draw_s_; }  // [s] spent drawing frames

  void finish();          // the file appears; throws std::runtime_error with ffmpeg's last lines
  void abort() noexcept;  // no file, no temporary

 private:
  VideoSettings settings_;
  long stride_;
  FrameRange range_;
  FrameRenderer renderer_;
  FfmpegEncoder encoder_;
  long frames_ = 0;
  long revision_ = -1;  // of the Simulator's values in force the renderer has
  double draw_s_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// The desktop program's replay

// What a replay runs from: the scenario at t = 0. (The timeline's events join it here: this is
// the one place a replayed run's inputs come from.)
struct Replay {
  Scenario scenario;          // at t = 0
  std::vector<Event> events;  // the live changes, replayed at their steps (the timeline's)
};

struct ReplayResult {
  bool written = false;  // false: cancelled, nothing left behind
  long frames = 0;
  double seconds = 0.0;  // [s] of wall clock
};

// Replays `r` headless with its own Simulator from t = 0 to t1 and records [t0, t1). With resets
// among the events, the run recorded is the one after the last reset (the one the timeline
// shows), its t from 0 again; the replay runs through the runs before it. A replay that ends
// before t1 (it diverged) writes nothing and throws std::runtime_error saying where it ended.
// progress(frames done, frames in all) after each frame; returning false cancels. Throws
// ScenarioError for bad settings, std::runtime_error when the file cannot be written.
ReplayResult recordReplay(const Replay& r, const VideoSettings& v, double t0, double t1,
                          const std::string& ffmpeg,
                          const std::function<bool(long done, long total)>& progress);

}  // namespace implab::ui
