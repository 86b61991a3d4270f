// run(): one scenario at full speed, its rows as NumPy arrays named like the CLI's CSV columns.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <optional>
#include <vector>

#include "bindings.h"
#include "implab/run.h"
#include "implab/run_log.h"
#include "interrupt.h"
#include "py_json.h"

namespace py = pybind11;

namespace implab::python {

namespace {

constexpr const char* kRunDoc =
    R"doc(Runs a scenario from t = 0 to sim.duration at full speed, as `impedance-lab-cli run`.

run(sc, sample=None) -> dict

sc is a Scenario, a built-in name, a JSON file path or a dict. A file or dict may hold an
experiment's events (a scenario with "events", or a run's JSON record, the CLI's or the desktop
program's export): they are replayed, as by the CLI's `run`. sample is the row interval in
seconds, a positive multiple of sim.step (the CLI's --sample); None is a record's own interval
(its "sample_s", so that the rows are its CSV's), else 0.001. Rows at t = 0 and at the final
time are always included.

Returns a dict of NumPy arrays keyed by the CLI's CSV column names (columns() lists them with
their units): t, x, y, xd, yd, xr, yr, fx, fy, q1, q2, dq1, dq2, u1, u2, vx, vy, ex, ey,
penetration, contact, out_of_reach, kinetic, potential (float64; contact and out_of_reach are
bool), each value equal to the CLI's CSV for the same run. Besides the arrays:
  "status"   "ok", or "diverged" when the run stopped (the arrays then hold the rows up to the
             last finite one; a diverged run does not raise)
  "message"  why it diverged and when; "" when ok
  "metrics"  {name: value} of the per-run metrics (metrics() lists them; NaN when empty)

A bad scenario or sample raises ScenarioError (a ValueError) with the CLI's message. The
simulation runs without the GIL; Ctrl+C interrupts it.

    >>> r = run("paper")
    >>> r["fx"].max(), r["status"]
    >>> r = run(Scenario({"impedance.kt": 30}), sample=0.01))doc";

py::dict runScenario(py::handle source, std::optional<double> sample_arg) {
  const Experiment exp = experimentFrom(source);
  const double sample = sample_arg ? *sample_arg : recordSampleOf(source).value_or(1e-3);
  const Scenario& sc = exp.scenario;
  validate(sc);
  const long stride = sampleStride(sample, sc.sim.step);
  const long n = stepCount(sc.sim.duration, sc.sim.step);
  // k = 0, every stride, k = n; a reset restarts the step grid (at most one row cut short before
  // it) and emits its own row, and it can come at a row: at most three more rows each.
  long resets = 0;
  for (const Event& e : exp.events) resets += e.kind == Event::Kind::kReset;
  const long rows = 1 + n / stride + (n % stride != 0 ? 1 : 0) + 3 * resets;

  const std::vector<CsvColumn>& columns = csvColumns();
  std::vector<py::array> arrays;
  std::vector<double*> numbers(columns.size(), nullptr);
  std::vector<bool*> flags(columns.size(), nullptr);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].flag) {
      py::array_t<bool> a(rows);
      flags[c] = a.mutable_data();
      arrays.push_back(std::move(a));
    } else {
      py::array_t<double> a(rows);
      numbers[c] = a.mutable_data();
      arrays.push_back(std::move(a));
    }
  }

  RunResult result;
  long filled = 0;
  bool overflow = false;
  std::atomic<bool> cancel{false};
  InterruptPoll interrupt;
  {
    py::gil_scoped_release nogil;
    Simulator sim(sc);
    RunOptions opts;
    opts.sample = sample;
    opts.events = &exp.events;
    opts.on_row = [&](const Snapshot& s) {
      if (filled == rows) {  // cannot happen (the bound above); never write past the end
        overflow = true;
        return;
      }
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const double v = columns[c].value(s);
        if (flags[c])
          flags[c][filled] = v != 0.0;
        else
          numbers[c][filled] = v;
      }
      ++filled;
    };
    opts.on_progress = [&](double) {
      if (interrupt.poll()) cancel = true;
    };
    opts.cancel = &cancel;
    result = runToEnd(sim, opts);
  }
  if (interrupt.raised()) throw py::error_already_set();
  if (overflow) throw std::logic_error("run(): more rows than the run's step count allows");

  py::dict out;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (filled < rows) arrays[c].resize({filled});  // a diverged run: the rows that ran
    out[columns[c].name] = arrays[c];
  }
  out["status"] = result.diverged ? "diverged" : "ok";
  out["message"] = result.message;
  py::dict metrics;
  // The JSON record's values (a count is an int there), an empty one NaN, as NumPy reads it.
  const nlohmann::ordered_json record = metricsJson(result.metrics);
  for (const auto& [name, value] : record.items())
    metrics[py::str(name)] = value.is_null() ? py::float_(std::nan("")) : fromJson(value);
  out["metrics"] = metrics;
  return out;
}

// A table of columns (CSV or metrics) as a list of dicts: name, unit, and help where it has one.
template <class Columns>
py::list describe(const Columns& columns) {
  py::list out;
  for (const auto& c : columns) {
    py::dict d;
    d["name"] = c.name;
    d["unit"] = c.unit;
    if constexpr (requires { c.help; }) d["help"] = c.help;
    out.append(d);
  }
  return out;
}

}  // namespace

void bindRun(py::module_& m) {
  m.def("run", &runScenario, py::arg("sc"), py::arg("sample") = py::none(), kRunDoc);
  m.def(
      "columns", [] { return describe(csvColumns()); },
      "The columns of run()'s result and of the CLI's CSV, in order: a list of dicts with "
      "\"name\" and \"unit\".");
  m.def(
      "metrics", [] { return describe(metricColumns()); },
      "The per-run metrics of run()'s \"metrics\" and sweep()'s columns, in the sweep CSV's "
      "order: a list of dicts with \"name\", \"unit\" and \"help\".");
}

}  // namespace implab::python
