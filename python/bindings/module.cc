// heli._heli: the extension module of the package heli (python/heli/__init__.py).
//
// Errors: heli.InputError (a subclass of heli.Error and ValueError) for the libraries'
// InputError, with the message of the command line (file, line, key) and, where the error
// has them, its parts as .location, .key_path and .detail; heli.NumericalError (heli.Error,
// RuntimeError) for NumericalError.
#include <glog/logging.h>

#include <string>

#include "python/bindings/bindings.h"
#include "runtime/common/errors.h"

namespace heli {
namespace python {
namespace {

// The exception types, created once with the module (never freed: the module lives as long
// as the interpreter).
PyObject* error_type = nullptr;
PyObject* input_error_type = nullptr;
PyObject* numerical_error_type = nullptr;

void RaiseInputError(const InputError& e) {
  py::object exception = py::reinterpret_borrow<py::object>(input_error_type)(e.what());
  exception.attr("location") = e.location().empty() ? py::object(py::none()) : py::object(py::str(e.location()));
  exception.attr("key_path") = e.key_path().empty() ? py::object(py::none()) : py::object(py::str(e.key_path()));
  exception.attr("detail") = e.detail().empty() ? py::object(py::none()) : py::object(py::str(e.detail()));
  PyErr_SetObject(input_error_type, exception.ptr());
}

PyObject* NewType(py::module_& m, const char* name, const char* doc, PyObject* bases) {
  const std::string qualified = std::string("heli.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.attr(name) = py::reinterpret_borrow<py::object>(type);
  return type;
}

void AddErrors(py::module_& m) {
  error_type = NewType(m, "Error", "An error of the heli toolchain.", PyExc_Exception);
  const py::tuple input_bases = py::make_tuple(py::handle(error_type), py::handle(PyExc_ValueError));
  input_error_type = NewType(m, "InputError",
                             "Something given is wrong (a file, a key, a value): the message names the file, the line "
                             "and the key, as the command line's (exit status 2).",
                             input_bases.ptr());
  const py::tuple numerical_bases = py::make_tuple(py::handle(error_type), py::handle(PyExc_RuntimeError));
  numerical_error_type = NewType(m, "NumericalError",
                                 "The numerics failed (no convergence, a non-finite value, a singular matrix), as "
                                 "the command line's exit status 3.",
                                 numerical_bases.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      RaiseInputError(e);
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical_error_type, e.what());
    }
  });
}

// Ceres logs through glog: as in the command line, nothing below FATAL and no log files
// (apps/heli/main.cc).  A host that initialised glog itself keeps its settings.
void SilenceSolverLogging() {
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_FATAL;
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("heli");
}

}  // namespace

void InitializeModule(py::module_& m) {
  m.doc() = "heli: nonlinear flight control toolchain for small unmanned helicopters (C++ core)";
  m.attr("__version__") = HELI_VERSION;
  SilenceSolverLogging();
  AddErrors(m);
  AddModelBindings(m);
  AddSimulationBindings(m);
  AddCampaignBindings(m);
  AddIdentificationBindings(m);
}

}  // namespace python
}  // namespace heli

PYBIND11_MODULE(_heli, m) { heli::python::InitializeModule(m); }
