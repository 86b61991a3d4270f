// Events: every live change of an experiment, at a step index k.
//
// An experiment is a scenario at t = 0 plus a list of events. Event k takes effect at the step
// boundary after step k: the row (snapshot) at k is what step k produced, before the event; step
// k + 1 is computed with the event applied. Several events at one k apply in their order.
//
//   set           parameter assignments {dotted key: JSON value}, as in a scenario file; applied
//                 together, then the whole scenario is validated (Simulator::setScenario)
//   perturbation  the Ctrl+drag spring: its anchor [m] and on/off, never its force, so the force
//                 is recomputed identically on replay (stiffness and damping are Perturbation's)
//   reset         the arm back at its start pose (θ = IK(Pd(0)), θ̇ = 0, e = ė = 0) with the
//                 parameters then in force, t back to 0. k keeps counting: k is the experiment's
//                 step index (steps taken since the experiment began), not the simulator's t / h.
//
// In a file (scenario files and the JSON record of a run, key "events"):
//   {"t": 8.0, "set": {"impedance.kt": 45, "impedance.dt": 20}}
//   {"step": 120000, "perturbation": {"anchor": [0.2, -0.1], "on": true}}
//   {"t": 12, "reset": true}
// t [s] is rounded to the nearest step of the initial sim.step; "step" gives k exactly. The
// events' times must lie within [0, sim.duration]; sim.step and sim.duration cannot be events.
// Records write "step" only (exact; t would be a second, rounded, source of k).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "implab/environment.h"
#include "implab/scenario.h"

namespace implab {

class Simulator;

struct Event {
  enum class Kind { kSet, kPerturbation, kReset };
  long step = 0;  // k, the experiment's step index at whose boundary it applies
  Kind kind = Kind::kSet;
  std::vector<std::pair<std::string, nlohmann::json>> set;  // kSet: dotted key → value, in order
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();         // kPerturbation: spring anchor [m]
  bool on = false;                                          // kPerturbation: spring active

  static Event assign(std::vector<std::pair<std::string, nlohmann::json>> values);
  static Event perturbation(const Perturbation& p);
  static Event reset();
};

// A scenario at t = 0 plus its events, sorted by step (stable: same-k events keep their order).
struct Experiment {
  Scenario scenario;
  std::vector<Event> events;
};

// ---- JSON ---------------------------------------------------------------------------------
// Validates a JSON "events" array against the experiment's initial scenario (t → k with its
// sim.step; times within [0, sim.duration]; keys known and changeable; values valid, each set
// leaving a valid scenario). Throws ScenarioError naming "events[i].field", the value and what is
// allowed. Returns the events sorted by step. A "step" index counts steps of indices_step, the
// sim.step of the file the events come from (0: initial's own); when initial's sim.step differs
// (the CLI's --step on a record), it becomes the same time on initial's grid, or is refused when
// that time is not on it.
std::vector<Event> eventsFromJson(const nlohmann::json& events, const Scenario& initial,
                                  double indices_step = 0.0);
nlohmann::ordered_json eventToJson(const Event& e);
nlohmann::ordered_json eventsToJson(const std::vector<Event>& events);

// A scenario file or a run's JSON record, with its events ("events", optional). The events are
// returned unvalidated as JSON (null when absent) so that a caller can change the scenario first
// (the CLI's --set, --duration, --step) and then validate them with eventsFromJson.
struct ExperimentSource {
  Scenario scenario;
  nlohmann::json events;           // null, or the "events" array as written
  nlohmann::json kept_runs;        // null, or a scenario file's "kept_runs" (kept_runs.h)
  std::optional<double> sample_s;  // a run's record: the row interval its CSV was written with
};
ExperimentSource experimentSourceFromJson(const nlohmann::json& j);
// A built-in name or a file path (as loadScenario); throws ScenarioError.
ExperimentSource loadExperimentSource(const std::string& name_or_path);
// The source's scenario and its events, validated; `origin` (the file's path) prefixes an error.
Experiment experimentFrom(const ExperimentSource& src, const std::string& origin);
Experiment loadExperiment(const std::string& name_or_path);

// ---- applying -----------------------------------------------------------------------------
// The scenario with a kSet event's values assigned (throws ScenarioError, names the key).
// Whether a key may change during a run (an event, a live change, a sweep cell loaded into the live
// run): every key but sim.step (events count its steps) and sim.duration (the run's length is the
// scenario's).
bool changeableDuringARun(std::string_view key);
Scenario applySet(const Scenario& sc, const Event& e);
// Applies one event to a running simulation (live change; throws ScenarioError, changing
// nothing, for a set that does not validate).
void applyEvent(Simulator& sim, const Event& e);
// The set event that turns `from` into `to` (every key whose value differs, in table order);
// empty `set` when they are equal. Name and description are not parameters.
Event diffEvent(const Scenario& from, const Scenario& to);

// Validates that a kSet event may be a live change: known keys, not sim.step / sim.duration.
// Throws ScenarioError naming the key.
void checkLiveKeys(const Event& e, const std::string& where);

}  // namespace implab
