// sweep(): a grid or random sweep of a scenario, the CLI's `sweep` rows as NumPy columns. The
// spec is parsed, and the runs are made, by core's sweep (sweep.h), the same code as the CLI's.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bindings.h"
#include "implab/sweep.h"
#include "interrupt.h"
#include "py_json.h"

namespace py = pybind11;

namespace implab::python {

namespace {

constexpr const char* kSweepDoc =
    R"doc(Runs a sweep of a scenario, as `impedance-lab-cli sweep`, and returns its rows as columns.

sweep(sc, grid, random=None, seed=None, jobs=None, begin=0, end=None) -> dict

sc      the base scenario: a Scenario, a built-in name, a JSON file path or a dict
grid    {key: spec}: each swept parameter key (any numeric key of parameters(), or any key with
        listed values) and its values, in the CLI's --grid forms:
          "START:STOP:COUNT"        linear, COUNT values including both ends
          "log:START:STOP:COUNT"    logarithmic
          [V1, V2, ...]             listed values (numbers or words), or the string "[V1,V2]"
        Several keys make the product; the last one varies fastest (dict order).
random  N: N points drawn from the grids' ranges (log-uniform for log grids) instead of the
        product, with the CLI's generator, so the same points on every platform
seed    the seed of those draws (--seed; only with random, default 0)
jobs    worker threads (--jobs); None: every core. The result does not depend on it.
begin, end
        only the runs with index in [begin, end) (end None: to the last), e.g. one chunk of a
        distributed sweep; the rows are those of the whole sweep's, in run order

Returns a dict of equal-length columns, one row per run in run order (the CLI's CSV rows):
  "run"            int64 run index
  <each key>       float64 values (a str array for listed words)
  "status"         str array: "ok", "diverged" or "refused" (a refused point is a row, not an
                   error)
  <each metric>    float64, NaN where the CSV's field is empty (metrics() lists the names)
  "message"        list of str: why a run diverged or was refused; "" when ok
Every number equals the CLI's CSV for the same spec, bit for bit.

A bad spec (unknown key, COUNT < 1, log of a non-positive value, STOP < START, a value out of
the key's range) raises ScenarioError (a ValueError) with the CLI's message before any run.
The runs go without the GIL; Ctrl+C stops them.

    >>> s = sweep("paper", {"impedance.kt": "log:30:300:3", "wall.ke": [500, 5000, 50000]})
    >>> s["impedance.kt"], s["wall.ke"], s["peak_force_n"]
    >>> s = sweep("paper", {"impedance.dt": "0:40:5", "wall.ke": "log:100:1e5:4"},
    ...           random=50, seed=7))doc";

constexpr const char* kSweepSizeDoc = R"doc(Checks a sweep's spec and returns its number of runs.

sweep_size(sc, grid, random=None, seed=None) -> int

The arguments as sweep()'s. A bad spec raises ScenarioError (a ValueError) with the CLI's
message. Nothing runs.)doc";

// Takes over a vector's storage: the array frees it when Python drops the array.
template <class T>
py::array_t<T> toArray(std::vector<T>&& v) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(static_cast<py::ssize_t>(owned->size()), owned->data(), free_it);
}

py::object strArray(const std::vector<std::string>& texts) {
  py::list items(texts.size());
  for (std::size_t i = 0; i < texts.size(); ++i) items[i] = py::str(texts[i]);
  return py::module_::import("numpy").attr("array")(items, py::arg("dtype") = "str");
}

// One grid entry as the CLI's --grid KEY=SPEC: a string as it is, a list as [V1,V2,...] with
// each value as the CLI's CSV writes it (numbers in shortest round-trip form).
std::string gridSpecText(const std::string& key, py::handle spec) {
  if (py::isinstance<py::str>(spec)) return key + "=" + py::cast<std::string>(spec);
  const nlohmann::json values = toJson(spec);
  if (!values.is_array())
    throw py::type_error("grid['" + key +
                         "'] must be a spec string (\"START:STOP:COUNT\", "
                         "\"log:START:STOP:COUNT\") or a list of values");
  std::string text = key + "=[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i].is_array() || values[i].is_object() || values[i].is_null())
      throw py::type_error("grid['" + key + "'] lists numbers or words, not " + values[i].dump());
    if (i) text += ',';  // appended, not "," + value: GCC 12 warns (wrongly) on that at LTO
    text += sweepValueText(values[i]);
  }
  return text + "]";
}

SweepSpec sweepSpec(py::handle sc, py::handle grid, py::handle random, py::handle seed) {
  SweepSpec spec;
  spec.base = scenarioFrom(sc);
  validate(spec.base);
  if (!PyMapping_Check(grid.ptr()) || !py::hasattr(grid, "items"))
    throw py::type_error("grid must be a dict {key: spec}, e.g. {\"impedance.kt\": \"10:100:5\"}");
  for (auto item : py::dict(py::reinterpret_borrow<py::object>(grid))) {
    if (!py::isinstance<py::str>(item.first)) throw py::type_error("grid keys must be str");
    const std::string key = py::cast<std::string>(item.first);
    spec.axes.push_back(parseGridSpec(gridSpecText(key, item.second), spec.base));
  }
  if (!random.is_none()) {
    if (!PyIndex_Check(random.ptr())) throw py::type_error("random must be a whole number");
    spec.random = py::cast<long>(py::reinterpret_steal<py::object>(PyNumber_Index(random.ptr())));
  }
  if (seed.is_none()) {  // 0, as the CLI's default
    validateSweep(spec);
    return spec;
  }
  // As the CLI's --seed without --random.
  if (random.is_none()) throw ScenarioError("seed", "seed is only for random=N");
  if (!PyIndex_Check(seed.ptr())) throw py::type_error("seed must be a whole number");
  const py::object s = py::reinterpret_steal<py::object>(PyNumber_Index(seed.ptr()));
  const unsigned long long value = PyLong_AsUnsignedLongLong(s.ptr());
  if (value == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {  // negative or ≥ 2^64
    PyErr_Clear();
    throw ScenarioError("seed", "seed = " + py::cast<std::string>(py::str(s)) +
                                    " must be a whole number from 0 to 2^64 - 1");
  }
  spec.seed = value;
  validateSweep(spec);
  return spec;
}

py::dict runSweepToDict(py::handle sc, py::handle grid, py::handle random, py::handle seed,
                        py::handle jobs, long begin, py::handle end) {
  const SweepSpec spec = sweepSpec(sc, grid, random, seed);
  SweepOptions opts;
  if (!jobs.is_none()) {
    // A whole number of threads (an int, or a float such as 2.0), named in the refusal otherwise.
    const bool number = py::isinstance<py::int_>(jobs) || py::isinstance<py::float_>(jobs);
    const double j = number ? py::cast<double>(jobs) : 0.0;
    const std::string shown = py::cast<std::string>(py::repr(jobs));
    if (!number || std::floor(j) != j)
      throw ScenarioError(
          "jobs", "jobs = " + shown + " must be a whole number of threads (None: every core)");
    if (!(j >= 1.0 && j <= 4096.0))
      throw ScenarioError("jobs", "jobs = " + shown + " must be 1 to 4096 (None: every core)");
    opts.jobs = int(j);
  }
  const long runs = sweepRunCount(spec);
  opts.begin = begin;
  opts.end = end.is_none() ? runs : py::cast<long>(end);
  if (opts.begin < 0 || opts.begin > opts.end || opts.end > runs)
    throw ScenarioError("runs", "runs [" + std::to_string(opts.begin) + ", " +
                                    std::to_string(opts.end) + ") must lie within [0, " +
                                    std::to_string(runs) + "), the sweep's runs");
  std::atomic<bool> cancel{false};
  InterruptPoll interrupt;
  opts.cancel = &cancel;
  // After each row, and while a chunk of long runs is awaited: Ctrl+C is seen within 0.1 s.
  auto poll = [&] {
    if (interrupt.poll()) cancel = true;
  };
  opts.on_progress = [&](long, long) { poll(); };
  opts.on_wait = poll;

  SweepColumns cols;
  {
    py::gil_scoped_release nogil;
    cols = runSweepColumns(spec, opts);
  }
  if (interrupt.raised()) throw py::error_already_set();

  py::dict out;
  out["run"] = toArray(std::move(cols.run));
  for (std::size_t a = 0; a < cols.axis_keys.size(); ++a) {
    bool words = false;
    for (double v : cols.axis_values[a]) words = words || std::isnan(v);
    if (words)
      out[py::str(cols.axis_keys[a])] = strArray(cols.axis_text[a]);
    else
      out[py::str(cols.axis_keys[a])] = toArray(std::move(cols.axis_values[a]));
  }
  out["status"] = strArray(cols.status);
  for (std::size_t m = 0; m < cols.metric_names.size(); ++m)
    out[py::str(cols.metric_names[m])] = toArray(std::move(cols.metrics[m]));
  out["message"] = py::cast(cols.message);
  return out;
}

}  // namespace

void bindSweep(py::module_& m) {
  m.def("sweep", &runSweepToDict, py::arg("sc"), py::arg("grid"), py::arg("random") = py::none(),
        py::arg("seed") = py::none(), py::arg("jobs") = py::none(), py::kw_only(),
        py::arg("begin") = 0, py::arg("end") = py::none(), kSweepDoc);
  m.def(
      "sweep_size",
      [](py::handle sc, py::handle grid, py::handle random, py::handle seed) {
        return sweepRunCount(sweepSpec(sc, grid, random, seed));
      },
      py::arg("sc"), py::arg("grid"), py::arg("random") = py::none(), py::arg("seed") = py::none(),
      kSweepSizeDoc);
}

}  // namespace implab::python
