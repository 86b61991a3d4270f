// Kept runs in a scenario file: parsing, validation and writing.
#include "implab/kept_runs.h"

#include "implab/scenario_io.h"

namespace implab {

namespace {

[[noreturn]] void refuseKept(const std::string& field, const std::string& what) {
  throw ScenarioError(field, field + " " + what);
}

KeptRunSpec keptRunFromJson(const nlohmann::json& j, const Scenario& base,
                            const std::string& where) {
  if (!j.is_object())
    refuseKept(where,
               "must be an object such as {\"name\": \"Kt=45\", \"set\": {\"impedance.kt\": 45}}");
  KeptRunSpec run;
  run.experiment.scenario = base;
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "name" && it.key() != "set" && it.key() != "events")
      refuseKept(where + "." + it.key(), "is not a kept-run key: allowed name, set, events");
  if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty())
    refuseKept(where + ".name",
               "must be a non-empty string, got " +
                   (j.contains("name") ? j["name"].dump() : std::string("nothing")));
  run.name = j["name"].get<std::string>();
  if (j.contains("set")) {
    const nlohmann::json& set = j["set"];
    if (!set.is_object())
      refuseKept(where + ".set",
                 "must be an object of parameters {\"impedance.kt\": 45}, got " + set.dump());
    for (auto it = set.begin(); it != set.end(); ++it) {
      try {
        setParameter(run.experiment.scenario, it.key(), *it);
      } catch (const ScenarioError& e) {
        throw ScenarioError(where + ".set." + it.key(), where + ".set: " + e.what());
      }
    }
  }
  try {
    validate(run.experiment.scenario);
    run.experiment.events = eventsFromJson(j.contains("events") ? j["events"] : nlohmann::json(),
                                           run.experiment.scenario);
  } catch (const ScenarioError& e) {
    throw ScenarioError(where + "." + e.field(), where + ": " + e.what());
  }
  return run;
}

}  // namespace

std::vector<KeptRunSpec> keptRunsFromJson(const nlohmann::json& kept, const Scenario& base) {
  std::vector<KeptRunSpec> out;
  if (kept.is_null()) return out;
  if (!kept.is_array())
    refuseKept("kept_runs",
               "must be a list of kept runs [{\"name\": ..., \"set\": {...}}], got " + kept.dump());
  for (size_t i = 0; i < kept.size(); ++i)
    out.push_back(keptRunFromJson(kept[i], base, "kept_runs[" + std::to_string(i) + "]"));
  return out;
}

nlohmann::ordered_json keptRunToJson(const KeptRunSpec& run, const Scenario& base) {
  nlohmann::ordered_json j;
  j["name"] = run.name;
  nlohmann::ordered_json set = nlohmann::ordered_json::object();
  for (const auto& [key, value] : diffEvent(base, run.experiment.scenario).set)
    set[key] = nlohmann::ordered_json::parse(value.dump());
  j["set"] = set;
  if (!run.experiment.events.empty()) j["events"] = eventsToJson(run.experiment.events);
  return j;
}

ExperimentFile loadExperimentFile(const std::string& name_or_path) {
  const ExperimentSource src = loadExperimentSource(name_or_path);  // one read, validated
  ExperimentFile file{experimentFrom(src, name_or_path), {}};
  try {
    file.kept = keptRunsFromJson(src.kept_runs, src.scenario);
  } catch (const ScenarioError& e) {
    throw ScenarioError(e.field(), name_or_path + ": " + e.what());
  }
  return file;
}

}  // namespace implab
