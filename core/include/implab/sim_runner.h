// Runs a Simulator on its own thread, in step with wall-clock time × speed (no Qt; the GUI's
// timer thread). MuJoCo's simulate loop is the model, without its globals:
//
//   UI thread                          sim thread (loop)
//   setScenario / reset / pause ─► commands ─► applied between two steps, in order
//   latest() / drainSamples()  ◄── copied under the lock once per wake (about 1 ms)
//
// Pacing: the sim time follows anchor_sim + (now − anchor_wall) · speed; the anchor moves after a
// pause, a speed change or a reset (so nothing jumps), and when one wake's work exceeds its
// budget (10 ms): a machine that cannot keep up falls into slow motion instead of piling up lag,
// and the status says so. The lock is held only to swap the command queue or copy results out.
// Optionally a ghost simulation runs in lockstep: the same scenario with the impedance filter off.
//
// The timeline. Every live change (setScenario, setPerturbation, reset, postEvent) is an Event
// (event.h), applied at the next step boundary on the sim thread and recorded with the
// experiment's step index k; pacing decides when steps run, never what a step computes. The run's
// history (history.h: keyframes plus the events) lets seek() go back to any step since the last
// reset, exactly. While the position is in the past (scrubbed back), stepBy() walks the recorded
// history; resuming, or any live change, branches: the recorded future after k is dropped
// (generation increments, the frame's branch_k says where) and the run continues from k.
//
// For exports and the video: timeline() is the recorded experiment (scenario at t = 0, events,
// range); Timeline::experiment(end_k) turns it into what runToEnd replays headless.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "implab/event.h"
#include "implab/history.h"
#include "implab/simulator.h"

namespace implab {

struct RunnerStatus {
  double t = 0.0;  // sim time [s]
  bool paused = false;
  bool diverged = false;
  std::string message;        // the divergence, when there is one
  double speed = 1.0;         // requested real-time factor
  double measured_rtf = 0.0;  // achieved over the last half second
  bool slow_motion = false;   // could not keep up with the requested speed lately
  std::string plant;          // plantDescription() of the running scenario
  long steps = 0;
  // The timeline, in the experiment's step indices k.
  long position_k = 0;       // where the simulation is
  long latest_k = 0;         // the furthest step of the current branch
  long start_k = 0;          // the last reset (the timeline starts there)
  long generation = 0;       // +1 at every branch and restart
  long scenario_serial = 0;  // +1 whenever a seek or restart replaced the running scenario
  size_t history_bytes = 0;  // keyframes and events
  size_t events = 0;         // recorded on the current branch
  bool scrubbed() const { return position_k < latest_k; }
};

struct RunnerSample {
  Snapshot main;
  bool has_ghost = false;
  Snapshot ghost;
  long k = 0;  // the experiment's step index of this sample
};

// The recorded experiment of the current branch.
struct Timeline {
  Scenario initial;           // the scenario at t = 0 (k = 0)
  std::vector<Event> events;  // every live change since, with its k, sorted
  long start_k = 0, latest_k = 0, position_k = 0;
  double step = 1e-4;  // h [s] (events cannot change it)
  // What runToEnd replays to reproduce steps 0..end_k: the initial scenario with
  // sim.duration = end_k·h and the events up to end_k.
  Experiment experiment(long end_k) const;
};

// One frame's worth, copied under one lock (so a branch and the samples agree).
struct RunnerFrame {
  std::vector<RunnerSample> samples;  // since the last pull, of the current branch
  Snapshot latest;
  std::optional<Snapshot> ghost;
  RunnerStatus status;
  long branch_k = -1;  // ≥ 0: a branch happened since the last pull, at this k (the lowest)
};

class SimRunner {
 public:
  static constexpr double kMinSpeed = 0.01, kMaxSpeed = 100.0;
  static constexpr size_t kMaxBufferedSamples = 200000;  // undrained samples kept, newest

  // Validates (throws ScenarioError) and starts the thread.
  explicit SimRunner(const Scenario& sc, bool start_paused = false);
  ~SimRunner();
  SimRunner(const SimRunner&) = delete;
  SimRunner& operator=(const SimRunner&) = delete;

  // ---- commands: thread-safe, applied in order between two steps ---------------------------
  // Live changes: each becomes an Event, applied at the next step boundary and recorded.
  void setScenario(const Scenario& sc);  // the keys that differ; validated first: throws
  void setPerturbation(const Perturbation& p);
  void reset();
  void postEvent(const Event& e);  // e.step is ignored: the event applies at the current k
  // A new experiment: sc at t = 0, the history cleared; `scheduled` events (a scenario file's)
  // are applied and recorded when the run reaches their step.
  void restart(const Scenario& sc, std::vector<Event> scheduled = {});
  void setPaused(bool paused);  // resuming while scrubbed back branches
  void togglePause();
  void stepOnce() { stepBy(1); }
  // While paused: n steps forward (through the recorded history first, then new steps) or back.
  void stepBy(long n);
  // Scrubbing: go to step k (clamped to [start_k, latest_k]) and pause.
  void seek(long k);
  void seekToStart();
  void seekToLatest();
  void setSpeed(double speed);  // clamped to [kMinSpeed, kMaxSpeed]
  void setGhost(bool on);
  // As fast as possible instead of following the wall clock (benchmarks, soak tests).
  void setUnpaced(bool unpaced);
  // Blocks until every command posted before it has been applied and its result published: the
  // reads below (latest, status, appliedScenario, ...) then show it.
  void sync();

  // ---- reads ----------------------------------------------------------------------------------
  Snapshot latest() const;
  std::optional<Snapshot> latestGhost() const;
  std::vector<RunnerSample> drainSamples();  // every 1 ms of sim time since the last call
  RunnerFrame pull();  // samples, latest, ghost and status at once (the GUI's frame)
  RunnerStatus status() const;
  Timeline timeline() const;
  Scenario scenario() const;         // the latest one set (possibly not applied yet)
  Scenario appliedScenario() const;  // the one the simulation runs now
  long commandsPosted() const { return posted_; }
  long commandsApplied() const { return applied_count_; }

 private:
  void post(std::function<void()> command);
  void loop();
  // Sim thread only.
  bool stepAll(std::vector<RunnerSample>* out);
  void rebuildGhost();
  void applyLive(Event e);           // a live change at k_: branch if needed, apply, record
  void applyToSims(const Event& e);  // to the simulation and the ghost
  void branch();                     // drop the recorded future after k_
  void seekTo(long k);
  void beginHistory();  // k = 0 of a new experiment
  Keyframe keyframe() const;
  void publishTimeline();  // events and range into timeline_, under mtx_
  static Scenario ghostScenario(const Scenario& sc);

  // Owned by the sim thread.
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<Simulator> ghost_;
  History history_;
  std::vector<Event> scheduled_;  // a scenario file's events not reached yet, sorted
  size_t next_scheduled_ = 0;
  long k_ = 0, latest_k_ = 0, start_k_ = 0;
  long generation_ = 0, scenario_serial_ = 0;
  bool paused_ = false, unpaced_ = false, reanchor_ = true;
  bool scenario_changed_ = false;  // publish applied_ and the plant's name on the next wake
  long sample_every_ = 1;          // steps between samples, from the running scenario's step
  double speed_ = 1.0;
  Perturbation perturbation_;

  // Shared, under mtx_.
  mutable std::mutex mtx_;
  std::condition_variable wake_;
  std::vector<std::function<void()>> commands_;
  // sync() waiters whose commands ran in this pass of the loop, released once it has published
  // (the runner thread's alone).
  std::vector<std::shared_ptr<std::promise<void>>> synced_;
  Snapshot latest_;
  std::optional<Snapshot> latest_ghost_;
  std::vector<RunnerSample> samples_;
  RunnerStatus status_;
  Scenario requested_, applied_;
  Timeline timeline_;
  long pending_branch_k_ = -1;

  std::atomic<bool> quit_{false};
  std::atomic<long> posted_{0}, applied_count_{0};
  std::thread thread_;
};

}  // namespace implab
