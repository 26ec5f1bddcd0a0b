#include "python/src/python_values.hpp"

#include <cstdint>
#include <utility>

#include "python/src/errors.hpp"

namespace py = pybind11;

namespace clutchopt::python {

py::object ToPython(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null: return py::none();
    case Json::value_t::boolean: return py::bool_(value.get<bool>());
    case Json::value_t::number_integer: return py::int_(value.get<std::int64_t>());
    case Json::value_t::number_unsigned: return py::int_(value.get<std::uint64_t>());
    case Json::value_t::number_float: return py::float_(value.get<double>());
    case Json::value_t::string: return py::str(value.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list list;
      for (const auto& element : value) list.append(ToPython(element));
      return list;
    }
    case Json::value_t::object: {
      py::dict dict;
      for (auto it = value.begin(); it != value.end(); ++it) dict[py::str(it.key())] = ToPython(it.value());
      return dict;
    }
    default: return py::none();  // binary and discarded values: summaries hold none
  }
}

namespace {

void Insert(toml::array& array, const py::handle& value, const std::string& where);

/// Appends or inserts one Python value as a TOML node through `put`.
template <class Put>
void Convert(const py::handle& value, const std::string& where, Put&& put) {
  if (py::isinstance<py::bool_>(value)) {
    put(toml::value<bool>(value.cast<bool>()));
  } else if (py::isinstance<py::str>(value)) {
    put(toml::value<std::string>(value.cast<std::string>()));
  } else if (py::isinstance<py::dict>(value)) {
    put(ToToml(value.cast<py::dict>(), where));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    toml::array array;
    std::size_t index = 0;
    for (const auto& element : value) Insert(array, element, where + "[" + std::to_string(index++) + "]");
    put(std::move(array));
  } else if (PyLong_Check(value.ptr()) || (PyIndex_Check(value.ptr()) && !PyFloat_Check(value.ptr()))) {
    long long integer = 0;
    try {
      integer = py::int_(py::reinterpret_borrow<py::object>(value)).cast<long long>();
    } catch (const py::cast_error&) {
      ThrowInputError(where + ": " + py::repr(value).cast<std::string>() + " does not fit a 64-bit integer");
    }
    put(toml::value<std::int64_t>(integer));
  } else if (PyFloat_Check(value.ptr()) || PyNumber_Check(value.ptr())) {
    double number = 0.0;
    try {
      number = py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
    } catch (const py::error_already_set&) {
      ThrowInputError(where + ": " + py::repr(value).cast<std::string>() + " is not a number");
    }
    put(toml::value<double>(number));
  } else {
    ThrowInputError(where + ": " + py::repr(value).cast<std::string>() + " (" +
                    py::str(value.get_type().attr("__name__")).cast<std::string>() +
                    "); expected a number, a string, a bool, a list or a dict");
  }
}

void Insert(toml::array& array, const py::handle& value, const std::string& where) {
  Convert(value, where, [&](auto&& node) { array.push_back(std::forward<decltype(node)>(node)); });
}

}  // namespace

toml::table ToToml(const py::dict& dict, const std::string& where) {
  toml::table table;
  for (const auto& [key, value] : dict) {
    if (!py::isinstance<py::str>(key))
      ThrowInputError(where + ": key " + py::repr(key).cast<std::string>() + " is not a string");
    const std::string name = key.cast<std::string>();
    Convert(value, where + "." + name, [&](auto&& node) { table.insert_or_assign(name, std::forward<decltype(node)>(node)); });
  }
  return table;
}

}  // namespace clutchopt::python
