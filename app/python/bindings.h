// The parts of the Python module `impedance_lab._impedance_lab`, one file each, put together by
// module.cpp. The module is a front end like the CLI: it holds no simulation logic of its own.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>

#include "implab/event.h"
#include "implab/scenario.h"

namespace implab::python {

void bindScenario(pybind11::module_& m);  // class Scenario, scenarios(), parameters()
void bindRun(pybind11::module_& m);       // run(), columns(), metrics()
void bindSweep(pybind11::module_& m);     // sweep(), sweep_size()

// What every function taking a scenario accepts: a Scenario, a built-in name, a JSON file path
// (str or os.PathLike), or a dict in the scenario file's structure. Raises ScenarioError.
Scenario scenarioFrom(pybind11::handle source);
// What run() accepts: the same, and a file or dict may hold an experiment's events too (a
// scenario with "events", or a run's record), which run() replays as the CLI's `run` does.
Experiment experimentFrom(pybind11::handle source);
// A run's record's row interval (its "sample_s"), when the source is a record (a file or dict);
// run() takes it when no sample is given, as the CLI's `run` does without --sample.
std::optional<double> recordSampleOf(pybind11::handle source);

}  // namespace implab::python
