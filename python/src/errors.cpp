// riskplan's exceptions as Python exceptions with the same messages: riskplan.Error (base),
// riskplan.InputError (also a ValueError), riskplan.FileError (also an OSError) and
// riskplan.ResourceError (also a MemoryError).

#include "bindings.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/memory_budget.hpp"

namespace riskplan::python {
namespace {

// New exception classes, owned by the module (module attributes keep them alive).
PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_file_error = nullptr;
PyObject* g_resource_error = nullptr;

PyObject* new_exception(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("riskplan.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!type)
    throw py::error_already_set();
  m.attr(name) = py::reinterpret_borrow<py::object>(type);
  return type;
}

}  // namespace

void bind_errors(py::module_& m) {
  g_error = new_exception(m, "Error", PyExc_Exception,
                          "Base of every riskplan error; the message names the file, key or "
                          "value that is wrong (as mission-planner prints it).");
  const auto two = [](PyObject* a, PyObject* b) {
    return py::make_tuple(py::handle(a), py::handle(b));
  };
  py::tuple input_bases = two(g_error, PyExc_ValueError);
  g_input_error = new_exception(m, "InputError", input_bases.ptr(),
                                "A value out of its domain (NaN, a negative speed, an unknown "
                                "name, a trajectory off the map); also a ValueError.");
  py::tuple file_bases = two(g_error, PyExc_OSError);
  g_file_error = new_exception(m, "FileError", file_bases.ptr(),
                               "A file that cannot be read, written or parsed; the message starts "
                               "with its path. Also an OSError.");
  py::tuple resource_bases = two(g_error, PyExc_MemoryError);
  g_resource_error = new_exception(m, "ResourceError", resource_bases.ptr(),
                                   "Work that would not fit in the memory budget; also a "
                                   "MemoryError.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p)
        std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(g_input_error, e.what());
    } catch (const FileError& e) {
      PyErr_SetString(g_file_error, e.what());
    } catch (const ResourceError& e) {
      PyErr_SetString(g_resource_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });
}

}  // namespace riskplan::python
