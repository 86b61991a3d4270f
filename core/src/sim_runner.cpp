#include "implab/sim_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>

namespace implab {

namespace {
using Clock = std::chrono::steady_clock;
constexpr auto kWakePeriod = std::chrono::milliseconds(1);
constexpr auto kWorkBudget = std::chrono::milliseconds(10);  // per wake, then slow motion
constexpr double kSamplePeriod = 1e-3;                       // [s] of sim time
constexpr double kRtfWindow = 0.5;                           // [s] of wall time

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

long sampleEvery(const Scenario& sc) {
  return std::max(1L, std::lround(kSamplePeriod / sc.sim.step));
}
}  // namespace

Scenario SimRunner::ghostScenario(const Scenario& sc) {
  Scenario g = sc;
  g.impedance.enabled = false;
  return g;
}

SimRunner::SimRunner(const Scenario& sc, bool start_paused)
    : sim_(std::make_unique<Simulator>(sc)),
      paused_(start_paused),
      sample_every_(sampleEvery(sc)),
      requested_(sc),
      applied_(sc) {
  latest_ = sim_->snapshot();
  status_.paused = paused_;
  status_.plant = plantDescription(sc);
  samples_.push_back({latest_, false, {}});
  thread_ = std::thread([this] { loop(); });
}

SimRunner::~SimRunner() {
  quit_ = true;
  wake_.notify_all();
  thread_.join();
}

void SimRunner::post(std::function<void()> command) {
  {
    std::lock_guard<std::mutex> lk(mtx_);
    commands_.push_back(std::move(command));
    ++posted_;
  }
  wake_.notify_all();
}

void SimRunner::setScenario(const Scenario& sc) {
  validate(sc);
  {
    std::lock_guard<std::mutex> lk(mtx_);
    requested_ = sc;
  }
  post([this, sc] {
    sim_->setScenario(sc);
    if (ghost_) ghost_->setScenario(ghostScenario(sc));
    sample_every_ = sampleEvery(sc);
    scenario_changed_ = true;
    reanchor_ = true;  // a new step size or plant must not make the clock jump
  });
}

void SimRunner::setPerturbation(const Perturbation& p) {
  post([this, p] {
    perturbation_ = p;
    sim_->setPerturbation(p);
    if (ghost_) ghost_->setPerturbation(p);
  });
}

void SimRunner::reset() {
  post([this] {
    sim_->reset();
    if (ghost_) ghost_->reset();
    reanchor_ = true;
    std::lock_guard<std::mutex> lk(mtx_);
    samples_.clear();
    samples_.push_back({sim_->snapshot(), bool(ghost_), ghost_ ? ghost_->snapshot() : Snapshot{}});
  });
}

void SimRunner::setPaused(bool paused) {
  post([this, paused] {
    paused_ = paused;
    reanchor_ = true;
  });
}

void SimRunner::togglePause() {
  post([this] {
    paused_ = !paused_;
    reanchor_ = true;
  });
}

void SimRunner::stepOnce() {
  post([this] {
    std::vector<RunnerSample> out;
    stepAll(&out);
    std::lock_guard<std::mutex> lk(mtx_);
    samples_.insert(samples_.end(), out.begin(), out.end());
  });
}

void SimRunner::setSpeed(double speed) {
  const double s = std::clamp(std::isfinite(speed) ? speed : 1.0, kMinSpeed, kMaxSpeed);
  post([this, s] {
    speed_ = s;
    reanchor_ = true;
  });
}

void SimRunner::setGhost(bool on) {
  post([this, on] {
    if (on && !ghost_) rebuildGhost();
    if (!on) ghost_.reset();
  });
}

void SimRunner::setUnpaced(bool unpaced) {
  post([this, unpaced] {
    unpaced_ = unpaced;
    reanchor_ = true;
  });
}

void SimRunner::sync() {
  auto done = std::make_shared<std::promise<void>>();
  std::future<void> f = done->get_future();
  post([done] { done->set_value(); });
  f.wait();
}

// The ghost starts where the main run started and catches up with it, so both show the same
// instant; live changes made before it was switched on are not replayed.
void SimRunner::rebuildGhost() {
  ghost_ = std::make_unique<Simulator>(ghostScenario(sim_->scenario()));
  ghost_->setPerturbation(perturbation_);
  const long target = sim_->snapshot().step;
  while (ghost_->snapshot().step < target && ghost_->step()) {
  }
}

bool SimRunner::stepAll(std::vector<RunnerSample>* out) {
  if (sim_->status() == SimStatus::kDiverged) return false;
  const bool ok = sim_->step();
  if (ghost_) ghost_->step();  // a diverged ghost just stops; the main run goes on
  const Snapshot& s = sim_->snapshot();
  if (ok && s.step % sample_every_ == 0)
    out->push_back({s, bool(ghost_), ghost_ ? ghost_->snapshot() : Snapshot{}});
  if (!ok) paused_ = true;  // MuJoCo's way: stop and say so, never crash
  return ok;
}

void SimRunner::loop() {
  auto anchor_wall = Clock::now();
  double anchor_sim = sim_->snapshot().t;
  auto rtf_wall = anchor_wall;
  double rtf_sim = anchor_sim, measured_rtf = 0.0;
  auto last_slow = Clock::time_point{};
  std::vector<RunnerSample> produced;
  std::vector<std::function<void()>> todo;

  while (!quit_) {
    // 1. Commands, in the order they were posted.
    {
      std::lock_guard<std::mutex> lk(mtx_);
      todo.swap(commands_);
    }
    for (auto& c : todo) {
      ++applied_count_;  // before: a sync() command wakes its waiter from inside c()
      c();
    }
    todo.clear();

    // 2. Advance to where the wall clock says the simulation should be.
    const auto now = Clock::now();
    if (reanchor_) {
      anchor_wall = now;
      anchor_sim = sim_->snapshot().t;
      reanchor_ = false;
    }
    if (!paused_) {
      const double target = anchor_sim + seconds(now - anchor_wall) * speed_;
      const auto budget_end = now + kWorkBudget;
      long n = 0;
      while ((unpaced_ || sim_->snapshot().t < target) && stepAll(&produced)) {
        if (++n % 32 == 0 && Clock::now() > budget_end) {
          if (!unpaced_) last_slow = Clock::now();
          anchor_wall = Clock::now();  // slow motion: forget the lag instead of chasing it
          anchor_sim = sim_->snapshot().t;
          break;
        }
      }
    }
    const auto after = Clock::now();
    if (seconds(after - rtf_wall) >= kRtfWindow) {
      measured_rtf = (sim_->snapshot().t - rtf_sim) / seconds(after - rtf_wall);
      rtf_wall = after;
      rtf_sim = sim_->snapshot().t;
    }

    // 3. Publish copies for the UI.
    {
      std::lock_guard<std::mutex> lk(mtx_);
      latest_ = sim_->snapshot();
      latest_ghost_ = ghost_ ? std::optional<Snapshot>(ghost_->snapshot()) : std::nullopt;
      samples_.insert(samples_.end(), produced.begin(), produced.end());
      if (samples_.size() > kMaxBufferedSamples)
        samples_.erase(samples_.begin(), samples_.end() - kMaxBufferedSamples);
      status_.t = latest_.t;
      status_.steps = latest_.step;
      status_.paused = paused_;
      status_.diverged = sim_->status() == SimStatus::kDiverged;
      status_.message = sim_->statusMessage();
      status_.speed = speed_;
      status_.measured_rtf = paused_ ? 0.0 : measured_rtf;
      status_.slow_motion = !paused_ && seconds(after - last_slow) < 1.0;
      if (scenario_changed_) {  // a copy of the scenario only when it changed, not every wake
        status_.plant = plantDescription(sim_->scenario());
        applied_ = sim_->scenario();
        scenario_changed_ = false;
      }
    }
    produced.clear();

    // 4. Sleep until the next wake, or until a command arrives.
    std::unique_lock<std::mutex> lk(mtx_);
    if (unpaced_ && !paused_) continue;
    wake_.wait_for(lk, kWakePeriod, [this] { return quit_ || !commands_.empty(); });
  }
}

Snapshot SimRunner::latest() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return latest_;
}

std::optional<Snapshot> SimRunner::latestGhost() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return latest_ghost_;
}

std::vector<RunnerSample> SimRunner::drainSamples() {
  std::vector<RunnerSample> out;
  std::lock_guard<std::mutex> lk(mtx_);
  out.swap(samples_);
  return out;
}

RunnerStatus SimRunner::status() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return status_;
}

Scenario SimRunner::scenario() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return requested_;
}

Scenario SimRunner::appliedScenario() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return applied_;
}

}  // namespace implab
