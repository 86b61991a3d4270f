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
  samples_.push_back({latest_, false, {}, 0});
  beginHistory();
  thread_ = std::thread([this] { loop(); });
}

Experiment Timeline::experiment(long end_k) const {
  Experiment e;
  e.scenario = initial;
  // k·h as the decimal the user would write (58.7476 s, not 58.747600000000006); stepCount gives
  // back exactly end_k steps from it.
  e.scenario.sim.duration = onDecimalGrid(static_cast<double>(end_k) * step, stepDecimals(step));
  for (const Event& ev : events)
    if (ev.step <= end_k) e.events.push_back(ev);
  return e;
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
  Event e;
  {
    std::lock_guard<std::mutex> lk(mtx_);
    e = diffEvent(requested_, sc);
    if (e.set.empty()) return;  // nothing changes: no event
    checkLiveKeys(e, "live change");
    requested_ = sc;
  }
  post([this, e] { applyLive(e); });
}

void SimRunner::setPerturbation(const Perturbation& p) {
  const Event e = Event::perturbation(p);
  post([this, e] { applyLive(e); });
}

void SimRunner::reset() {
  post([this] { applyLive(Event::reset()); });
}

void SimRunner::postEvent(const Event& e) {
  if (e.kind == Event::Kind::kSet) {
    checkLiveKeys(e, "event");
    std::lock_guard<std::mutex> lk(mtx_);
    const Scenario next = applySet(requested_, e);  // throws for a bad key or value
    validate(next);
    requested_ = next;
  }
  post([this, e] { applyLive(e); });
}

void SimRunner::restart(const Scenario& sc, std::vector<Event> scheduled) {
  validate(sc);
  {
    std::lock_guard<std::mutex> lk(mtx_);
    requested_ = sc;
  }
  post([this, sc, scheduled = std::move(scheduled)] {
    sim_ = std::make_unique<Simulator>(sc);
    if (ghost_) ghost_ = std::make_unique<Simulator>(ghostScenario(sc));
    perturbation_ = Perturbation{};
    sample_every_ = sampleEvery(sc);
    scheduled_ = scheduled;
    next_scheduled_ = 0;
    k_ = latest_k_ = start_k_ = 0;
    ++generation_;
    scenario_changed_ = true;
    reanchor_ = true;
    beginHistory();
    std::lock_guard<std::mutex> lk(mtx_);
    samples_.clear();
    samples_.push_back(
        {sim_->snapshot(), bool(ghost_), ghost_ ? ghost_->snapshot() : Snapshot{}, 0});
  });
}

void SimRunner::stepBy(long n) {
  post([this, n] {
    if (n < 0) return seekTo(k_ + n);
    std::vector<RunnerSample> out;
    for (long i = 0; i < n && stepAll(&out); ++i) {
    }
    std::lock_guard<std::mutex> lk(mtx_);
    samples_.insert(samples_.end(), out.begin(), out.end());
  });
}

void SimRunner::seek(long k) {
  post([this, k] { seekTo(k); });
}

void SimRunner::seekToStart() {
  post([this] { seekTo(start_k_); });
}

void SimRunner::seekToLatest() {
  post([this] { seekTo(latest_k_); });
}

void SimRunner::setPaused(bool paused) {
  post([this, paused] {
    if (!paused && k_ < latest_k_) branch();  // resuming in the past continues from there
    paused_ = paused;
    reanchor_ = true;
  });
}

void SimRunner::togglePause() {
  post([this] {
    if (paused_ && k_ < latest_k_) branch();
    paused_ = !paused_;
    reanchor_ = true;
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
  // Released after the loop's publish step, not when the command runs: a waiter released at once
  // could read the state before this pass published it (a test read Kt = 90 after a change to
  // 300, one run in many under load).
  post([this, done] { synced_.push_back(done); });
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
  ++k_;
  if (k_ <= latest_k_) {  // walking the recorded history: its events, nothing new recorded
    const auto [lo, hi] = history_.eventsAt(k_);
    for (size_t i = lo; i < hi; ++i) applyToSims(history_.events()[i]);
    if (!ok) paused_ = true;
    return ok;
  }
  latest_k_ = k_;
  if (ok && history_.wantsKeyframe(k_)) history_.addKeyframe(keyframe());
  const Snapshot& s = sim_->snapshot();
  if (ok && s.step % sample_every_ == 0)
    out->push_back({s, bool(ghost_), ghost_ ? ghost_->snapshot() : Snapshot{}, k_});
  // A scenario file's events, when the run reaches them (after the row, as runToEnd does).
  // What they set becomes part of the scenario the window shows and edits (scenario()), on top
  // of any change the window has posted since, and the window is told to show it again.
  while (ok && next_scheduled_ < scheduled_.size() && scheduled_[next_scheduled_].step <= k_) {
    const Event e = scheduled_[next_scheduled_++];
    applyLive(e);
    if (e.kind != Event::Kind::kSet) continue;
    ++scenario_serial_;
    std::lock_guard<std::mutex> lk(mtx_);
    try {
      requested_ = applySet(requested_, e);
    } catch (const ScenarioError&) {
      requested_ = sim_->scenario();  // not applicable on top: the running one, as after a seek
    }
  }
  if (!ok) paused_ = true;  // MuJoCo's way: stop and say so, never crash
  return ok;
}

Keyframe SimRunner::keyframe() const {
  Keyframe kf;
  kf.k = k_;
  kf.main = sim_->save();
  if (ghost_) kf.ghost = std::make_shared<const SimState>(ghost_->save());
  return kf;
}

void SimRunner::beginHistory() {
  history_.start(sim_->scenario(), keyframe());
  std::lock_guard<std::mutex> lk(mtx_);
  timeline_ = Timeline{};
  timeline_.initial = sim_->scenario();
  timeline_.step = sim_->scenario().sim.step;
  requested_ = applied_ = sim_->scenario();
  status_.generation = generation_;
}

void SimRunner::publishTimeline() {
  std::lock_guard<std::mutex> lk(mtx_);
  timeline_.start_k = start_k_;
  timeline_.latest_k = latest_k_;
  timeline_.position_k = k_;
  if (timeline_.events.size() > history_.events().size() ||
      !std::equal(timeline_.events.begin(), timeline_.events.end(), history_.events().begin(),
                  [](const Event& a, const Event& b) { return a.step == b.step; }))
    timeline_.events = history_.events();
  else
    timeline_.events.insert(timeline_.events.end(),
                            history_.events().begin() + long(timeline_.events.size()),
                            history_.events().end());
}

void SimRunner::applyToSims(const Event& e) {
  applyEvent(*sim_, e);
  switch (e.kind) {
    case Event::Kind::kSet:
      if (ghost_) ghost_->setScenario(ghostScenario(sim_->scenario()));
      sample_every_ = sampleEvery(sim_->scenario());
      scenario_changed_ = true;
      reanchor_ = true;  // a new plant must not make the clock jump
      break;
    case Event::Kind::kPerturbation:
      perturbation_ = Perturbation{};
      perturbation_.active = e.on;
      perturbation_.anchor = e.anchor;
      if (ghost_) ghost_->setPerturbation(perturbation_);
      break;
    case Event::Kind::kReset:
      if (ghost_) ghost_->reset();
      reanchor_ = true;
      break;
  }
}

void SimRunner::applyLive(Event e) {
  if (k_ < latest_k_) branch();
  e.step = k_;
  try {
    applyToSims(e);
  } catch (const ScenarioError&) {
    return;  // validated when posted; a seek in between may have changed the base: not applied
  }
  history_.addEvent(e);
  publishTimeline();
  if (e.kind == Event::Kind::kReset) {
    start_k_ = k_;
    std::lock_guard<std::mutex> lk(mtx_);
    samples_.clear();
    samples_.push_back(
        {sim_->snapshot(), bool(ghost_), ghost_ ? ghost_->snapshot() : Snapshot{}, k_});
  }
}

void SimRunner::branch() {
  history_.truncateAfter(k_);
  latest_k_ = k_;
  ++generation_;
  // A scenario file's events beyond k belonged to the abandoned future.
  next_scheduled_ = scheduled_.size();
  publishTimeline();
  std::lock_guard<std::mutex> lk(mtx_);
  const long k = k_;
  samples_.erase(std::remove_if(samples_.begin(), samples_.end(),
                                [k](const RunnerSample& r) { return r.k > k; }),
                 samples_.end());
  pending_branch_k_ = pending_branch_k_ < 0 ? k : std::min(pending_branch_k_, k);
  status_.generation = generation_;
}

void SimRunner::seekTo(long target) {
  const long k = std::clamp(target, start_k_, latest_k_);
  paused_ = true;
  reanchor_ = true;
  const Keyframe& kf = history_.keyframeFor(k);
  // Forward from where we are when that is nearer than the keyframe (Right, Shift+Right).
  if (!(k >= k_ && kf.k <= k_)) {
    const bool had_ghost = bool(ghost_);
    if (kf.k == 0) {  // the experiment's start: rebuilt as it was built
      sim_ = std::make_unique<Simulator>(history_.initial());
      if (had_ghost) ghost_ = std::make_unique<Simulator>(ghostScenario(history_.initial()));
      perturbation_ = Perturbation{};
    } else {
      sim_->restore(kf.main);
      perturbation_ = kf.main.perturbation;
      if (had_ghost && kf.ghost) ghost_->restore(*kf.ghost);
      if (had_ghost && !kf.ghost) ghost_.reset();
    }
    k_ = kf.k;
    const auto [lo, hi] = history_.eventsAt(k_);
    for (size_t i = lo; i < hi; ++i) applyToSims(history_.events()[i]);
    if (had_ghost && !ghost_) {
      while (k_ < k && stepAll(nullptr)) {
      }
      rebuildGhost();
    }
  }
  while (k_ < k && stepAll(nullptr)) {
  }
  sample_every_ = sampleEvery(sim_->scenario());
  scenario_changed_ = true;
  ++scenario_serial_;
  publishTimeline();
  std::lock_guard<std::mutex> lk(mtx_);
  requested_ = sim_->scenario();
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
      status_.position_k = k_;
      status_.latest_k = latest_k_;
      status_.start_k = start_k_;
      status_.generation = generation_;
      status_.scenario_serial = scenario_serial_;
      status_.history_bytes = history_.bytes();
      status_.events = timeline_.events.size();
      timeline_.start_k = start_k_;
      timeline_.latest_k = latest_k_;
      timeline_.position_k = k_;
      if (scenario_changed_) {  // a copy of the scenario only when it changed, not every wake
        status_.plant = plantDescription(sim_->scenario());
        applied_ = sim_->scenario();
        scenario_changed_ = false;
      }
    }
    produced.clear();
    for (auto& done : synced_) done->set_value();
    synced_.clear();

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

RunnerFrame SimRunner::pull() {
  RunnerFrame f;
  std::lock_guard<std::mutex> lk(mtx_);
  f.samples.swap(samples_);
  f.latest = latest_;
  f.ghost = latest_ghost_;
  f.status = status_;
  f.branch_k = pending_branch_k_;
  pending_branch_k_ = -1;
  return f;
}

Timeline SimRunner::timeline() const {
  std::lock_guard<std::mutex> lk(mtx_);
  return timeline_;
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
