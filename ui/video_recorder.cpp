#include "video_recorder.h"

#include <QElapsedTimer>

namespace implab::ui {

namespace {
FrameRange checkedRange(const VideoSettings& v, const Scenario& sc, double t0, double t1) {
  const FrameRange r = frameRange(t0, t1, v.fps, sc.sim.step);
  validate(v, sc.sim.step, r.count);
  return r;
}
}  // namespace

VideoRecorder::VideoRecorder(const VideoSettings& v, const Scenario& sc, double t0, double t1,
                             const std::string& ffmpeg)
    : settings_(v),
      stride_(frameStride(v.fps, sc.sim.step)),
      range_(checkedRange(v, sc, t0, t1)),
      renderer_(sc, QSize(v.width, v.height), v.layout, t0, t1),
      encoder_(ffmpeg, v) {}

VideoRecorder::~VideoRecorder() = default;  // the encoder aborts unless finished

bool VideoRecorder::add(const Snapshot& s) {
  renderer_.add(s);
  if (complete() || s.step < range_.first_step || s.step % stride_ != 0) return false;
  QElapsedTimer clock;
  clock.start();
  const QImage& frame = renderer_.render();
  draw_s_ += clock.nsecsElapsed() * 1e-9;
  encoder_.writeFrame(frame.constBits(), size_t(frame.sizeInBytes()));
  ++frames_;
  return true;
}

void VideoRecorder::finish() { encoder_.finish(); }

void VideoRecorder::abort() noexcept { encoder_.abort(); }

ReplayResult recordReplay(const Replay& r, const VideoSettings& v, double t0, double t1,
                          const std::string& ffmpeg,
                          const std::function<bool(long, long)>& progress) {
  QElapsedTimer clock;
  clock.start();
  Scenario sc = r.scenario;
  sc.sim.duration = t1;
  Simulator sim(sc);
  VideoRecorder rec(v, sc, t0, t1, ffmpeg);
  RunOptions opts;
  opts.sample = sc.sim.step;  // no rows are asked for
  opts.events = &r.events;    // the experiment as it was run, live changes included
  bool cancelled = false;
  opts.on_step = [&](const Snapshot& s) {
    if (!rec.add(s)) return true;
    cancelled = progress && !progress(rec.frames(), rec.frameTotal());
    return !cancelled && !rec.complete();  // nothing after the last frame is needed
  };
  runToEnd(sim, opts);
  ReplayResult out;
  out.frames = rec.frames();
  if (cancelled) {
    rec.abort();
  } else {
    rec.finish();
    out.written = true;
  }
  out.seconds = clock.nsecsElapsed() * 1e-9;
  return out;
}

}  // namespace implab::ui
