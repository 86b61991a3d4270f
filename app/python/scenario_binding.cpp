// class Scenario: the scenario file's parameters, addressed by the CLI's dotted keys.
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "implab/scenario_io.h"
#include "py_json.h"

namespace py = pybind11;

namespace implab::python {

namespace {

constexpr const char* kScenarioDoc =
    R"doc(A scenario: every parameter of a run, the paper's values as defaults.

Scenario(source="paper")

source is a built-in name (see scenarios()), a path to a scenario JSON file (str or
os.PathLike), a dict in the scenario file's structure, or another Scenario (copied):

    >>> sc = Scenario("paper")
    >>> sc = Scenario("my-scenario.json")
    >>> sc = Scenario({"impedance": {"kt": 30, "dt": [20, 5]}, "wall.ke": 5000})

Keys not given keep the paper's values; unknown keys, values out of range and inconsistent
scenarios raise ScenarioError (a ValueError) with the CLI's message.

Parameters are read and written by the CLI's dotted keys (see parameters()):

    >>> sc.set("impedance.kt", 45)      # or sc["impedance.kt"] = 45
    >>> sc["wall.ke"]
    2000.0

A Scenario pickles (through its JSON), so it travels to worker processes.)doc";

Scenario fromText(const std::string& text) { return parseScenario(text, "pickled scenario"); }

}  // namespace

namespace {

// The one reading of what Python passes as a scenario or an experiment: a Scenario, a built-in
// name or a path (str), an os.PathLike, or a mapping in the scenario file's structure.
struct Source {
  std::optional<Scenario> scenario;
  std::optional<nlohmann::json> json;
  std::string name_or_path;
};

Source sourceOf(py::handle source) {
  if (py::isinstance<Scenario>(source)) return {py::cast<Scenario>(source), {}, {}};
  if (py::isinstance<py::str>(source)) return {{}, {}, py::cast<std::string>(source)};
  if (py::hasattr(source, "__fspath__")) {
    const std::string path = py::cast<std::string>(py::str(source.attr("__fspath__")()));
    // A path without '/' or ".json" would be taken for a built-in name.
    return {{}, {}, path.find('/') == std::string::npos ? "./" + path : path};
  }
  if (PyMapping_Check(source.ptr()) && py::hasattr(source, "keys")) return {{}, toJson(source), {}};
  throw py::type_error(
      "a scenario is a Scenario, a built-in name, a JSON file path or a dict, not " +
      std::string(Py_TYPE(source.ptr())->tp_name));
}

}  // namespace

// Events in a file or dict are refused here (a Scenario holds parameters only), by core's reader.
Scenario scenarioFrom(py::handle source) {
  Source s = sourceOf(source);
  if (s.scenario) return std::move(*s.scenario);
  if (s.json) return scenarioFromJson(*s.json);
  return loadScenario(s.name_or_path);
}

Experiment experimentFrom(py::handle source) {
  Source s = sourceOf(source);
  if (s.scenario) return {std::move(*s.scenario), {}};
  if (s.json) {
    const ExperimentSource src = experimentSourceFromJson(*s.json);
    return {src.scenario, eventsFromJson(src.events, src.scenario)};
  }
  return loadExperiment(s.name_or_path);
}

std::optional<double> recordSampleOf(py::handle source) {
  const Source s = sourceOf(source);
  if (s.scenario) return std::nullopt;
  if (s.json) return experimentSourceFromJson(*s.json).sample_s;
  return loadExperimentSource(s.name_or_path).sample_s;
}

void bindScenario(py::module_& m) {
  py::class_<Scenario> cls(m, "Scenario", kScenarioDoc);
  cls.def(py::init([](py::object source) { return scenarioFrom(source); }),
          py::arg("source") = "paper",
          "Scenario(source='paper'): from a built-in name, a JSON file path, a dict or a "
          "Scenario.");

  cls.def(
      "set",
      [](Scenario& sc, const std::string& key, py::handle value) {
        setParameter(sc, key, toJson(value));
      },
      py::arg("key"), py::arg("value"),
      R"doc(Sets one parameter by its dotted key, as the CLI's --set KEY=VALUE.

value is a number, a bool, a word ("box2d", "on"), [x, y] for a per-axis key (a number sets
both axes), or a list of [x, y] points. An unknown key, a wrong type or a value out of range
raises ScenarioError (a ValueError) and changes nothing. What no single key can say (the
sampled inner loop's stability, ...) is checked by validate(), and by run() and sweep().

    >>> sc.set("impedance.kt", 45)
    >>> sc.set("impedance.dt", [20, 5])
    >>> sc.set("sim.plant", "box2d"))doc");
  cls.def(
      "__setitem__",
      [](Scenario& sc, const std::string& key, py::handle value) {
        setParameter(sc, key, toJson(value));
      },
      py::arg("key"), py::arg("value"), "sc[key] = value: the same as sc.set(key, value).");
  cls.def(
      "__getitem__",
      [](const Scenario& sc, const std::string& key) {
        const ParamKey* k = findParameterKey(key);
        if (k) return fromJson(getParameter(sc, *k));
        const ParamKey unknown{key.c_str(), KeyType::kNumber, "", 0, 0, "", ""};
        return fromJson(getParameter(sc, unknown));  // raises the CLI's "unknown key" message
      },
      py::arg("key"),
      "sc[key]: a parameter's value by its dotted key, e.g. sc['wall.ke'] -> 2000.0 (per-axis "
      "keys give one number when both axes agree, else [x, y]). An unknown key raises "
      "ScenarioError.");
  cls.def(
      "__contains__",
      [](const Scenario&, const std::string& key) { return findParameterKey(key) != nullptr; },
      py::arg("key"), "key in sc: whether key is a parameter key.");
  cls.def(
      "keys",
      [](const Scenario&) {
        std::vector<std::string> keys;
        for (const auto& k : parameterKeys()) keys.emplace_back(k.key);
        return keys;
      },
      "The dotted parameter keys, in the table's order (the README's and `list`'s).");
  cls.def(
      "validate", [](const Scenario& sc) { validate(sc); },
      "Checks the whole scenario as a run does (each key's range, the trajectory's shape, the "
      "sampled inner loop's stability, the start within reach); raises ScenarioError.");
  cls.def(
      "to_dict", [](const Scenario& sc) { return fromJson(orderedScenarioJson(sc)); },
      "The scenario as a dict in the scenario file's structure (sections of parameters), every "
      "key present; Scenario(sc.to_dict()) == sc.");
  cls.def("to_json", &scenarioToText,
          "The scenario as the text of a scenario file (pretty JSON), loadable by the CLI's "
          "--scenario and by Scenario().");
  cls.def(
      "copy", [](const Scenario& sc) { return sc; }, "An independent copy.");
  cls.def(
      "__copy__", [](const Scenario& sc) { return sc; }, "copy.copy(sc): an independent copy.");
  cls.def(
      "__deepcopy__", [](const Scenario& sc, py::dict) { return sc; }, py::arg("memo"),
      "copy.deepcopy(sc): an independent copy.");
  cls.def(
      "__eq__",
      [](const Scenario& a, const Scenario& b) { return scenarioToText(a) == scenarioToText(b); },
      py::is_operator(), py::arg("other"),
      "a == b: the same name, description and every parameter (their scenario files are equal).");
  cls.def(
      "__repr__",
      [](const Scenario& sc) {
        const std::string described = describeAgainstBuiltin(sc);
        const auto quoted = [](const std::string& t) {
          return py::cast<std::string>(py::repr(py::str(t)));
        };
        if (described == sc.name) return "Scenario(" + quoted(sc.name) + ")";
        return "<Scenario " + quoted(described) + ">";  // changed: not the built-in any more
      },
      "Scenario('paper'), or <Scenario 'paper, impedance.kt = 33'> with up to three values that "
      "differ from the built-in scenario of that name; sc.to_json() shows every value.");
  cls.def_property(
      "name", [](const Scenario& sc) { return sc.name; },
      [](Scenario& sc, const std::string& v) { sc.name = v; }, "The scenario's name.");
  cls.def_property(
      "description", [](const Scenario& sc) { return sc.description; },
      [](Scenario& sc, const std::string& v) { sc.description = v; },
      "A line saying what the scenario is.");
  cls.def(py::pickle([](const Scenario& sc) { return scenarioToText(sc); }, &fromText));

  m.def(
      "scenarios",
      [] {
        py::dict out;
        for (const auto& b : builtinScenarios())
          out[py::str(b.name)] = builtinScenario(b.name).description;
        return out;
      },
      "The built-in scenarios, {name: description}, as the CLI's `list` shows them.");

  m.def(
      "parameters",
      [] {
        const Scenario def;
        py::list out;
        for (const auto& k : parameterKeys()) {
          py::dict d;
          d["key"] = k.key;
          d["default"] = fromJson(getParameter(def, k));
          d["unit"] = k.unit;
          d["allowed"] = describeRange(k);
          d["help"] = k.help;
          out.append(d);
        }
        return out;
      },
      R"doc(Every parameter key as the CLI's `list` shows it: a list of dicts with "key",
"default" (the paper's value), "unit", "allowed" (the range or the choices) and "help".)doc");
}

}  // namespace implab::python
