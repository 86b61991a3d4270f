#include "py_json.h"

#include <string>

namespace py = pybind11;

namespace implab::python {

namespace {

template <class Json>
py::object fromJsonImpl(const Json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.template get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.template get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.template get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.template get<double>());
    case nlohmann::json::value_t::string: return py::str(j.template get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : j) out.append(fromJsonImpl(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = fromJsonImpl(*it);
      return out;
    }
    default: throw py::type_error("a JSON value of an unsupported type");
  }
}

}  // namespace

nlohmann::json toJson(py::handle value) {
  PyObject* o = value.ptr();
  if (o == Py_None) return nullptr;
  if (PyBool_Check(o)) return o == Py_True;
  if (PyLong_Check(o)) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(o, &overflow);
    if (overflow == 0) return v;
    return py::cast<double>(value);  // beyond 64 bits: a number all the same
  }
  if (PyFloat_Check(o)) return PyFloat_AS_DOUBLE(o);
  if (PyUnicode_Check(o)) return py::cast<std::string>(value);
  if (PyBytes_Check(o) || PyByteArray_Check(o))
    throw py::type_error("bytes are not a parameter value; use str");
  if (PyMapping_Check(o) && py::hasattr(value, "keys")) {
    nlohmann::json out = nlohmann::json::object();
    for (auto item : py::dict(py::reinterpret_borrow<py::object>(value))) {
      if (!PyUnicode_Check(item.first.ptr()))
        throw py::type_error("scenario keys must be str, got " +
                             py::cast<std::string>(py::repr(item.first)));
      out[py::cast<std::string>(item.first)] = toJson(item.second);
    }
    return out;
  }
  // NumPy's bool_ is neither a Python bool nor an int; its type says what it is.
  const std::string type_name = Py_TYPE(o)->tp_name;
  if (type_name == "numpy.bool_" || type_name == "numpy.bool") return py::cast<bool>(value);
  if (py::hasattr(value, "ndim") && py::cast<int>(value.attr("ndim")) == 0)
    return toJson(value.attr("item")());  // a 0-d NumPy array holds one number
  if (PySequence_Check(o)) {
    nlohmann::json out = nlohmann::json::array();
    for (auto item : py::reinterpret_borrow<py::sequence>(value)) out.push_back(toJson(item));
    return out;
  }
  if (PyIndex_Check(o)) return toJson(py::reinterpret_steal<py::object>(PyNumber_Index(o)));
  if (PyNumber_Check(o) && py::hasattr(value, "__float__"))
    return py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(value)));
  throw py::type_error("cannot use a value of type " + type_name +
                       " as a parameter value (numbers, bool, str, lists and dicts are)");
}

py::object fromJson(const nlohmann::json& j) { return fromJsonImpl(j); }
py::object fromJson(const nlohmann::ordered_json& j) { return fromJsonImpl(j); }

}  // namespace implab::python
