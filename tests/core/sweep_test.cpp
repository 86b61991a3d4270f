// The sweep (sweep.h): --grid specs and their refusals, grid values, the product order, the
// portable random points, shards and ranges, determinism across threads and chunks, refused and
// diverged rows, cancel, the CSV text and the columns for Python.
#include "implab/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "implab/scenario_io.h"

namespace implab {
namespace {

// The message of the ScenarioError that f throws ("" if none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(SweepSpec, ParsesTheThreeForms) {
  const SweepAxis lin = parseGridSpec("impedance.kt=10:100:4");
  EXPECT_EQ(lin.key, "impedance.kt");
  EXPECT_EQ(lin.kind, AxisKind::kLinear);
  EXPECT_EQ(lin.start, 10.0);
  EXPECT_EQ(lin.stop, 100.0);
  EXPECT_EQ(lin.size(), 4);
  const SweepAxis lg = parseGridSpec("wall.ke=log:100:100000:50");
  EXPECT_EQ(lg.kind, AxisKind::kLog);
  EXPECT_EQ(lg.size(), 50);
  const SweepAxis list = parseGridSpec("sim.plant=[analytic, box2d]");
  EXPECT_EQ(list.kind, AxisKind::kList);
  ASSERT_EQ(list.size(), 2);
  EXPECT_EQ(list.value(1), "box2d");
  const SweepAxis nums = parseGridSpec("wall.ke=[100,2.5e3,7]");
  EXPECT_EQ(nums.value(0).get<double>(), 100.0);
  EXPECT_EQ(nums.value(1).get<double>(), 2500.0);
  EXPECT_EQ(nums.value(2).get<double>(), 7.0);
}

// Grid points as a user types them: the decades of a log grid and the tenths of a linear one
// exactly (10, not 9.999999999999998; 0.1, not 0.09999999999999998; 0, not 5.6e-17), and every
// point within 1e-14 of its closed form, to at most 15 significant digits.
TEST(SweepSpec, GridPointsAreTheRoundValuesTyped) {
  auto values = [](const char* spec) {
    const SweepAxis a = parseGridSpec(spec);
    std::vector<double> out;
    for (long i = 0; i < a.size(); ++i) out.push_back(a.value(i).get<double>());
    return out;
  };
  EXPECT_EQ(values("impedance.kt=log:1:1000:4"), (std::vector<double>{1, 10, 100, 1000}));
  EXPECT_EQ(values("wall.ke=log:100:100000:4"), (std::vector<double>{100, 1000, 10000, 100000}));
  EXPECT_EQ(values("wall.x=-0.3:0.3:7"),
            (std::vector<double>{-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3}));
  EXPECT_EQ(values("wall.x=-1:0.2:7"), (std::vector<double>{-1, -0.8, -0.6, -0.4, -0.2, 0, 0.2}));
  const std::vector<double> kt = values("impedance.kt=log:10:1000:50");
  for (size_t i = 0; i < kt.size(); ++i) {
    const double exact = 10.0 * std::pow(100.0, double(i) / 49.0);
    EXPECT_NEAR(kt[i], exact, 1e-14 * exact) << i;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", kt[i]);
    EXPECT_EQ(std::strtod(buf, nullptr), kt[i]) << "more than 15 significant digits: " << i;
  }
}

TEST(SweepSpec, EveryBadSpecNamesThePart) {
  auto err = [](const char* spec) { return errorOf([&] { parseGridSpec(spec); }); };
  EXPECT_TRUE(has(err("impedance.kk=1:2:3"), "unknown key 'impedance.kk'"))
      << err("impedance.kk=1:2:3");
  EXPECT_TRUE(has(err("wall.ke=1:2:0"), "COUNT = 0 must be at least 1"));
  EXPECT_TRUE(has(err("wall.ke=1:2:-3"), "COUNT = -3 must be at least 1"));
  EXPECT_TRUE(has(err("wall.ke=1:2:2.5"), "COUNT = '2.5' is not a whole number"));
  EXPECT_TRUE(has(err("wall.ke=log:0:100:3"), "START = 0: log needs START > 0"));
  EXPECT_TRUE(has(err("impedance.kt=log:-1:100:3"), "log needs START > 0"));
  EXPECT_TRUE(has(err("wall.ke=5:1:3"), "STOP = 1 is less than START = 5"));
  EXPECT_TRUE(has(err("sim.plant=1:2:3"), "key: 'sim.plant' is not numeric"));
  EXPECT_TRUE(has(err("wall.enabled=0:1:2"), "is not numeric"));
  EXPECT_TRUE(has(err("trajectory.points=[1]"), "cannot be swept"));
  EXPECT_TRUE(has(err("wall.ke=abc:2:3"), "START = 'abc' is not a number"));
  EXPECT_TRUE(has(err("wall.ke=1:x:3"), "STOP = 'x' is not a number"));
  EXPECT_TRUE(has(err("wall.ke"), "needs KEY=START:STOP:COUNT"));
  EXPECT_TRUE(has(err("wall.ke=1:2"), "needs KEY=START:STOP:COUNT"));
  EXPECT_TRUE(has(err("wall.ke=[1,,2]"), "an empty value"));
  EXPECT_TRUE(has(err("wall.ke=[1,2"), "closing ']'"));
  EXPECT_TRUE(has(err("wall.ke=-5:10:3"), "START: wall.ke = -5 is out of range"));
  EXPECT_TRUE(has(err("wall.ke=[10,-5]"), "value '-5': wall.ke = -5 is out of range"));
  EXPECT_TRUE(has(err("sim.plant=[analytic,mujoco]"), "value 'mujoco'"));
  // nan and inf are numbers out of range, as in --set, not words.
  EXPECT_TRUE(has(err("impedance.kt=[1,nan]"), "value 'nan': impedance.kt = nan is out of range"))
      << err("impedance.kt=[1,nan]");
  EXPECT_TRUE(has(err("wall.ke=[inf]"), "wall.ke = inf is out of range"));

  long k = 0, n = 0;
  for (const char* s : {"0/3", "4/3", "3", "a/b", "1/0", "-1/3", "1/3x", ""})
    EXPECT_TRUE(has(errorOf([&] { parseShard(s, &k, &n); }), "--shard")) << s;
  parseShard("2/3", &k, &n);
  EXPECT_EQ(k, 2);
  EXPECT_EQ(n, 3);

  SweepSpec spec;
  EXPECT_TRUE(has(errorOf([&] { validateSweep(spec); }), "at least one --grid"));
  spec.axes = {parseGridSpec("wall.ke=1:2:3"), parseGridSpec("wall.ke=[5]")};
  EXPECT_TRUE(has(errorOf([&] { validateSweep(spec); }), "swept twice"));
  spec.axes.pop_back();
  spec.random = 0;
  EXPECT_TRUE(has(errorOf([&] { validateSweep(spec); }), "--random = 0 must be at least 1"));
}

TEST(SweepSpec, LinearEndsAreExactAndTheInsideEvenlySpaced) {
  const SweepAxis a = parseGridSpec("impedance.kt=0.1:0.7:7");
  EXPECT_EQ(a.value(0).get<double>(), 0.1);
  EXPECT_EQ(a.value(6).get<double>(), 0.7);  // not 0.1 + 0.6 · 1 rounded
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(a.value(i).get<double>(), 0.1 + 0.1 * i, 1e-15) << i;
  const SweepAxis one = parseGridSpec("impedance.kt=3:9:1");
  EXPECT_EQ(one.size(), 1);
  EXPECT_EQ(one.value(0).get<double>(), 3.0);  // COUNT = 1 is START
}

TEST(SweepSpec, LogValuesHaveAConstantRatio) {
  const SweepAxis a = parseGridSpec("wall.ke=log:100:100000:4");
  const double expected[] = {100.0, 1000.0, 10000.0, 100000.0};
  EXPECT_EQ(a.value(0).get<double>(), 100.0);
  EXPECT_EQ(a.value(3).get<double>(), 100000.0);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(a.value(i).get<double>(), expected[i], 1e-12 * expected[i]);
  const SweepAxis b = parseGridSpec("impedance.kt=log:10:1000:50");
  const double ratio = std::pow(100.0, 1.0 / 49.0);
  for (int i = 1; i < 50; ++i)
    EXPECT_NEAR(b.value(i).get<double>() / b.value(i - 1).get<double>(), ratio, 1e-13) << i;
}

SweepSpec twoAxes() {
  SweepSpec spec;
  spec.base = builtinScenario("paper");
  spec.axes = {parseGridSpec("impedance.kt=[1,2]"), parseGridSpec("wall.ke=[10,20,30]")};
  return spec;
}

TEST(SweepSpec, TheLastAxisVariesFastest) {
  const SweepSpec spec = twoAxes();
  ASSERT_EQ(sweepRunCount(spec), 6);
  const double kt[] = {1, 1, 1, 2, 2, 2}, ke[] = {10, 20, 30, 10, 20, 30};
  for (long r = 0; r < 6; ++r) {
    const auto p = sweepPoint(spec, r);
    EXPECT_EQ(p[0].get<double>(), kt[r]) << r;
    EXPECT_EQ(p[1].get<double>(), ke[r]) << r;
  }
  const Scenario sc = sweepScenario(spec, sweepPoint(spec, 4));
  EXPECT_EQ(sc.impedance.kt, Eigen::Vector2d(2, 2));  // a per-axis key: both axes
  EXPECT_EQ(sc.wall.ke, 20.0);
}

TEST(SweepSpec, Splitmix64IsTheReferenceSequence) {
  // splitmix64 seeded with 0 (Steele, Lea & Flood; the Java SplittableRandom / Vigna reference):
  EXPECT_EQ(splitmix64At(0, 0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(splitmix64At(0, 1), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(splitmix64At(0, 2), 0x06c45d188009454fULL);
  EXPECT_EQ(unitInterval(0), 0.0);
  EXPECT_EQ(unitInterval(~0ULL), 1.0 - 0x1.0p-53);  // below 1
}

TEST(SweepSpec, RandomPointsArePinnedDeterministicAndInRange) {
  SweepSpec spec;
  spec.base = builtinScenario("paper");
  spec.axes = {parseGridSpec("impedance.kt=10:20:2"), parseGridSpec("wall.ke=log:100:1e5:2"),
               parseGridSpec("impedance.dt=[1,2,3]")};
  spec.random = 2000;
  spec.seed = 0;
  // Run 0, axis 0 uses output 0: u = (0xe220a8397b1dcdaf >> 11) · 2^-53 = 7956156453446585 · 2^-53.
  const double u = 7956156453446585.0 * 0x1.0p-53;
  EXPECT_EQ(sweepPoint(spec, 0)[0].get<double>(), 10.0 + 10.0 * u);
  // Run 0, axis 2 uses output 2 (0x06c45d188009454f): u ≈ 0.0264 → the first listed value.
  EXPECT_EQ(sweepPoint(spec, 0)[2].get<double>(), 1.0);
  std::set<double> dts;
  double lo_ke = 1e9, hi_ke = 0, sum_log = 0;
  for (long r = 0; r < 2000; ++r) {
    const auto p = sweepPoint(spec, r);
    EXPECT_EQ(p, sweepPoint(spec, r));  // a pure function of the run index
    const double kt = p[0].get<double>(), ke = p[1].get<double>();
    EXPECT_GE(kt, 10.0);
    EXPECT_LT(kt, 20.0);
    EXPECT_GE(ke, 100.0);
    EXPECT_LE(ke, 1e5);
    lo_ke = std::min(lo_ke, ke);
    hi_ke = std::max(hi_ke, ke);
    sum_log += std::log10(ke);
    dts.insert(p[2].get<double>());
  }
  EXPECT_EQ(dts, (std::set<double>{1, 2, 3}));
  // Log-uniform: log10 Ke uniform on [2, 5], mean 3.5, sd of the mean 0.866/√2000 = 0.019.
  EXPECT_NEAR(sum_log / 2000, 3.5, 0.1);
  const auto seed0 = sweepPoint(spec, 0);
  spec.seed = 1;
  EXPECT_NE(sweepPoint(spec, 0), seed0);  // another seed, other points
}

TEST(SweepSpec, ShardsAndRangesSelectTheRightRuns) {
  SweepSpec spec = twoAxes();  // 6 runs
  spec.shard_k = 2;
  spec.shard_n = 4;  // runs 1 and 5
  EXPECT_EQ(sweepSelection(spec, 0, -1), (std::vector<long>{1, 5}));
  EXPECT_EQ(sweepSelectedCount(spec, 0, -1), 2);
  EXPECT_EQ(sweepSelectedCount(spec, 2, 6), 1);
  EXPECT_EQ(sweepSelectedCount(spec, 1, 2), 1);
  EXPECT_EQ(sweepSelectedCount(spec, 2, 5), 0);
  for (long k = 1; k <= 4; ++k)
    for (long b = 0; b <= 6; ++b)
      for (long e = b; e <= 6; ++e) {
        spec.shard_k = k;
        EXPECT_EQ(sweepSelectedCount(spec, b, e), long(sweepSelection(spec, b, e).size()));
      }
}

// ---------------------------------------------------------------------------------------------
// Running

SweepSpec shortSweep() {
  SweepSpec spec;
  spec.base = builtinScenario("paper");
  spec.base.trajectory.x0 = 0.195;  // contact within the short run
  spec.base.sim.duration = 0.4;
  spec.axes = {parseGridSpec("impedance.kt=log:10:1000:3"), parseGridSpec("wall.ke=[500,5000]")};
  return spec;
}

std::string csvOf(const SweepSpec& spec, SweepOptions opts) {
  std::string csv = sweepCsvHeader(spec);
  opts.on_row = [&](const SweepRow& row) { appendSweepCsvRow(&csv, row); };
  runSweep(spec, opts);
  return csv;
}

TEST(Sweep, RowsAreTheSameWhateverTheThreadsAndChunks) {
  const SweepSpec spec = shortSweep();
  SweepOptions one;
  one.jobs = 1;
  one.chunk = 4;
  SweepOptions many;
  many.jobs = 4;
  many.chunk = 1;
  const std::string a = csvOf(spec, one), b = csvOf(spec, many);
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 1 + 6);
}

TEST(Sweep, EachRowIsTheSingleRunsMetrics) {
  const SweepSpec spec = shortSweep();
  SweepOptions opts;
  opts.jobs = 2;
  std::vector<long> order;
  opts.on_row = [&](const SweepRow& row) {
    order.push_back(row.run);
    const RunMetrics m = runMetrics(sweepScenario(spec, sweepPoint(spec, row.run)));
    EXPECT_EQ(row.metrics.peak_force_n, m.peak_force_n);
    EXPECT_EQ(row.metrics.first_contact_s, m.first_contact_s);
    EXPECT_EQ(row.metrics.settling_time_s, m.settling_time_s);
    EXPECT_EQ(row.values, sweepPoint(spec, row.run));
  };
  const SweepSummary s = runSweep(spec, opts);
  EXPECT_EQ(order, (std::vector<long>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(s.done, 6);
  EXPECT_EQ(s.ok, 6);
}

TEST(Sweep, RefusedAndDivergedRunsAreRows) {
  SweepSpec spec;
  spec.base = builtinScenario("paper");
  spec.base.trajectory.kind = TrajectoryKind::kHold;
  spec.base.trajectory.x0 = 0.21;  // pressed 1 cm into the wall from the start
  spec.base.sim.duration = 0.05;
  // h = 1e-3 s makes the inner loop unstable (refused by validate); Ke = 1e7 N/m diverges.
  spec.axes = {parseGridSpec("sim.step=[1e-4,1e-3]"), parseGridSpec("wall.ke=[2000,1e7]")};
  std::vector<SweepRow> rows;
  SweepOptions opts;
  opts.on_row = [&](const SweepRow& r) { rows.push_back(r); };
  const SweepSummary s = runSweep(spec, opts);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].metrics.status, RunStatus::kOk);
  EXPECT_EQ(rows[1].metrics.status, RunStatus::kDiverged);
  EXPECT_TRUE(has(rows[1].metrics.message, "diverged at t = ")) << rows[1].metrics.message;
  EXPECT_EQ(rows[2].metrics.status, RunStatus::kRefused);
  EXPECT_TRUE(has(rows[2].metrics.message, "unstable")) << rows[2].metrics.message;
  EXPECT_EQ(s.ok, 1);
  EXPECT_EQ(s.diverged, 1);
  EXPECT_EQ(s.refused, 2);
  // A refused row has every metric empty; the message is quoted when it holds a comma or quote.
  std::string line;
  appendSweepCsvRow(&line, rows[2]);
  EXPECT_EQ(line.rfind("2,0.001,2000,refused,,,,,,,,,,,,,", 0), 0u) << line;
  SweepRow quoted;
  quoted.metrics.status = RunStatus::kDiverged;
  quoted.metrics.message = "a, \"b\"";
  std::string q;
  appendSweepCsvRow(&q, quoted);
  EXPECT_EQ(q.substr(q.size() - 12), ",\"a, \"\"b\"\"\"\n") << q;
}

TEST(Sweep, RangeAndShardRunOnlyTheirRows) {
  SweepSpec spec = shortSweep();
  spec.shard_k = 2;
  spec.shard_n = 2;
  SweepOptions opts;
  opts.begin = 2;
  opts.end = 6;
  std::vector<long> runs;
  opts.on_row = [&](const SweepRow& r) { runs.push_back(r.run); };
  EXPECT_EQ(runSweep(spec, opts).done, 2);
  EXPECT_EQ(runs, (std::vector<long>{3, 5}));
}

TEST(Sweep, CancelStopsSoon) {
  SweepSpec spec = shortSweep();
  spec.axes = {parseGridSpec("impedance.kt=log:10:1000:40")};
  std::atomic<bool> cancel{false};
  SweepOptions opts;
  opts.jobs = 2;
  opts.chunk = 1;
  opts.cancel = &cancel;
  opts.on_row = [&](const SweepRow&) { cancel = true; };
  const SweepSummary s = runSweep(spec, opts);
  EXPECT_TRUE(s.cancelled);
  EXPECT_GE(s.done, 1);
  EXPECT_LT(s.done, 40);
}

TEST(Sweep, AnExceptionFromOnRowStopsAndIsRethrown) {
  SweepSpec spec = shortSweep();
  SweepOptions opts;
  opts.on_row = [](const SweepRow&) { throw std::runtime_error("disk full"); };
  EXPECT_THROW(runSweep(spec, opts), std::runtime_error);
}

TEST(Sweep, ColumnsHoldTheCsvsValues) {
  const SweepSpec spec = shortSweep();
  std::string csv = sweepCsvHeader(spec);
  SweepOptions opts;
  opts.on_row = [&](const SweepRow& row) { appendSweepCsvRow(&csv, row); };
  const SweepColumns c = runSweepColumns(spec, opts);
  ASSERT_EQ(c.run.size(), 6u);
  // Rebuild the CSV from the columns; it must be the same text.
  std::string again = sweepCsvHeader(spec);
  for (size_t i = 0; i < c.run.size(); ++i) {
    again += std::to_string(c.run[i]);
    for (size_t a = 0; a < c.axis_keys.size(); ++a) again += "," + c.axis_text[a][i];
    again += "," + c.status[i];
    for (size_t m = 0; m < c.metric_names.size(); ++m) {
      again += ",";
      const double v = c.metrics[m][i];
      if (!std::isnan(v)) {
        char buf[32];
        again.append(buf, std::to_chars(buf, buf + 32, v).ptr);
      }
    }
    again += "," + c.message[i] + "\n";
  }
  EXPECT_EQ(again, csv);
  EXPECT_EQ(c.axis_values[1][1], 5000.0);
}

}  // namespace
}  // namespace implab
