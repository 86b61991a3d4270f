// Running a sweep: chunks of consecutive runs on worker threads, a bounded reorder buffer, rows
// delivered in run order on the caller's thread.
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "implab/batch_engine.h"
#include "implab/run.h"
#include "implab/simulator.h"
#include "implab/sweep.h"

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace implab {

namespace {

RunMetrics refused(const std::string& message) {
  RunMetrics m;
  m.status = RunStatus::kRefused;
  m.message = message;
  return m;
}

// Linux gives each thread its own nice value: lower this worker's priority only.
void lowerThisThreadsPriority() {
#ifdef __linux__
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  errno = 0;
  const int now = ::getpriority(PRIO_PROCESS, tid);
  if (errno == 0) ::setpriority(PRIO_PROCESS, tid, std::min(19, now + 10));
#endif
}

}  // namespace

RunMetrics runMetrics(const Scenario& sc, const std::atomic<bool>* cancel) {
  std::unique_ptr<Simulator> sim;
  try {
    sim = std::make_unique<Simulator>(sc);
  } catch (const ScenarioError& e) {
    return refused(e.what());
  }
  RunOptions opts;
  opts.sample = sc.sim.step;  // no rows are kept: the stride only decides when on_row would run
  opts.cancel = cancel;
  return runToEnd(*sim, opts).metrics;
}

std::vector<RunMetrics> runChunk(const std::vector<Scenario>& runs, const std::atomic<bool>* cancel,
                                 PrefixCache* prefixes) {
  // The batch engine takes the chunk: its lanes give the Simulator's bits for the runs it can
  // take, and it sends the others (Box2D, waypoints) through the Simulator itself. A cancel is
  // seen between chunks and every 1024 steps within one (long runs make a chunk last seconds).
  if (cancel && cancel->load(std::memory_order_relaxed))
    return std::vector<RunMetrics>(runs.size());
  BatchOptions opts;
  opts.prefixes = prefixes;
  opts.cancel = cancel;
  return runBatch(runs, opts);
}

SweepSummary runSweep(const SweepSpec& spec, const SweepOptions& opts) {
  const long total = sweepRunCount(spec);
  const long begin = std::max(0L, opts.begin);
  const long end = opts.end < 0 || opts.end > total ? total : opts.end;
  SweepSummary summary;
  summary.selected = sweepSelectedCount(spec, begin, end);
  if (summary.selected == 0) return summary;

  // Selected index j (0 ≤ j < selected) → run index (K − 1) + (j0 + j)·N.
  const long off = spec.shard_k - 1, n = spec.shard_n;
  const long j0 = begin <= off ? 0 : (begin - off + n - 1) / n;
  auto runOf = [&](long j) { return off + (j0 + j) * n; };
  const long chunk = std::max(1, opts.chunk);
  const long chunks = (summary.selected + chunk - 1) / chunk;
  int jobs = opts.jobs > 0 ? opts.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = static_cast<int>(std::clamp<long>(jobs, 1, chunks));
  // The reorder window: a worker may run ahead of the oldest undelivered chunk by this much.
  const long window = std::max(8L, 4L * jobs);

  struct Slot {
    bool ready = false;
    std::vector<SweepRow> rows;
  };
  std::vector<Slot> slots(static_cast<size_t>(window));
  std::mutex mu;
  std::condition_variable space, ready;
  long next_chunk = 0, emit_chunk = 0;
  bool stop = false;
  std::exception_ptr error;
  auto cancelled = [&] { return opts.cancel && opts.cancel->load(std::memory_order_relaxed); };
  // With mu held, in a catch block: the first exception is kept for runSweep to rethrow, and the
  // workers and the emitting loop stop.
  auto fail = [&] {
    if (!error) error = std::current_exception();
    stop = true;
    space.notify_all();
    ready.notify_all();
  };
  // The runs' shared starts, computed once for the whole sweep whichever worker needs them first.
  const std::shared_ptr<PrefixCache> prefixes = makePrefixCache();

  auto work = [&] {
    if (opts.low_priority) lowerThisThreadsPriority();
    while (true) {
      long c;
      {
        std::unique_lock lock(mu);
        space.wait(
            lock, [&] { return stop || next_chunk >= chunks || next_chunk < emit_chunk + window; });
        if (stop || next_chunk >= chunks) return;
        c = next_chunk++;
      }
      std::vector<SweepRow> rows;
      try {
        const long jb = c * chunk, je = std::min(summary.selected, jb + chunk);
        rows.resize(static_cast<size_t>(je - jb));
        std::vector<Scenario> valid;
        std::vector<size_t> where;
        for (long j = jb; j < je; ++j) {
          SweepRow& row = rows[static_cast<size_t>(j - jb)];
          row.run = runOf(j);
          row.values = sweepPoint(spec, row.run);
          try {
            valid.push_back(sweepScenario(spec, row.values));
            where.push_back(static_cast<size_t>(j - jb));
          } catch (const ScenarioError& e) {
            row.metrics = refused(e.what());
          }
        }
        std::vector<RunMetrics> metrics = runChunk(valid, opts.cancel, prefixes.get());
        for (size_t i = 0; i < where.size(); ++i) rows[where[i]].metrics = std::move(metrics[i]);
      } catch (...) {
        std::lock_guard lock(mu);
        fail();
        return;
      }
      std::lock_guard lock(mu);
      Slot& s = slots[static_cast<size_t>(c % window)];
      s.rows = std::move(rows);
      s.ready = true;
      ready.notify_all();
    }
  };

  std::vector<std::thread> workers;
  workers.reserve(static_cast<size_t>(jobs));
  for (int i = 0; i < jobs; ++i) workers.emplace_back(work);

  auto halt = [&] {
    std::lock_guard lock(mu);
    stop = true;
    space.notify_all();
  };
  while (emit_chunk < chunks) {
    std::vector<SweepRow> rows;
    {
      std::unique_lock lock(mu);
      Slot& s = slots[static_cast<size_t>(emit_chunk % window)];
      // Wakes at least every 50 ms to notice a cancel.
      while (!s.ready && !stop && !cancelled()) {
        ready.wait_for(lock, std::chrono::milliseconds(50));
        if (opts.on_wait && !s.ready) {
          lock.unlock();  // the caller's poll may take a while (Python takes its lock)
          try {
            opts.on_wait();
          } catch (...) {  // as from on_row: the workers stop, runSweep rethrows
            lock.lock();
            fail();
            break;
          }
          lock.lock();
        }
      }
      if (stop || cancelled()) break;
      rows = std::move(s.rows);
      s.rows.clear();
      s.ready = false;
      ++emit_chunk;
      space.notify_all();
    }
    if (cancelled()) break;  // a chunk finished after the cancel may hold partial runs
    try {
      for (const SweepRow& row : rows) {
        if (opts.on_row) opts.on_row(row);
        ++summary.done;
        switch (row.metrics.status) {
          case RunStatus::kOk: ++summary.ok; break;
          case RunStatus::kDiverged: ++summary.diverged; break;
          case RunStatus::kRefused: ++summary.refused; break;
        }
        if (opts.on_progress) opts.on_progress(summary.done, summary.selected);
      }
    } catch (...) {
      std::lock_guard lock(mu);
      fail();
      break;
    }
  }
  halt();
  for (auto& w : workers) w.join();
  if (error) std::rethrow_exception(error);
  summary.cancelled = summary.done < summary.selected && cancelled();
  return summary;
}

SweepColumns runSweepColumns(const SweepSpec& spec, SweepOptions opts) {
  SweepColumns c;
  const size_t na = spec.axes.size();
  for (const auto& a : spec.axes) c.axis_keys.push_back(a.key);
  c.axis_values.resize(na);
  c.axis_text.resize(na);
  for (const auto& m : metricColumns()) c.metric_names.push_back(m.name);
  c.metrics.resize(c.metric_names.size());
  auto user = std::move(opts.on_row);
  opts.on_row = [&](const SweepRow& row) {
    c.run.push_back(row.run);
    for (size_t a = 0; a < na; ++a) {
      const nlohmann::json& v = row.values[a];
      c.axis_values[a].push_back(v.is_number() ? v.get<double>()
                                               : std::numeric_limits<double>::quiet_NaN());
      c.axis_text[a].push_back(sweepValueText(v));
    }
    c.status.push_back(runStatusName(row.metrics.status));
    for (size_t m = 0; m < c.metric_names.size(); ++m)
      c.metrics[m].push_back(*metricValue(row.metrics, c.metric_names[m]));
    c.message.push_back(row.metrics.message);
    if (user) user(row);
  };
  runSweep(spec, opts);
  return c;
}

}  // namespace implab
