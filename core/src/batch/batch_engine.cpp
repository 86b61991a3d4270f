// The batch engine's driver: a pool of lanes, each running one scenario from k = 0 to its own n;
// a lane that finishes or diverges takes the next run at once, so the lanes stay busy and a run's
// result does not depend on which runs share its batch (every lane is computed on its own).
#include "implab/batch_engine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include "batch/lane_arrays.h"
#include "batch/lane_loader.h"
#include "batch/lane_metrics.h"
#include "batch/shared_prefix.h"
#include "implab/run.h"
#include "implab/simulator.h"

namespace implab {

namespace {
constexpr std::size_t kLanes = batch::LaneArrays::kLanes;

Eigen::Vector2d pair(const batch::LaneArrays& a, batch::Field f1, batch::Field f2, std::size_t i) {
  return {a.at(f1, i), a.at(f2, i)};
}

MetricSample metricSampleOf(const batch::LaneArrays& a, std::size_t i) {
  using namespace batch;
  MetricSample m;
  m.step = static_cast<long>(a.at(kK, i));
  m.t = a.at(kTime, i);  // t_k on h's decimal grid, as the kernel computed it
  m.x = pair(a, kX1, kX2, i);
  m.pd = pair(a, kPd1, kPd2, i);
  m.pr = pair(a, kPr1, kPr2, i);
  m.f = pair(a, kF1, kF2, i);
  m.penetration = a.at(kPen, i);
  m.contact = a.at(kContact, i) != 0.0;
  m.out_of_reach = a.at(kOutOfReach, i) != 0.0;
  return m;
}

BatchSample batchSampleOf(const batch::LaneArrays& a, std::size_t i, const MetricSample& m) {
  using namespace batch;
  BatchSample s;
  s.metric = m;
  s.joints.q = pair(a, kQ1, kQ2, i);
  s.joints.qd = pair(a, kQd1, kQd2, i);
  s.e = pair(a, kE1, kE2, i);
  s.u = pair(a, kU1, kU2, i);
  return s;
}
// A run the lanes cannot take, through the Simulator, with the same samples and metrics.
RunMetrics simulateOne(const Scenario& sc, std::size_t run, const BatchOptions& opts) {
  Simulator sim(sc);
  std::optional<MetricsAccumulator> acc;
  if (opts.metrics) acc.emplace(sc);
  RunOptions ro;
  ro.sample = sc.sim.step;
  ro.cancel = opts.cancel;
  ro.on_row = [&](const Snapshot& s) {
    const MetricSample m = metricSample(s);
    if (acc) acc->add(m);
    if (opts.on_sample) opts.on_sample(run, BatchSample{m, s.joints, s.e, s.u});
  };
  const RunResult r = runToEnd(sim, ro);
  const RunStatus status = r.diverged ? RunStatus::kDiverged : RunStatus::kOk;
  if (acc) return acc->finish(status, r.message);
  RunMetrics m;
  m.status = status;
  m.message = r.message;
  return m;
}
}  // namespace

bool batchEligible(const Scenario& sc, std::string* why) {
  const char* lack = nullptr;
  if (sc.sim.plant != PlantKind::kAnalytic)
    lack = "the batch engine runs the analytic plant only (sim.plant = analytic)";
  else if (sc.wall.rigid)
    lack = "the batch engine has no rigid wall (wall.rigid = false)";
  else if (sc.trajectory.kind == TrajectoryKind::kWaypoints)
    lack = "the batch engine has no waypoint trajectory (trajectory.type = waypoints)";
  if (lack && why) *why = lack;
  return lack == nullptr;
}

std::vector<RunMetrics> runBatch(const std::vector<Scenario>& runs) {
  return runBatch(runs, BatchOptions{});
}

std::vector<RunMetrics> runBatch(const std::vector<Scenario>& runs, const BatchOptions& opts) {
  using namespace batch;
  std::vector<RunMetrics> out(runs.size());
  // Runs the lanes cannot take are not an error: an invalid one is refused with validate()'s
  // message, an ineligible one goes through the Simulator (the same numbers the lanes would give).
  std::vector<std::size_t> lane_runs;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    try {
      validate(runs[r]);
    } catch (const ScenarioError& e) {
      out[r].status = RunStatus::kRefused;
      out[r].message = e.what();
      continue;
    }
    if (batchEligible(runs[r]))
      lane_runs.push_back(r);
    else
      out[r] = simulateOne(runs[r], r, opts);
  }
  if (lane_runs.empty()) return out;
  const auto lanes = std::make_unique<LaneArrays>();  // 24 KB: not on the thread's stack
  LaneArrays& a = *lanes;

  // Runs that differ only in contact parameters share their start (shared_prefix.h): the groups,
  // and for each large enough its prefix, computed once; with on_sample, its samples too.
  struct Group {
    std::vector<std::uint64_t> key;
    std::vector<std::size_t> runs;  // indices into `runs`
    std::shared_ptr<const SharedPrefix> prefix;
    std::vector<BatchSample> samples;  // k = 0 .. prefix->k, for on_sample
  };
  std::vector<Group> groups;
  std::vector<long> group_of(runs.size(), -1);
  {
    std::map<std::vector<std::uint64_t>, std::size_t> by_key;
    for (std::size_t r : lane_runs) {
      const Scenario& sc = runs[r];
      loadLane(a, 0, sc);
      if (opts.metrics) loadLaneMetrics(a, 0, MetricsAccumulator(sc));
      if (!std::isfinite(a.at(kMKSeries, 0))) continue;
      std::vector<std::uint64_t> key = prefixKey(a, 0, stepCount(sc.sim.duration, sc.sim.step));
      key.push_back(opts.metrics ? 1 : 0);
      const auto [it, fresh] = by_key.try_emplace(std::move(key), groups.size());
      if (fresh) groups.push_back({it->first, {}, nullptr, {}});
      groups[it->second].runs.push_back(r);
      group_of[r] = static_cast<long>(it->second);
    }
    for (Group& g : groups) {
      const Scenario& sc = runs[g.runs.front()];
      const long n = stepCount(sc.sim.duration, sc.sim.step);
      if (opts.prefixes && !opts.on_sample) {  // counted with the key's runs of earlier calls
        g.prefix = opts.prefixes->get(g.key, g.runs.size(), [&] {
          return sharedPrefix(sc, n, opts.metrics, nullptr, opts.cancel);
        });
      } else if (g.runs.size() >= kMinSharedRuns) {
        std::function<void(const LaneArrays&, std::size_t)> on_step;
        if (opts.on_sample)
          on_step = [&g](const LaneArrays& la, std::size_t lane) {
            g.samples.push_back(batchSampleOf(la, lane, metricSampleOf(la, lane)));
          };
        g.prefix = std::make_shared<const SharedPrefix>(
            sharedPrefix(sc, n, opts.metrics, on_step, opts.cancel));
      }
    }
  }
  std::vector<long> run_of(kLanes, -1);
  // A lane's sample k comes from stepLanes call number c0 + k, c0 the calls made when it took its
  // run: its last sample (k = n) is in the lanes once c0 + n + 1 calls are made.
  std::vector<long> end_calls(kLanes, std::numeric_limits<long>::max());
  std::vector<std::optional<MetricsAccumulator>> acc(kLanes);
  std::size_t next = 0, busy = 0;
  long calls = 0;
  auto take = [&](std::size_t lane) {
    end_calls[lane] = std::numeric_limits<long>::max();
    if (next == lane_runs.size()) {
      run_of[lane] = -1;
      clearLane(a, lane);
      return;
    }
    const std::size_t r = lane_runs[next];
    const Scenario& sc = runs[r];
    const long n = stepCount(sc.sim.duration, sc.sim.step);
    loadLane(a, lane, sc);
    run_of[lane] = static_cast<long>(r);
    end_calls[lane] = calls + n + 1;
    if (opts.metrics) {
      acc[lane].emplace(sc);
      loadLaneMetrics(a, lane, *acc[lane]);
    }
    const Group* g = group_of[r] >= 0 ? &groups[std::size_t(group_of[r])] : nullptr;
    if (g && g->prefix && g->prefix->k > 0) {
      // From the group's last shared step: sample k comes from call calls + (k − prefix.k).
      loadPrefix(a, lane, *g->prefix);
      if (opts.shared_steps) *opts.shared_steps += g->prefix->k;
      end_calls[lane] = calls + n - g->prefix->k;
      if (opts.on_sample)
        for (const BatchSample& s : g->samples) opts.on_sample(r, s);
    }
    ++next, ++busy;
  };
  // The lane's run ends: its metrics are written and the lane holds no run until take().
  auto complete = [&](std::size_t lane, RunStatus status, std::string message) {
    RunMetrics& m = out[static_cast<std::size_t>(run_of[lane])];
    if (opts.metrics) {
      acc[lane]->restore(laneMetricsState(a, lane));
      m = acc[lane]->finish(status, std::move(message));
    } else {
      m.status = status;
      m.message = std::move(message);
    }
    --busy;
    run_of[lane] = -1;
    end_calls[lane] = std::numeric_limits<long>::max();
    clearLane(a, lane);
  };
  std::vector<std::size_t> diverged;
  auto soonest = [&] { return *std::min_element(end_calls.begin(), end_calls.end()); };
  padLanes(a, runs[lane_runs.front()]);
  for (std::size_t lane = 0; lane < kLanes; ++lane) take(lane);
  long next_end = soonest();
  // Each step: the kernel evaluates every lane (SIMD); a lane the kernel flags suspect gets the
  // Simulator's divergence check (the diverged sample is not fed, as in runToEnd: the lane is
  // cleared, so that the metrics pass skips it); the metrics pass feeds the sample to every other
  // lane (SIMD); then the lanes whose run diverged or took its last sample take their next run,
  // after the pass (a run taken from a shared start holds a sample already fed).
  while (busy > 0) {
    const bool suspect = stepLanes(a);
    ++calls;
    if (opts.cancel && calls % 1024 == 0 && opts.cancel->load(std::memory_order_relaxed))
      return out;  // partial: the caller drops it
    if (suspect) {
      for (std::size_t lane = 0; lane < kLanes; ++lane) {
        if (run_of[lane] < 0 || a.at(kSuspect, lane) == 0.0 || a.at(kK, lane) == 0.0) continue;
        const MetricSample m = metricSampleOf(a, lane);
        const BatchSample s = batchSampleOf(a, lane, m);
        std::string message = divergenceMessage(m.t, s.joints, s.e, s.u, m.f);
        if (message.empty()) continue;
        complete(lane, RunStatus::kDiverged, std::move(message));
        diverged.push_back(lane);
      }
    }
    if (opts.metrics) feedLaneMetrics(a);
    if (opts.on_sample) {
      for (std::size_t lane = 0; lane < kLanes; ++lane)
        if (run_of[lane] >= 0 && a.at(kFresh, lane) == 0.0)
          opts.on_sample(static_cast<std::size_t>(run_of[lane]),
                         batchSampleOf(a, lane, metricSampleOf(a, lane)));
    }
    for (std::size_t lane : diverged) take(lane);
    if (!diverged.empty()) next_end = soonest();
    diverged.clear();
    if (calls == next_end) {
      for (std::size_t lane = 0; lane < kLanes; ++lane) {
        if (end_calls[lane] != calls) continue;
        complete(lane, RunStatus::kOk, {});
        take(lane);
      }
      next_end = soonest();
    }
  }
  return out;
}

std::size_t batchLanes() { return kLanes; }
std::string batchTarget() { return batch::laneTargetName(); }
std::vector<std::string> batchTargetsAvailable() { return batch::laneTargets(); }
bool forceBatchTarget(const std::string& name) { return batch::forceLaneTarget(name); }

}  // namespace implab
