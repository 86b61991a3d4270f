// Sweeps: many runs of one base scenario with some parameters varied, each run reduced to its
// metrics (metrics.h). Qt-free; used by `impedance-lab-cli sweep` / `merge`, the GUI's sweep panel
// and the Python module.
//
// A sweep is a base scenario and a list of axes, each a parameter key with its values:
//   KEY=START:STOP:COUNT       linear, COUNT values, both ends exact
//   KEY=log:START:STOP:COUNT   logarithmic (START, STOP > 0), both ends exact
//   KEY=[V1,V2,...]            listed values: JSON numbers or words (true, off, box2d, ...)
// KEY is any key of parameterKeys(); ranges need a numeric one (kNumber, or kAxes, where the value
// sets both axes: impedance.kt=10:100:5 sets Kt = (v, v)). Lists take any key but kPoints.
//
// Run indices. Grid mode: the product of the axes, the last varying fastest (run r, axis a has
// index (r / Π_{b>a} size_b) mod size_a). Random mode (--random N --seed S): N runs; run r draws
// axis a from u = the (r·A + a)-th output (0-based) of the splitmix64 stream seeded with S
// (A = number of axes), mapped to [0, 1) as (u >> 11)·2⁻⁵³: linear START + u·(STOP − START), log
// START·(STOP/START)^u, a list its ⌊u·n⌋-th value. (The log grid's i-th value is
// START·(STOP/START)^(i/(COUNT−1)), its ends set exactly.) Every point is a pure function
// of (spec, r): nothing is generated ahead, so a sweep of any size takes no memory per run.
// (Linear and listed draws are the same bits on every IEEE-754 machine; log values go through
// std::pow, which the C++ standard does not require to be correctly rounded: the same bits
// wherever the same libm is used.)
//
// A shard K/N runs only the indices r with r % N == K − 1; a range [begin, end) of run indices
// (Python/Dask chunks) narrows further. Results come out in run order whatever the threads.
//
// Execution. Workers take CHUNKS of consecutive run indices (of those selected), build each run's
// Scenario (base, then each axis value by setParameter, then validate(): a ScenarioError makes the
// row `refused` with its message), and hand the valid ones to runChunk() at once. runChunk is the
// one place that turns scenarios into metrics: today each goes through runMetrics() (the
// Simulator and a MetricsAccumulator); the batch engine (batch_engine.h) plugs in there for the
// runs batchEligible() accepts. Finished chunks go through a bounded reorder buffer to the caller's
// thread, which sees rows strictly in run order.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "implab/batch_engine.h"
#include "implab/metrics.h"
#include "implab/scenario.h"

namespace implab {

// ---------------------------------------------------------------------------------------------
// The specification

enum class AxisKind { kLinear, kLog, kList };

struct SweepAxis {
  std::string key;  // a parameterKeys() key
  AxisKind kind = AxisKind::kLinear;
  double start = 0.0, stop = 0.0;      // kLinear, kLog
  long count = 0;                      // kLinear, kLog: number of values, ≥ 1
  std::vector<nlohmann::json> values;  // kList: numbers or strings
  std::string spec;                    // as given, e.g. "wall.ke=log:100:100000:50"

  long size() const;                    // values on the grid
  nlohmann::json value(long i) const;   // the i-th grid value, 0 ≤ i < size()
  nlohmann::json draw(double u) const;  // the random value for u in [0, 1)
  nlohmann::ordered_json toJson() const;
};

// Parses one --grid spec; throws ScenarioError naming the part that is wrong (the key, START,
// STOP, COUNT, a listed value) and the allowed form. Values are checked against the key's range
// (setParameter on `base`), so an out-of-range end is a bad spec, not a refused run.
SweepAxis parseGridSpec(std::string_view spec, const Scenario& base = Scenario{});

// Parses "K/N" (1 ≤ K ≤ N); throws ScenarioError("shard", ...).
void parseShard(std::string_view text, long* k, long* n);

struct SweepSpec {
  Scenario base;                // validated base (after --scenario, --set and the flags)
  std::vector<SweepAxis> axes;  // the last varies fastest
  std::optional<long> random;   // --random N: N random points instead of the product
  std::uint64_t seed = 0;       // --seed S
  long shard_k = 1, shard_n = 1;
};

// Checks what parseGridSpec cannot (at least one axis, a key at most once, N ≥ 1, the run count
// within 2^53); throws ScenarioError.
void validateSweep(const SweepSpec& spec);

long sweepRunCount(const SweepSpec& spec);  // all runs of the sweep, every shard included
// The axis values of run r (0 ≤ r < sweepRunCount), in axis order.
std::vector<nlohmann::json> sweepPoint(const SweepSpec& spec, long run);
// The base with those values set, validated; throws ScenarioError (then the run is `refused`).
Scenario sweepScenario(const SweepSpec& spec, const std::vector<nlohmann::json>& values);

// The i-th output (0-based) of splitmix64 seeded with `seed`, and its [0, 1) double.
std::uint64_t splitmix64At(std::uint64_t seed, std::uint64_t i);
double unitInterval(std::uint64_t u);

// ---------------------------------------------------------------------------------------------
// Running

// The single-run path: runs sc (validated or not) from t = 0 to sim.duration on the Simulator,
// feeding a MetricsAccumulator; refused (the ScenarioError message) if invalid, diverged with the
// Simulator's message. `cancel`, when set, is polled every 1024 steps (the result is then partial
// and must be dropped).
RunMetrics runMetrics(const Scenario& sc, const std::atomic<bool>* cancel = nullptr);

// The metrics of a chunk of valid scenarios, in order. THE routing point: a batch engine takes
// the runs it can here. Polls `cancel` between runs and every 1024 steps within them.
// `prefixes` keeps the runs' shared starts across the chunks of one sweep (batch_engine.h).
std::vector<RunMetrics> runChunk(const std::vector<Scenario>& runs,
                                 const std::atomic<bool>* cancel = nullptr,
                                 PrefixCache* prefixes = nullptr);

struct SweepRow {
  long run = 0;
  std::vector<nlohmann::json> values;  // axis values, in axis order
  RunMetrics metrics;
};

struct SweepOptions {
  int jobs = 0;               // worker threads; 0: std::thread::hardware_concurrency()
  long begin = 0, end = -1;   // only run indices in [begin, end); end = -1: to the last
  int chunk = 64;             // consecutive (selected) runs per work item: two batches of lanes
  bool low_priority = false;  // workers lower their own priority (nice +10 on Linux): the GUI
  const std::atomic<bool>* cancel = nullptr;  // set it to stop soon; rows not finished are dropped
  // Each finished row, strictly in run order, on the thread that called runSweep. An exception
  // thrown from it (a failed write) stops the workers and is rethrown by runSweep.
  std::function<void(const SweepRow&)> on_row;
  // After each row: rows delivered so far and how many will be (same thread as on_row).
  std::function<void(long done, long total)> on_progress;
  // While it waits for the next chunk, at least every 50 ms (same thread): a caller's chance to
  // notice an interrupt and set `cancel` (the Python module polls Ctrl+C here).
  std::function<void()> on_wait;
};

struct SweepSummary {
  long selected = 0;  // rows this call was asked for (shard and range applied)
  long done = 0;      // rows delivered
  long ok = 0, diverged = 0, refused = 0;
  bool cancelled = false;
};

// The run indices this call covers, in order: those in [begin, end) with r % N == K − 1.
std::vector<long> sweepSelection(const SweepSpec& spec, long begin, long end);  // small sweeps only
long sweepSelectedCount(const SweepSpec& spec, long begin, long end);

// Runs the selected rows on opts.jobs workers; blocks until done or cancelled. Memory is bounded
// by the reorder buffer (a few chunks per worker), whatever the number of runs.
SweepSummary runSweep(const SweepSpec& spec, const SweepOptions& opts);

// ---------------------------------------------------------------------------------------------
// Output: the CSV the CLI writes, and the same values as columns (for Python)

// "run,<each axis key>,status,<each metric column>,message\n"
std::string sweepCsvHeader(const SweepSpec& spec);
// One row: numbers in shortest round-trip form (std::to_chars), words as they are, an empty
// field for an empty metric (and every metric of a refused run), the message quoted per RFC 4180
// when it holds a comma, a quote or a line break.
void appendSweepCsvRow(std::string* out, const SweepRow& row);
// A CSV field for one axis value (a number as std::to_chars writes it, a word as it is).
std::string sweepValueText(const nlohmann::json& v);

struct SweepColumns {
  std::vector<long> run;
  std::vector<std::string> axis_keys;
  std::vector<std::vector<double>> axis_values;     // per axis; NaN where the value is a word
  std::vector<std::vector<std::string>> axis_text;  // per axis: the CSV field
  std::vector<std::string> status;
  std::vector<std::string> metric_names;     // metricColumns() order
  std::vector<std::vector<double>> metrics;  // per metric; NaN where the CSV field is empty
  std::vector<std::string> message;
};
// Runs like runSweep (opts.on_row, if set, is called too) and returns every row as columns.
SweepColumns runSweepColumns(const SweepSpec& spec, SweepOptions opts);

// The JSON record beside a sweep CSV: identity (scenario, axes, random, seed, runs) that merge
// compares, plus shard, version, rows and the wall time.
nlohmann::ordered_json sweepIdentity(const SweepSpec& spec);
nlohmann::ordered_json sweepRecord(const SweepSpec& spec, const SweepSummary& s,
                                   const std::string& csv_name, const std::string& version,
                                   double wall_clock_s);

// ---------------------------------------------------------------------------------------------
// Merging shards

struct MergeSummary {
  long rows = 0;
  nlohmann::ordered_json record;  // for the merged CSV: the shards' identity, sources, wall time
};

// Puts shard CSVs (each with its JSON record beside it, recordPathFor) back in run order into
// `out` (a file, written atomically with its own record, or "-" for standard output). Refuses,
// with a ScenarioError and nothing written: a missing or unreadable record, shards of different
// sweeps (the records' identity: scenario, grid, random, seed, runs, columns; and the shard
// count N), a header that differs, a row missing, duplicated or out of order. A failed write
// throws std::runtime_error. The output equals the unsharded sweep's CSV byte for byte.
MergeSummary mergeSweepShards(const std::vector<std::string>& shards, const std::string& out,
                              const std::string& version);

}  // namespace implab
