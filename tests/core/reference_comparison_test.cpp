// Reference curves (reference_curve.h) and the run's error against them
// (reference_comparison.h), against hand computations.
#include "implab/reference_comparison.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>

#include "test_support.h"

namespace implab {
namespace {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

const ColumnError& column(const std::vector<ColumnError>& e, RefQuantity q) {
  for (const ColumnError& c : e)
    if (c.quantity == q) return c;
  throw std::runtime_error("column missing");
}

Scenario shortRun(double duration) {
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = duration;
  return sc;
}

TEST(ReferenceComparison, OffsetAndRampAtTheRunsOwnTimes) {
  // The run's own rows, one per millisecond for 6 s (contact from 5 s: fx is not zero), with
  // x offset by c, y by a ramp a·t and fx by d. Errors (run − reference): x: −c everywhere, so
  // RMS = max = c; y: a·t_j, so RMS = a √(Σ t_j² / N) and max = a·T at T; fx: −d.
  const std::vector<Snapshot> rows = test::runRows(shortRun(6.0), 1e-3);
  const double c = 1.5e-3, a = 2e-3, d = 0.25;
  std::string csv = "Time, X, Y, FX\n";  // names in another case, spaces around them
  for (const Snapshot& s : rows)
    csv += num(s.t) + "," + num(s.x(0) + c) + "," + num(s.x(1) - a * s.t) + "," + num(s.f(0) + d) +
           "\n";
  ReferenceComparison cmp(parseReferenceCsv(csv));
  ASSERT_EQ(cmp.reference().quantities.size(), 3u);
  Simulator sim(shortRun(6.0));
  RunOptions opts;
  opts.on_step = [&](const Snapshot& s) {
    cmp.add(s);
    return true;
  };
  runToEnd(sim, opts);

  const auto e = cmp.errors();
  const long n = 6001;  // t = 0, 0.001, ..., 6
  const double sum_t2 = 1e-6 * double(n - 1) * double(n) * double(2 * n - 1) / 6.0;
  const ColumnError& ex = column(e, RefQuantity::kX);
  const ColumnError& ey = column(e, RefQuantity::kY);
  const ColumnError& ef = column(e, RefQuantity::kFx);
  EXPECT_EQ(ex.samples, n);
  EXPECT_NEAR(ex.rms, c, 1e-12);
  EXPECT_NEAR(ex.max, c, 1e-12);
  EXPECT_NEAR(ey.rms, a * std::sqrt(sum_t2 / double(n)), 1e-12);
  EXPECT_NEAR(ey.max, a * 6.0, 1e-12);
  EXPECT_NEAR(ey.t_max, 6.0, 1e-9);
  EXPECT_NEAR(ef.rms, d, 1e-9);
  EXPECT_NEAR(ef.max, d, 1e-9);
}

TEST(ReferenceComparison, ReferenceBetweenTheRunsSamplesIsInterpolatedLinearly) {
  // Reference times that fall between steps, some before the run and after its end. Expected
  // values by hand: the linear interpolation of the full-resolution rows around each time, plus a
  // known profile g(t) = 1e-3 sin(3t), so that the errors are −g(t_j).
  const Scenario sc = shortRun(0.5);
  const double h = sc.sim.step;
  const std::vector<Snapshot> rows = test::runRows(sc, h);
  std::string csv = "t,x,y\n";
  std::vector<double> g_in;
  for (double t = -0.05; t < 0.6; t += 0.00731) {
    double x = 0.0, y = 0.0;
    if (t >= 0.0 && t <= 0.5) {
      const auto k = static_cast<size_t>(std::floor(t / h));
      const Snapshot& s0 = rows[k];
      const Snapshot& s1 = rows[std::min(k + 1, rows.size() - 1)];
      const double w = s1.t > s0.t ? (t - s0.t) / (s1.t - s0.t) : 0.0;
      x = s0.x(0) + w * (s1.x(0) - s0.x(0));
      y = s0.x(1) + w * (s1.x(1) - s0.x(1));
      g_in.push_back(1e-3 * std::sin(3.0 * t));
    }
    const double g = 1e-3 * std::sin(3.0 * t);
    csv += num(t) + "," + num(x + g) + "," + num(y + g) + "\n";
  }
  ReferenceComparison cmp(parseReferenceCsv(csv));
  for (const Snapshot& s : rows) cmp.add(s);
  double sum = 0.0, max = 0.0;
  for (double g : g_in) {
    sum += g * g;
    max = std::max(max, std::abs(g));
  }
  for (const ColumnError& e : cmp.errors()) {
    EXPECT_EQ(e.samples, static_cast<long>(g_in.size()));
    EXPECT_NEAR(e.rms, std::sqrt(sum / double(g_in.size())), 1e-12);
    EXPECT_NEAR(e.max, max, 1e-12);
  }
}

TEST(ReferenceComparison, StreamingMatchesTheSameRunAtAnotherSampling) {
  // A reference exactly equal to the run at its own step times gives zero error.
  const Scenario sc = shortRun(0.3);
  const std::vector<Snapshot> rows = test::runRows(sc, sc.sim.step);
  std::string csv = "t,x,y,fx,fy\n";
  for (size_t k = 0; k < rows.size(); k += 7)
    csv += num(rows[k].t) + "," + num(rows[k].x(0)) + "," + num(rows[k].x(1)) + "," +
           num(rows[k].f(0)) + "," + num(rows[k].f(1)) + "\n";
  ReferenceComparison cmp(parseReferenceCsv(csv));
  for (const Snapshot& s : rows) cmp.add(s);
  for (const ColumnError& e : cmp.errors()) {
    EXPECT_EQ(e.samples, static_cast<long>((rows.size() + 6) / 7));
    EXPECT_LT(e.max, 1e-15);
  }
}

TEST(ReferenceCurve, ColumnMapReadsOtherNames) {
  ReferenceColumnMap map;
  map.time = "seconds";
  map.columns[static_cast<int>(RefQuantity::kX)] = "pos_x";
  map.columns[static_cast<int>(RefQuantity::kY)] = "-";  // present but not wanted
  const ReferenceCurve r =
      parseReferenceCsv("# from a lab\nseconds,pos_x,y\n0,1,2\n0.5,3,4\n", map);
  ASSERT_EQ(r.quantities.size(), 1u);
  EXPECT_EQ(r.quantities[0], RefQuantity::kX);
  EXPECT_EQ(r.t, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(r.values[0], (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(csvColumnNames("seconds, pos_x ,y\n1,2,3\n"),
            (std::vector<std::string>{"seconds", "pos_x", "y"}));
}

// A spreadsheet's "CSV UTF-8" starts with a byte order mark: the header is read without it.
TEST(ReferenceCurve, AByteOrderMarkIsNotPartOfTheHeader) {
  const std::string bom = "\xEF\xBB\xBF";
  const ReferenceCurve r = parseReferenceCsv(bom + "t,x\r\n0,1\r\n0.5,3\r\n", {});
  ASSERT_EQ(r.quantities.size(), 1u);
  EXPECT_EQ(r.quantities[0], RefQuantity::kX);
  EXPECT_EQ(r.t, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(csvColumnNames(bom + "t,x\n0,1\n"), (std::vector<std::string>{"t", "x"}));
}

void expectRefused(const std::string& csv, const std::string& reason) {
  try {
    parseReferenceCsv(csv, {}, "ref.csv");
    ADD_FAILURE() << "accepted: " << csv;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "compare");
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
  }
}

TEST(ReferenceCurve, RefusesWhatItCannotUse) {
  expectRefused("", "empty");
  expectRefused("t,a,b\n0,1,2\n", "no usable column");
  expectRefused("x,y\n1,2\n", "no time column");
  expectRefused("t,x\n0,1\n0.1,2\n0.1,3\n", "time is not strictly increasing at line 4");
  expectRefused("t,x\n0,1\n-1,2\n", "not strictly increasing");
  expectRefused("t,x\n0,1\n0.1,abc\n", "line 3, column x: 'abc' is not a finite number");
  expectRefused("t,x\n0,nan\n", "not a finite number");
  expectRefused("t,x,y\n0,1\n", "line 2 has 2 cells, the header 3");
  expectRefused("t,x\n0,0.1\n1,0.1,5\n", "line 3 has 3 cells, the header 2");  // extra cell
  expectRefused("t,x\n", "no data rows");
  // Ambiguous headers: a name twice, or both names of the time.
  expectRefused("t,x,x\n0,1,2\n", "names 'x' twice (columns 2 and 3)");
  expectRefused("t,X,x\n0,1,2\n", "names 'x' twice");
  expectRefused("t,time,x\n0,0,1\n", "both a 't' and a 'time' column");
}

TEST(ReferenceCurve, NoOverlapIsRefused) {
  const ReferenceCurve r = parseReferenceCsv("t,x\n20,1\n21,2\n");
  EXPECT_THROW(checkOverlap(r, 0.0, 15.0), ScenarioError);
  EXPECT_NO_THROW(checkOverlap(r, 0.0, 20.0));
  try {
    checkOverlap(r, 0.0, 15.0);
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("no overlap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace implab
