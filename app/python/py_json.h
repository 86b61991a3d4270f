// Python objects to and from JSON: the one conversion the module uses for scenarios, parameter
// values and grid specs. Numbers keep their exact double value both ways.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace implab::python {

// dict (or any mapping) → object, list/tuple (or any sequence but str/bytes) → array, bool,
// int, float (NumPy scalars included), str, None. Anything else raises TypeError.
nlohmann::json toJson(pybind11::handle value);

// The reverse; objects become dicts in the JSON's key order.
pybind11::object fromJson(const nlohmann::json& j);
pybind11::object fromJson(const nlohmann::ordered_json& j);

}  // namespace implab::python
