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
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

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
};

struct RunnerSample {
  Snapshot main;
  bool has_ghost = false;
  Snapshot ghost;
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
  void setScenario(const Scenario& sc);  // validated here first: throws, queuing nothing
  void setPerturbation(const Perturbation& p);
  void reset();
  void setPaused(bool paused);
  void togglePause();
  void stepOnce();              // one control step (meant for when paused)
  void setSpeed(double speed);  // clamped to [kMinSpeed, kMaxSpeed]
  void setGhost(bool on);
  // As fast as possible instead of following the wall clock (benchmarks, soak tests).
  void setUnpaced(bool unpaced);
  // Blocks until every command posted before it has been applied.
  void sync();

  // ---- reads ----------------------------------------------------------------------------------
  Snapshot latest() const;
  std::optional<Snapshot> latestGhost() const;
  std::vector<RunnerSample> drainSamples();  // every 1 ms of sim time since the last call
  RunnerStatus status() const;
  Scenario scenario() const;         // the latest one set (possibly not applied yet)
  Scenario appliedScenario() const;  // the one the simulation runs now
  long commandsPosted() const { return posted_; }
  long commandsApplied() const { return applied_count_; }

 private:
  void post(std::function<void()> command);
  void loop();
  bool stepAll(std::vector<RunnerSample>* out);  // sim thread only
  void rebuildGhost();                           // sim thread only
  static Scenario ghostScenario(const Scenario& sc);

  // Owned by the sim thread.
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<Simulator> ghost_;
  bool paused_ = false, unpaced_ = false, reanchor_ = true;
  bool scenario_changed_ = false;  // publish applied_ and the plant's name on the next wake
  long sample_every_ = 1;          // steps between samples, from the running scenario's step
  double speed_ = 1.0;
  Perturbation perturbation_;

  // Shared, under mtx_.
  mutable std::mutex mtx_;
  std::condition_variable wake_;
  std::vector<std::function<void()>> commands_;
  Snapshot latest_;
  std::optional<Snapshot> latest_ghost_;
  std::vector<RunnerSample> samples_;
  RunnerStatus status_;
  Scenario requested_, applied_;

  std::atomic<bool> quit_{false};
  std::atomic<long> posted_{0}, applied_count_{0};
  std::thread thread_;
};

}  // namespace implab
