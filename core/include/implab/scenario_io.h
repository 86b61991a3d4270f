// Scenario files (JSON) and the built-in scenarios.
//
// A file is an object whose keys are sections with parameters ({"impedance": {"kt": 90}}) or
// dotted keys ({"impedance.kt": 90}), plus optional "name" and "description". Keys that are not
// set keep the paper's values. Unknown keys are errors. A run's JSON sidecar (with "scenario" and
// "run") is accepted too, so a run can be reproduced from its output.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "implab/scenario.h"

namespace implab {

Scenario scenarioFromJson(const nlohmann::json& j);
// The JSON of a scenario file or record, for every reader of one; throws ScenarioError "<origin>:
// not valid JSON: ..." or, for a key given twice in one object, naming it.
nlohmann::json parseScenarioJson(const std::string& text, const std::string& origin);
Scenario parseScenario(const std::string& text, const std::string& origin);
nlohmann::json scenarioToJson(const Scenario& sc);
nlohmann::ordered_json orderedScenarioJson(const Scenario& sc);  // keys in table order
std::string scenarioToText(const Scenario& sc);                  // pretty JSON, newline-terminated

// An input file opened for reading (binary); throws ScenarioError(field, "cannot read <what>
// '<path>': <the system's reason>") when it is a directory or cannot be opened (what: "scenario
// file", "reference", "shard"). The one place that opens a file the user names as input.
std::ifstream openInputFile(const std::string& path, const std::string& what,
                            const std::string& field = "");
// The whole of an input file as text, opened by openInputFile; the same error when a read fails.
std::string readInputFile(const std::string& path, const std::string& what,
                          const std::string& field = "");

// Reads a file; throws ScenarioError with the path on I/O or parse failure.
Scenario loadScenarioFile(const std::string& path);

struct BuiltinScenario {
  const char* name;
  const char* json;  // the text of resources/scenarios/<name>.json, embedded at build time
};
const std::vector<BuiltinScenario>& builtinScenarios();
bool isBuiltinScenario(const std::string& name);
Scenario builtinScenario(const std::string& name);  // throws ScenarioError for unknown names
// "paper" or "paper, impedance.dt = 30, wall.ke = 5000": sc's name and, when it is a built-in's,
// the keys whose values differ from it (at most `most`, then "and N more"), leaving out `skip`'s.
// What a figure's title or a Python repr says of a scenario.
std::string describeAgainstBuiltin(const Scenario& sc, const std::vector<std::string>& skip = {},
                                   int most = 3);
// Whether a --scenario argument is a name (a built-in one, or one to report as unknown) rather
// than a file path: a built-in name, or neither a '/' nor ".json" in it.
bool isScenarioName(const std::string& name_or_path);
// A built-in name, or else a file path.
Scenario loadScenario(const std::string& name_or_path);

}  // namespace implab
