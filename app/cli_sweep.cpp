#include "cli_sweep.h"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <thread>

#include "cli.h"
#include "implab/atomic_file.h"
#include "implab/run_log.h"
#include "implab/scenario_io.h"
#include "implab/sweep.h"
#include "implab_version.h"
#ifdef IMPLAB_WITH_UI
#include <QApplication>

#include "figure.h"
#endif

namespace implab::cli {

namespace {

using Clock = std::chrono::steady_clock;

// --plot --map: two swept keys give a heatmap, one a line; anything else is refused up front.
void checkPlot(const SweepArgs& a, const SweepSpec& spec) {
  if (a.plot.empty() && a.map.empty()) return;
  if (a.plot.empty()) throw ScenarioError("map", "--map needs --plot FILE.png|FILE.svg");
  const auto ext = std::filesystem::path(a.plot).extension();
  if (ext != ".png" && ext != ".svg")
    throw ScenarioError("plot", "--plot = '" + a.plot + "' must end in .png or .svg");
  std::string names;
  for (const MetricColumn& c : metricColumns())
    names += std::string(names.empty() ? "" : ", ") + c.name;
  if (a.map.empty()) throw ScenarioError("map", "--plot needs --map METRIC, one of " + names);
  if (!metricValue(RunMetrics{}, a.map))
    throw ScenarioError("map", "--map = '" + a.map + "' is not a metric: use one of " + names);
  if (spec.random)
    throw ScenarioError("plot", "--plot draws a grid; --random points have no map (drop --plot)");
  if (spec.axes.size() > 2)
    throw ScenarioError("plot", "--plot draws one swept key (a line) or two (a heatmap), not " +
                                    std::to_string(spec.axes.size()));
  for (const SweepAxis& ax : spec.axes)
    for (long i = 0; i < ax.size(); ++i)
      if (!ax.value(i).is_number())
        throw ScenarioError("plot", "--plot needs numeric values; " + ax.key + " has '" +
                                        sweepValueText(ax.value(i)) + "'");
#ifndef IMPLAB_WITH_UI
  throw ScenarioError("plot", "--plot needs the Qt build (this one was built without Qt)");
#endif
}

// Everything from the command line, checked before any file is touched; throws ScenarioError.
SweepSpec buildSpec(const SweepArgs& a) {
  SweepSpec spec;
  const Scenario sc = commandLineScenario(a, loadScenario(a.scenario));
  spec.base = sc;
  for (const auto& g : a.grids) spec.axes.push_back(parseGridSpec(g, sc));
  if (a.seed && !a.random) throw ScenarioError("seed", "--seed is only for --random N");
  if (a.random) {
    spec.random = *a.random;
    if (a.seed) {
      const std::string& s = *a.seed;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), spec.seed);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw ScenarioError("seed", "--seed = '" + s + "' must be a whole number 0 to 2^64 - 1");
    }
  }
  if (!a.shard.empty()) parseShard(a.shard, &spec.shard_k, &spec.shard_n);
  if (a.out.empty()) throw ScenarioError("out", "--out FILE.csv or --out - is required");
  validateSweep(spec);
  checkPlot(a, spec);
  return spec;
}

// done/total, runs per second and ETA: on a terminal at most 10 times a second, else a line at
// each 10 %.
class Progress {
 public:
  Progress(bool enabled, bool tty) : enabled_(enabled), tty_(tty), t0_(Clock::now()) {}
  void update(long done, long total) {
    if (!enabled_ || total <= 0) return;
    const auto now = Clock::now();
    if (tty_) {
      if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
      last_ = now;
      std::fprintf(stderr, "\r  sweep %s", line(done, total, now).c_str());
      if (done == total) std::fprintf(stderr, "\n");
    } else {
      const long decile = done * 10 / total;
      if (decile <= decile_) return;
      decile_ = decile;
      std::fprintf(stderr, "  sweep %s\n", line(done, total, now).c_str());
    }
  }

 private:
  std::string line(long done, long total, Clock::time_point now) const {
    const double s = std::chrono::duration<double>(now - t0_).count();
    const double rate = s > 0 ? done / s : 0.0;
    char buf[160];
    if (rate > 0 && done < total)
      std::snprintf(buf, sizeof buf, "%ld/%ld runs, %.1f runs/s, ETA %.0f s   ", done, total, rate,
                    (total - done) / rate);
    else
      std::snprintf(buf, sizeof buf, "%ld/%ld runs, %.1f runs/s            ", done, total, rate);
    return buf;
  }
  bool enabled_, tty_;
  Clock::time_point t0_, last_{};
  long decile_ = 0;
};

}  // namespace

CLI::App* addSweepCommand(CLI::App& app, SweepArgs* a) {
  CLI::App* c = app.add_subcommand(
      "sweep",
      "Run a scenario over a grid or random points of parameters; one CSV row of metrics "
      "per run");
  c->add_option("--scenario", a->scenario, "Built-in scenario name or a scenario .json file")
      ->capture_default_str();
  c->add_option("--set", a->sets, "Override a parameter of the base, KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  c->add_option("--plant", a->plant, "Plant: analytic or box2d")
      ->check(CLI::IsMember({"analytic", "box2d"}));
  c->add_option("--duration", a->duration, "Run length of each run [s]");
  c->add_option("--step", a->step, "Fixed step h [s]");
  c->add_option("--grid", a->grids,
                "KEY=START:STOP:COUNT (linear), KEY=log:START:STOP:COUNT, KEY=[V1,V2,...]; "
                "several make the product, the last varying fastest")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  c->add_option("--random", a->random, "N random points drawn from the grids' ranges instead")
      ->check(wholeNumberIn(1, 1L << 40, "1 to 2^40"));
  c->add_option("--seed", a->seed, "Seed of --random (a whole number; default 0)");
  c->add_option("--jobs", a->jobs, "Worker threads (default: the hardware threads)")
      ->check(wholeNumberIn(1, std::numeric_limits<int>::max(),
                            "1 to " + std::to_string(std::numeric_limits<int>::max())));
  c->add_option("--shard", a->shard, "K/N: run only the rows with run % N == K - 1");
  c->add_flag("--quiet,-q", a->quiet, "No progress and no summary (errors are still printed)");
  c->add_option("--out", a->out, "Output FILE.csv (its record beside it as FILE.json) or -")
      ->check(pathGiven("FILE.csv, or - for stdout"));
  c->add_option("--plot", a->plot, "Draw the map to FILE.png or FILE.svg (needs --map)")
      ->check(pathGiven("FILE.png or FILE.svg"));
  c->add_option("--map", a->map, "The metric --plot draws, e.g. impact_peak_n");
  return c;
}

CLI::App* addMergeCommand(CLI::App& app, MergeArgs* a) {
  CLI::App* c =
      app.add_subcommand("merge", "Put the CSVs of a sharded sweep back together, in run order");
  c->add_option("shards", a->shards, "The shards' CSV files (each with its .json beside it)")
      ->required();
  c->add_option("--out", a->out, "Output FILE.csv or -")
      ->check(pathGiven("FILE.csv, or - for stdout"))
      ->required();
  return c;
}

int sweepCommand(const SweepArgs& a) {
  SweepSpec spec;
  try {
    spec = buildSpec(a);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitBadInput;
  }
  // The record goes beside a CSV file, never beside standard output, a device or a FIFO.
  const std::string record_path = recordPathBeside(a.out);
  if (!outputsApart({{scenarioFileOf(a.scenario), "--scenario"}},
                    {{a.out, "--out"},
                     {record_path, "the record beside --out", "give --out another name"},
                     {a.plot, "--plot"}}))
    return kExitBadInput;
  std::unique_ptr<OutputStream> out;
  try {
    out = std::make_unique<OutputStream>(a.out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: --out: %s\n", e.what());
    return kExitWriteFailed;
  }
  // The record's and the map's places too, before any run: a failure replaces nothing.
  if (!outputPlacesWritable({record_path, a.plot})) return kExitWriteFailed;

  std::string buf;  // one row at a time; the stream buffers
  SweepOptions opts;
  opts.jobs = a.jobs.value_or(0);
  Progress progress(!a.quiet, ::isatty(STDERR_FILENO) != 0);
  std::vector<SweepRow> plot_rows;  // kept only for --plot: a grid of one or two keys
  opts.on_row = [&](const SweepRow& row) {
    if (!a.plot.empty()) plot_rows.push_back(row);
    appendSweepCsvRow(&buf, row);
    out->write(buf);
    buf.clear();
  };
  opts.on_progress = [&](long done, long total) { progress.update(done, total); };

  const auto t0 = Clock::now();
  try {
    out->write(sweepCsvHeader(spec));
    const SweepSummary s = runSweep(spec, opts);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!record_path.empty()) {
      const auto record = sweepRecord(spec, s, std::filesystem::path(a.out).filename().string(),
                                      IMPLAB_VERSION_LINE, wall);
      // The record first: a CSV never stands without the parameters that made it.
      writeFileAtomically(record_path, record.dump(2) + "\n");
    }
    out->commit();
#ifdef IMPLAB_WITH_UI
    if (!a.plot.empty()) {
      auto qapp = ui::headlessApplication();
      ui::writeSweepMap(QString::fromStdString(a.plot), spec, plot_rows, a.map);
    }
#endif
    if (!a.quiet)
      std::fprintf(stderr,
                   "sweep: %ld runs (%ld ok, %ld diverged, %ld refused) in %.3f s, %.1f runs/s\n",
                   s.done, s.ok, s.diverged, s.refused, wall, wall > 0 ? s.done / wall : 0.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitWriteFailed;
  }
  return kExitOk;
}

int mergeCommand(const MergeArgs& a) {
  // The merged CSV and its record may not be a shard or a shard's record.
  std::vector<NamedFile> inputs;
  for (const std::string& p : a.shards) {
    inputs.push_back({p, "a shard"});
    inputs.push_back({recordPathFor(p), "a shard's record"});
  }
  if (!outputsApart(inputs, {{a.out, "--out"},
                             {recordPathBeside(a.out), "the record beside --out",
                              "give --out another name"}}))
    return kExitBadInput;
  try {
    mergeSweepShards(a.shards, a.out, IMPLAB_VERSION_LINE);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitWriteFailed;
  }
  return kExitOk;
}

}  // namespace implab::cli
