#include "implab/scenario_io.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "implab/event.h"
#include "implab/kept_runs.h"

namespace implab {

namespace {

// Flattens {"a": {"b": 1}, "c.d": 2} into {"a.b": 1, "c.d": 2}, in file order of appearance.
void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::json>>* out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      flatten(*it, key, out);
    else
      out->emplace_back(key, *it);
  }
}

std::string sectionOf(const std::string& key) { return key.substr(0, key.find('.')); }

}  // namespace

Scenario scenarioFromJson(const nlohmann::json& in) {
  if (!in.is_object()) throw ScenarioError("", "a scenario must be a JSON object");
  // A run's sidecar holds the scenario under "scenario". Its events, or a scenario file's, are an
  // experiment's, which a scenario alone cannot hold: refused rather than dropped or called an
  // unknown key (experimentSourceFromJson reads both). An empty list is no event.
  const bool record = in.contains("scenario") && in.contains("run");
  if (in.contains("events") && !(in["events"].is_array() && in["events"].empty())) {
    const std::string n =
        in["events"].is_array() ? std::to_string(in["events"].size()) + " event(s)" : "events";
    throw ScenarioError("events", std::string(record ? "this run record" : "this scenario") +
                                      " replays " + n +
                                      ", which a scenario's parameters alone leave out: replay "
                                      "it with `run`, or delete its \"events\"");
  }
  const nlohmann::json& j = record ? in["scenario"] : in;
  Scenario sc;
  std::vector<std::pair<std::string, nlohmann::json>> values;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "kept_runs") continue;          // checked below, against the scenario
    if (!record && it.key() == "events") continue;  // an empty list, above
    if (it.key() == "name" || it.key() == "description") {
      if (!it->is_string()) throw ScenarioError(it.key(), it.key() + " must be a string");
      (it.key() == "name" ? sc.name : sc.description) = it->get<std::string>();
    } else if (it->is_object()) {
      flatten(*it, it.key(), &values);
    } else {
      values.emplace_back(it.key(), *it);
    }
  }
  // The same key nested and dotted ({"impedance": {"kt": 45}, "impedance.kt": 30}): refused too.
  for (size_t i = 0; i < values.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (values[k].first == values[i].first)
        throw ScenarioError(values[i].first, values[i].first +
                                                 " is given twice (nested and dotted, or twice "
                                                 "dotted): keep one of them");
  for (const auto& [key, value] : values) setParameter(sc, key, value);
  validate(sc);
  // The desktop program's kept runs: ignored here, but a malformed list is refused.
  if (j.contains("kept_runs")) keptRunsFromJson(j["kept_runs"], sc);
  return sc;
}

nlohmann::json parseScenarioJson(const std::string& text, const std::string& origin) {
  // A key given twice in one object would silently take the last value (JSON leaves it open):
  // refused, as a typo or a pasted block usually is, and named by its path (kept_runs[1].set.x).
  struct Level {
    bool array = false;
    long index = -1;             // an array's current element
    std::string key;             // an object's current key
    std::set<std::string> keys;  // an object's keys so far
  };
  std::vector<Level> open;
  auto element = [&] {  // a value or a container starts: the next element of an enclosing array
    if (!open.empty() && open.back().array) ++open.back().index;
  };
  auto pathTo = [&](const std::string& key) {
    std::string out;
    for (size_t i = 0; i + 1 < open.size(); ++i) {
      if (open[i].array) {
        out.append("[").append(std::to_string(open[i].index)).append("]");
      } else {
        if (!out.empty()) out.append(".");
        out.append(open[i].key);
      }
    }
    if (!out.empty()) out.append(".");
    return out.append(key);
  };
  const nlohmann::json::parser_callback_t once = [&](int, nlohmann::json::parse_event_t event,
                                                     nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start: element(), open.push_back({false, -1, {}, {}}); break;
      case E::array_start: element(), open.push_back({true, -1, {}, {}}); break;
      case E::object_end:
      case E::array_end: open.pop_back(); break;
      case E::value: element(); break;
      case E::key: {
        Level& l = open.back();
        l.key = parsed.get<std::string>();
        if (!l.keys.insert(l.key).second) {
          const std::string path = pathTo(l.key);
          throw ScenarioError(
              path, origin + ": " + path + " is given twice in one object: keep one of them");
        }
        break;
      }
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, once);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for numbers beyond double (found by fuzzing).
    throw ScenarioError("", origin + ": not valid JSON: " + e.what());
  }
}

Scenario parseScenario(const std::string& text, const std::string& origin) {
  const nlohmann::json j = parseScenarioJson(text, origin);
  try {
    return scenarioFromJson(j);
  } catch (const ScenarioError& e) {
    throw ScenarioError(e.field(), origin + ": " + e.what());
  }
}

// ordered_json keeps the table's order, so saved files read like the README's table.
nlohmann::ordered_json orderedScenarioJson(const Scenario& sc) {
  nlohmann::ordered_json out;
  out["name"] = sc.name;
  if (!sc.description.empty()) out["description"] = sc.description;
  for (const auto& k : parameterKeys()) {
    const std::string key = k.key;
    const std::string section = sectionOf(key);
    out[section][key.substr(section.size() + 1)] = getParameter(sc, k);
  }
  return out;
}

nlohmann::json scenarioToJson(const Scenario& sc) {
  return nlohmann::json::parse(orderedScenarioJson(sc).dump());
}

std::string scenarioToText(const Scenario& sc) { return orderedScenarioJson(sc).dump(2) + "\n"; }

namespace {
[[noreturn]] void refuseInput(const std::string& path, const std::string& what,
                              const std::string& field, const std::string& why) {
  throw ScenarioError(field, "cannot read " + what + " '" + path + "': " + why);
}
}  // namespace

std::ifstream openInputFile(const std::string& path, const std::string& what,
                            const std::string& field) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) refuseInput(path, what, field, "it is a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) refuseInput(path, what, field, errno ? std::strerror(errno) : "it cannot be opened");
  return in;
}

std::string readInputFile(const std::string& path, const std::string& what,
                          const std::string& field) {
  std::ifstream in = openInputFile(path, what, field);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) refuseInput(path, what, field, "a read failed");
  return text.str();
}

Scenario loadScenarioFile(const std::string& path) {
  return parseScenario(readInputFile(path, "scenario file"), path);
}

bool isBuiltinScenario(const std::string& name) {
  for (const auto& b : builtinScenarios())
    if (name == b.name) return true;
  return false;
}

Scenario builtinScenario(const std::string& name) {
  for (const auto& b : builtinScenarios())
    if (name == b.name) return parseScenario(b.json, "built-in scenario " + name);
  std::string names;
  for (const auto& b : builtinScenarios()) names += std::string(names.empty() ? "" : ", ") + b.name;
  throw ScenarioError("scenario", "unknown scenario '" + name + "': built-in ones are " + names +
                                      ", or give a .json file");
}

std::string describeAgainstBuiltin(const Scenario& sc, const std::vector<std::string>& skip,
                                   int most) {
  std::string text = sc.name;
  if (!isBuiltinScenario(sc.name)) return text;
  int shown = 0, more = 0;
  for (const auto& [key, value] : diffEvent(builtinScenario(sc.name), sc).set) {
    if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
    if (shown == most) {
      ++more;
      continue;
    }
    text += ", " + key + " = " + (value.is_string() ? value.get<std::string>() : value.dump());
    ++shown;
  }
  if (more > 0) text += " and " + std::to_string(more) + " more";
  return text;
}

bool isScenarioName(const std::string& name_or_path) {
  return isBuiltinScenario(name_or_path) || (name_or_path.find('/') == std::string::npos &&
                                             name_or_path.find(".json") == std::string::npos);
}

Scenario loadScenario(const std::string& name_or_path) {
  // A name that is not built in is reported as an unknown name, with the built-in ones.
  if (isScenarioName(name_or_path)) return builtinScenario(name_or_path);
  return loadScenarioFile(name_or_path);
}

}  // namespace implab
