// Kept runs in a scenario file: the runs a user kept for comparison, saved beside the scenario so
// that opening the file re-runs and restores them.
//
//   "kept_runs": [
//     {"name": "Kt=45 Dt=20", "set": {"impedance.kt": 45, "impedance.dt": 20, "sim.duration": 3},
//      "events": [{"step": 20000, "set": {"wall.ke": 5000}}]},
//     ...
//   ]
// Each entry's experiment is the file's scenario with "set" assigned (dotted keys, as in an event;
// sim.step and sim.duration allowed, since the kept run starts from t = 0), then validated, plus
// its "events" (optional, validated against that scenario as a file's events are). "name" is a
// string. The CLI loads such a file and ignores the kept runs, but refuses a malformed entry
// (ScenarioError naming "kept_runs[i].field", the value and what is allowed).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "implab/event.h"
#include "implab/scenario.h"

namespace implab {

struct KeptRunSpec {
  std::string name;
  Experiment experiment;  // the scenario at t = 0 and its events
};

// Parses and validates a "kept_runs" array against the file's scenario; null gives none.
std::vector<KeptRunSpec> keptRunsFromJson(const nlohmann::json& kept, const Scenario& base);
// One entry: "set" holds every parameter where run.experiment.scenario differs from base.
nlohmann::ordered_json keptRunToJson(const KeptRunSpec& run, const Scenario& base);
// A scenario file read once: its experiment (as loadExperiment gives it) and its kept runs (none
// for a built-in name, a run's record or a file without them). Throws ScenarioError with the path.
struct ExperimentFile {
  Experiment experiment;
  std::vector<KeptRunSpec> kept;
};
ExperimentFile loadExperimentFile(const std::string& name_or_path);

}  // namespace implab
