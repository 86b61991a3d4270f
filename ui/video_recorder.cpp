#include "video_recorder.h"

#include <QElapsedTimer>
#include <QString>
#include <algorithm>
#include <stdexcept>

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

bool VideoRecorder::add(const Snapshot& s, const Simulator& sim) {
  if (sim.appliedRevision() != revision_) {
    revision_ = sim.appliedRevision();
    renderer_.setScenario(sim.applied());
  }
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
  // The events' steps count from the experiment's start, through its resets.
  long resets = 0, last_reset = 0;
  for (const Event& e : r.events)
    if (e.kind == Event::Kind::kReset) ++resets, last_reset = std::max(last_reset, e.step);
  Scenario sc = r.scenario;
  sc.sim.duration = double(last_reset) * sc.sim.step + t1;
  Simulator sim(sc);
  VideoRecorder rec(v, sc, t0, t1, ffmpeg);
  RunOptions opts;
  opts.sample = sc.sim.step;  // every step is a row: the start and each reset give one at step 0
  opts.events = &r.events;    // the experiment as it was run, live changes included
  bool cancelled = false;
  long starts = 0;
  opts.on_row = [&](const Snapshot& s) {
    if (s.step == 0) ++starts;
    if (starts <= resets) return;  // a run before the last reset
    if (rec.add(s, sim)) cancelled = progress && !progress(rec.frames(), rec.frameTotal());
  };
  opts.on_step = [&](const Snapshot&) {
    return !cancelled && !rec.complete();  // nothing after the last frame is needed
  };
  const RunResult run = runToEnd(sim, opts);
  ReplayResult out;
  out.frames = rec.frames();
  if (cancelled) {
    rec.abort();
  } else if (!rec.complete()) {
    rec.abort();
    throw std::runtime_error(
        "the replayed run ended at t = " + QString::number(run.t_end, 'g', 6).toStdString() +
        " s, before the video's range did" +
        (run.diverged ? " (" + run.message + ")" : std::string()) + "; no video was written");
  } else {
    rec.finish();
    out.written = true;
  }
  out.seconds = clock.nsecsElapsed() * 1e-9;
  return out;
}

}  // namespace implab::ui
