#include "implab/event.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "implab/run.h"
#include "implab/scenario_io.h"
#include "implab/simulator.h"

namespace implab {

namespace {

constexpr double kAnchorLimit = 10.0;  // [m], as the wall's position

std::string tenDigits(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// "events[0].t = 9 s is outside the run", "events[0].set.k is not a parameter key", but
// "events[0]: needs exactly one of ...".
[[noreturn]] void refuseEvent(const std::string& field, const std::string& message) {
  const bool phrase = message.rfind("= ", 0) == 0 || message.rfind("is ", 0) == 0;
  throw ScenarioError(field, field + (phrase ? " " : ": ") + message);
}

long stepOf(const nlohmann::json& j, const std::string& where, const Scenario& sc, long last,
            double indices_step) {
  const bool has_t = j.contains("t"), has_step = j.contains("step");
  if (has_t == has_step)
    refuseEvent(where,
                "give the event's time as \"t\" (seconds) or \"step\" (a step index), one of them");
  long k = 0;
  if (has_t) {
    const nlohmann::json& t = j["t"];
    if (!t.is_number() || !std::isfinite(t.get<double>()))
      refuseEvent(where + ".t", "= " + t.dump() + " is not a number of seconds");
    const double ts = t.get<double>();
    if (ts < 0.0 || ts > sc.sim.duration)
      refuseEvent(where + ".t", "= " + tenDigits(ts) +
                                    " s is outside the run: allowed 0 to sim.duration = " +
                                    tenDigits(sc.sim.duration) + " s");
    k = std::lround(ts / sc.sim.step);
  } else {
    const nlohmann::json& s = j["step"];
    if (!s.is_number_integer())
      refuseEvent(where + ".step", "= " + s.dump() + " is not a whole step index");
    long long v = s.get<long long>();
    if (v >= 0 && indices_step != sc.sim.step) {
      // An index of the file's own step (a record replayed with another --step): the same time
      // on the new grid, which it must fall on, to a millionth of a step (and the rounding of
      // the product, a few ulps of it).
      const double at = double(v) * indices_step / sc.sim.step;
      const std::string file_time =
          " counts steps of the file's sim.step = " + tenDigits(indices_step) +
          " s: t = " + tenDigits(double(v) * indices_step) + " s";
      if (!(at <= double(last) + 0.5))
        refuseEvent(where + ".step",
                    "= " + s.dump() + file_time +
                        ", which is outside the run: allowed 0 to sim.duration = " +
                        tenDigits(sc.sim.duration) + " s");
      const double whole = std::round(at);
      if (!(std::abs(at - whole) <= 1e-6 + 8 * std::numeric_limits<double>::epsilon() * whole))
        refuseEvent(where + ".step", "= " + s.dump() + file_time +
                                         ", which is not a whole number of steps of sim.step = " +
                                         tenDigits(sc.sim.step) +
                                         " s; choose a step that divides it");
      v = static_cast<long long>(whole);
    }
    if (v < 0 || v > last)
      refuseEvent(where + ".step", "= " + s.dump() + " is outside the run: allowed 0 to " +
                                       std::to_string(last) + " (sim.duration / sim.step)");
    k = static_cast<long>(v);
  }
  return std::min(k, last);
}

Event perturbationOf(const nlohmann::json& p, const std::string& where) {
  if (!p.is_object())
    refuseEvent(where, "must be an object {\"anchor\": [x, y], \"on\": true|false}");
  Event e;
  e.kind = Event::Kind::kPerturbation;
  for (auto it = p.begin(); it != p.end(); ++it)
    if (it.key() != "anchor" && it.key() != "on")
      refuseEvent(where + "." + it.key(), "is not a perturbation key: allowed anchor, on");
  if (!p.contains("on") || !p["on"].is_boolean())
    refuseEvent(where + ".on", "must be true or false");
  e.on = p["on"].get<bool>();
  if (p.contains("anchor")) {
    const nlohmann::json& a = p["anchor"];
    bool ok = a.is_array() && a.size() == 2 && a[0].is_number() && a[1].is_number();
    for (int i = 0; ok && i < 2; ++i) {
      const double v = a[i].get<double>();
      ok = std::isfinite(v) && std::abs(v) <= kAnchorLimit;
      e.anchor(i) = v;
    }
    if (!ok) refuseEvent(where + ".anchor", "= " + a.dump() + " must be [x, y], each -10 to 10 m");
  } else if (e.on) {
    refuseEvent(where + ".anchor", "is needed when the perturbation is on ([x, y] in m)");
  }
  return e;
}

}  // namespace

Event Event::assign(std::vector<std::pair<std::string, nlohmann::json>> values) {
  Event e;
  e.kind = Kind::kSet;
  e.set = std::move(values);
  return e;
}

Event Event::perturbation(const Perturbation& p) {
  Event e;
  e.kind = Kind::kPerturbation;
  e.anchor = p.anchor;
  e.on = p.active;
  return e;
}

Event Event::reset() {
  Event e;
  e.kind = Kind::kReset;
  return e;
}

void checkLiveKeys(const Event& e, const std::string& where) {
  for (const auto& [key, value] : e.set) {
    if (!findParameterKey(key)) {
      const std::string best = closestParameterKey(key);
      refuseEvent(where + "." + key, "is not a parameter key (" +
                                         (best.empty() ? "" : "did you mean '" + best + "'? ") +
                                         "see `impedance-lab-cli list`)");
    }
    if (!changeableDuringARun(key))
      refuseEvent(
          where + "." + key,
          "cannot change during a run: events count steps of the initial sim.step, and the run's "
          "length is the scenario's");
  }
}

bool changeableDuringARun(std::string_view key) {
  return key != "sim.step" && key != "sim.duration";
}

Scenario applySet(const Scenario& sc, const Event& e) {
  Scenario out = sc;
  for (const auto& [key, value] : e.set) setParameter(out, key, value);
  return out;
}

std::vector<Event> eventsFromJson(const nlohmann::json& events, const Scenario& initial,
                                  double indices_step) {
  if (!(indices_step > 0.0)) indices_step = initial.sim.step;
  std::vector<Event> out;
  if (events.is_null()) return out;
  if (!events.is_array())
    refuseEvent("events", "must be a list of events [{\"t\": ..., \"set\": {...}}]");
  const long last = stepCount(initial.sim.duration, initial.sim.step);
  for (size_t i = 0; i < events.size(); ++i) {
    const std::string where = "events[" + std::to_string(i) + "]";
    const nlohmann::json& j = events[i];
    if (!j.is_object()) refuseEvent(where, "must be an object such as {\"t\": 8, \"set\": {...}}");
    int kinds = 0;
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k == "set" || k == "perturbation" || k == "reset")
        ++kinds;
      else if (k != "t" && k != "step")
        refuseEvent(where + "." + k,
                    "is not an event key: allowed t or step, and one of set, "
                    "perturbation, reset");
    }
    if (kinds != 1) refuseEvent(where, "needs exactly one of \"set\", \"perturbation\", \"reset\"");
    const long k = stepOf(j, where, initial, last, indices_step);
    Event e;
    if (j.contains("set")) {
      const nlohmann::json& s = j["set"];
      if (!s.is_object() || s.empty())
        refuseEvent(where + ".set", "must be an object of parameters {\"impedance.kt\": 45, ...}");
      std::vector<std::pair<std::string, nlohmann::json>> values;
      for (auto it = s.begin(); it != s.end(); ++it) {
        if (it->is_object()) {  // {"impedance": {"kt": 45}}, as in a scenario file
          for (auto in = it->begin(); in != it->end(); ++in)
            values.emplace_back(it.key() + "." + in.key(), *in);
        } else {
          values.emplace_back(it.key(), *it);
        }
      }
      e = Event::assign(std::move(values));
      checkLiveKeys(e, where + ".set");
    } else if (j.contains("perturbation")) {
      e = perturbationOf(j["perturbation"], where + ".perturbation");
    } else {
      if (!j["reset"].is_boolean() || !j["reset"].get<bool>())
        refuseEvent(where + ".reset", "must be true");
      e = Event::reset();
    }
    e.step = k;
    out.push_back(std::move(e));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Event& a, const Event& b) { return a.step < b.step; });
  // Values: each set applied in order must leave a valid scenario, as it will on the run.
  Scenario sc = initial;
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i].kind != Event::Kind::kSet) continue;
    try {
      sc = applySet(sc, out[i]);
      validate(sc);
    } catch (const ScenarioError& err) {
      std::ostringstream os;
      os << "the event at step " << out[i].step
         << " (t = " << tenDigits(out[i].step * initial.sim.step)
         << " s) is refused: " << err.what();
      throw ScenarioError("events." + err.field(), os.str());
    }
  }
  return out;
}

nlohmann::ordered_json eventToJson(const Event& e) {
  nlohmann::ordered_json j;
  j["step"] = e.step;
  switch (e.kind) {
    case Event::Kind::kSet: {
      nlohmann::ordered_json s = nlohmann::ordered_json::object();
      for (const auto& [key, value] : e.set) s[key] = nlohmann::ordered_json::parse(value.dump());
      j["set"] = s;
      break;
    }
    case Event::Kind::kPerturbation:
      j["perturbation"] = {{"anchor", {e.anchor(0), e.anchor(1)}}, {"on", e.on}};
      break;
    case Event::Kind::kReset: j["reset"] = true; break;
  }
  return j;
}

nlohmann::ordered_json eventsToJson(const std::vector<Event>& events) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const Event& e : events) a.push_back(eventToJson(e));
  return a;
}

ExperimentSource experimentSourceFromJson(const nlohmann::json& in) {
  if (!in.is_object()) throw ScenarioError("", "a scenario must be a JSON object");
  ExperimentSource src;
  // A run's record: {"scenario": ..., "events": [...], "run": ...}; a scenario file: the events
  // beside the parameters.
  if (in.contains("scenario") && in.contains("run")) {
    src.scenario = scenarioFromJson(in["scenario"]);
    if (in.contains("events")) src.events = in["events"];
    const nlohmann::json& run = in["run"];
    if (run.is_object() && run.contains("sample_s") && run["sample_s"].is_number())
      src.sample_s = run["sample_s"].get<double>();
    return src;
  }
  nlohmann::json params = in;
  if (params.contains("events")) {
    src.events = params["events"];
    params.erase("events");
  }
  if (params.contains("kept_runs")) src.kept_runs = params["kept_runs"];
  src.scenario = scenarioFromJson(params);
  return src;
}

ExperimentSource loadExperimentSource(const std::string& name_or_path) {
  if (isScenarioName(name_or_path))
    return {builtinScenario(name_or_path), nullptr, nullptr, std::nullopt};
  const std::string text = readInputFile(name_or_path, "scenario file");
  const nlohmann::json j = parseScenarioJson(text, name_or_path);
  try {
    return experimentSourceFromJson(j);
  } catch (const ScenarioError& e) {
    throw ScenarioError(e.field(), name_or_path + ": " + e.what());
  }
}

Experiment experimentFrom(const ExperimentSource& src, const std::string& origin) {
  try {
    return {src.scenario, eventsFromJson(src.events, src.scenario)};
  } catch (const ScenarioError& e) {
    throw ScenarioError(e.field(), origin + ": " + e.what());
  }
}

Experiment loadExperiment(const std::string& name_or_path) {
  return experimentFrom(loadExperimentSource(name_or_path), name_or_path);
}

void applyEvent(Simulator& sim, const Event& e) {
  switch (e.kind) {
    case Event::Kind::kSet: sim.setScenario(applySet(sim.scenario(), e)); break;
    case Event::Kind::kPerturbation: {
      Perturbation p;
      p.active = e.on;
      p.anchor = e.anchor;
      sim.setPerturbation(p);
      break;
    }
    case Event::Kind::kReset: sim.reset(); break;
  }
}

Event diffEvent(const Scenario& from, const Scenario& to) {
  std::vector<std::pair<std::string, nlohmann::json>> values;
  for (const ParamKey& k : parameterKeys()) {
    nlohmann::json a = getParameter(from, k), b = getParameter(to, k);
    if (a != b) values.emplace_back(k.key, std::move(b));
  }
  return Event::assign(std::move(values));
}

}  // namespace implab
