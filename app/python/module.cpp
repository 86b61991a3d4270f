// The Python module impedance_lab._impedance_lab (re-exported by the package impedance_lab).
#include <pybind11/pybind11.h>

#include "bindings.h"

namespace py = pybind11;

namespace {

constexpr const char* kModuleDoc =
    R"doc(Impedance Lab from Python: the paper's impedance-control experiment and sweeps.

A planar two-link arm follows a Cartesian trajectory under computed-torque control; a wall, a
one-sided spring-damper, stands in its way; a position-based impedance filter
Mt ë + Dt ė + Kt e = f bends the reference. This module runs the same C++ core as
impedance-lab-cli, with the same scenarios, keys, messages and numbers.

Scenarios
    Scenario("paper")                      a built-in scenario (scenarios() lists them)
    Scenario("my-scenario.json")           a scenario file (the CLI's --scenario FILE)
    Scenario({"impedance": {"kt": 30}})    a dict in the file's structure
    sc.set("impedance.kt", 45)             the CLI's --set impedance.kt=45
    sc["wall.ke"]                          read a parameter
    sc.to_dict(), sc.to_json()             the scenario file's structure, or its text
    parameters()                           every key, default, unit and range (the CLI's `list`)

One run (impedance-lab-cli run)
    r = run("paper")                       dict of NumPy arrays, one per CSV column
    r = run(sc, sample=0.01)               --sample: the row interval [s]
    r["t"], r["fx"], r["x"]                the CLI's CSV columns (columns() lists them)
    r["status"], r["metrics"]              "ok" or "diverged"; the per-run metrics

Sweeps (impedance-lab-cli sweep)
    s = sweep("paper", {"impedance.kt": "log:30:300:3", "wall.ke": [500, 5000, 50000]})
    s = sweep(sc, {"impedance.dt": "0:40:5"}, random=100, seed=1, jobs=2)
    s["impedance.kt"], s["peak_force_n"], s["status"]    one array per swept key and metric
  Grid specs as the CLI's --grid: "START:STOP:COUNT" (linear), "log:START:STOP:COUNT", or a list
  of values; the last key varies fastest. random=N draws N points from the grids' ranges
  instead (log-uniform for log grids), seeded by seed.

On a cluster
    import impedance_lab.dask              Dask's distributed (Debian: python3-distributed)
    impedance_lab.dask.sweep(client, sc, grid)           the same result as sweep()

Errors
    Bad input raises ScenarioError, a ValueError, with the CLI's message (the one it prints
    before exiting with code 2): the key, the value and what is allowed. A run that diverges
    is a result with status "diverged", not an exception.

Example
    >>> import impedance_lab as il
    >>> r = il.run("paper")
    >>> round(float(abs(r["fx"]).max()), 1)          # peak force with the filter [N]
    17.1
    >>> r = il.run(il.Scenario("paper-no-impedance"))
    >>> round(float(abs(r["fx"]).max()))             # and without it
    177
)doc";

// ScenarioError: a ValueError subclass carrying the key at fault as .field.
void bindErrors(py::module_& m) {
  static PyObject* error = PyErr_NewExceptionWithDoc(
      "impedance_lab.ScenarioError",
      "Bad input: the message names the key, the value and what is allowed (the CLI's exit-2 "
      "message). .field is the key at fault (empty when none).",
      PyExc_ValueError, nullptr);
  m.add_object("ScenarioError", py::handle(error));  // the module keeps a reference; so do we
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const implab::ScenarioError& e) {
      py::object err =
          py::reinterpret_steal<py::object>(PyObject_CallFunction(error, "s", e.what()));
      if (!err) return;  // the call set its own error
      err.attr("field") = e.field();
      PyErr_SetObject(error, err.ptr());
    }
  });
}

}  // namespace

PYBIND11_MODULE(_impedance_lab, m) {
  m.doc() = kModuleDoc;
  m.attr("__version__") = IMPLAB_VERSION;
  bindErrors(m);
  implab::python::bindScenario(m);
  implab::python::bindRun(m);
  implab::python::bindSweep(m);
}
