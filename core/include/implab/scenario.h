// A scenario: every parameter of a run, the paper's values as defaults (core/MODEL.md).
//
// Parameters are addressed by dotted keys (arm.l1, impedance.kt, ...), the same in scenario files
// and on the command line. The table of keys (parameterKeys()) is the one place that knows each
// key's unit, allowed range and field; validation, JSON I/O, --set and `list` all read it.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "implab/arm_model.h"
#include "implab/computed_torque.h"
#include "implab/impedance_filter.h"
#include "implab/live_policy.h"
#include "implab/plant.h"
#include "implab/trajectory.h"
#include "implab/wall.h"

namespace implab {

struct SimParams {
  double step = 1e-4;                      // fixed step h [s]
  double duration = 15.0;                  // run length [s]
  PlantKind plant = PlantKind::kAnalytic;  // which plant integrates the arm
};

struct Scenario {
  std::string name = "paper";
  std::string description;
  ArmParams arm;
  ControlGains control;
  ImpedanceParams impedance;
  WallParams wall;
  TrajectoryParams trajectory;
  SimParams sim;
  LiveParams live;  // how live changes reach their new values (live_policy.h)
};

// Bad input: names the key (field), the value and what is allowed.
class ScenarioError : public std::invalid_argument {
 public:
  ScenarioError(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

enum class KeyType {
  kNumber,  // a finite number in [min, max]
  kAxes,    // per-axis (X, Y): a number for both, or [x, y]; each in [min, max]
  kBool,    // true/false (on/off accepted on the command line)
  kChoice,  // one of `choices`, '|'-separated
  kPoints,  // a list of [x, y] points, each coordinate in [min, max]
};

struct ParamKey {
  const char* key;
  KeyType type;
  const char* unit;
  double min, max;
  const char* choices;
  const char* help;
};

const std::vector<ParamKey>& parameterKeys();
const ParamKey* findParameterKey(std::string_view key);
// The key nearest to a mistyped one (case ignored, at most 3 edits away), or "".
std::string closestParameterKey(std::string_view key);
// s with its ASCII letters in lower case: keys, words and column names compare without case.
std::string lowerAscii(std::string_view s);

// Reads and writes one parameter as JSON. set throws ScenarioError (wrong type, out of range,
// unknown key) and leaves the scenario unchanged when it does.
nlohmann::json getParameter(const Scenario& sc, const ParamKey& key);
void setParameter(Scenario& sc, std::string_view key, const nlohmann::json& value);

// A value as typed on the command line (--set's VALUE, a --grid list's item): JSON when it parses
// as JSON; nan and inf, alone or as elements of a list, as the numbers they name (JSON has no
// words for them); text otherwise, for the key to take (box2d, on) or refuse.
nlohmann::json commandLineValue(std::string_view text);
// "key=value" as on the command line, the value read by commandLineValue.
void applyOverride(Scenario& sc, std::string_view assignment);

// Every check in one place: each key's range, then what no single key can say (the trajectory's
// shape, the sampled inner loop's stability, the initial target within reach). Throws
// ScenarioError.
void validate(const Scenario& sc);

// Which plant runs, for status lines: "analytic", "box2d" or "box2d (rigid wall)".
std::string plantDescription(const Scenario& sc);

// The allowed-range phrase of a key, e.g. "0.001 to 1000 kg".
std::string describeRange(const ParamKey& key);

}  // namespace implab
