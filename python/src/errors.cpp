#include "python/src/errors.hpp"

#include <stdexcept>
#include <string>

#include "fit/force_travel_data.hpp"
#include "studies/io/input_error.hpp"

namespace py = pybind11;

namespace clutchopt::python {

void ThrowInputError(const std::string& message) { throw InputError(message); }

void RegisterErrors(py::module_& module) {
  // static: the exception object outlives the translator that refers to it.
  static py::exception<InputError> input_error(module, "InputError", PyExc_ValueError);
  input_error.doc() = "Bad input: the message names the file or argument, the field and the allowed range, as the CLI's.";
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const fit::DataError& e) {
      input_error(e.what());
    } catch (const std::domain_error& e) {  // the model refuses a point (e.g. a force it never reaches)
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace clutchopt::python
