// The C++ side of the Python module `heli` (docs/python.md): pybind11 bindings of the
// libraries, one file per library they drive, and the few conversions they share.  A thin
// layer: every result is computed by the libraries, as the command line computes it; the
// bindings convert arguments and results, release the GIL while the libraries work, and
// turn InputError and NumericalError into heli.InputError and heli.NumericalError.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "runtime/common/log_row.h"

namespace heli {
namespace python {

namespace py = pybind11;

// heli._heli: the model (parameter sets, f, Jacobians, trim, modes), scenarios and flights,
// campaigns, flight logs and identification.
void AddModelBindings(py::module_& m);
void AddSimulationBindings(py::module_& m);
void AddCampaignBindings(py::module_& m);
void AddIdentificationBindings(py::module_& m);

// A JSON document as Python objects (dict, list, str, int, float, bool, None), in the key
// order it is written in; a number that is not finite becomes None, as the JSON text has it.
py::object JsonToPython(const nlohmann::ordered_json& json);

// Named columns with their units, for heli.Table: (names, units, values) with values a
// float64 array of shape (columns, rows) copied from `row_major` (rows x columns).
py::tuple ColumnTable(const std::vector<LogChannel>& columns, const std::vector<double>& row_major);

// A float64 array of `values` with `shape`, copied.
py::array_t<double> Array(const double* values, const std::vector<py::ssize_t>& shape);
py::array_t<double> Array(const std::vector<double>& values);

// "KEY=VALUE" overrides from Python: a list of such strings, or a dict whose values are
// written as YAML (strings as they are, anything else as JSON: numbers, true/false, lists).
std::vector<std::string> Overrides(const py::object& set);

// The range a number given to a command must be in, as the command line's validators check
// it (apps/heli/identification/cli_support.h): the message names the command line's option.
struct NumberCheck {
  enum class Kind { kAny, kPositive, kNonNegative, kAtLeast, kInRange };
  Kind kind = Kind::kAny;
  double lo = 0.0, hi = 0.0;
  static NumberCheck Positive() { return {Kind::kPositive}; }
  static NumberCheck NonNegative() { return {Kind::kNonNegative}; }
  static NumberCheck AtLeast(double min) { return {Kind::kAtLeast, min}; }
  static NumberCheck InRange(double lo, double hi) { return {Kind::kInRange, lo, hi}; }
};

// The keyword arguments of a command called from Python, each named as the command line's
// long option with '_' for '-' (--max-time-shift: max_time_shift).  Take() moves a given
// keyword into its field; Finish() raises TypeError for every keyword no Take() asked for.
class Keywords {
 public:
  Keywords(const py::kwargs& kwargs, std::string function);

  // Number fields are checked by `check` (InputError "--NAME: 'VALUE' is not a number ...").
  bool Take(const char* name, double* value, NumberCheck check = {});
  bool Take(const char* name, int* value, NumberCheck check = {});
  bool Take(const char* name, bool* value);
  bool Take(const char* name, std::string* value);
  bool Take(const char* name, std::vector<std::string>* value);  // a list of strings, or one
  bool Take(const char* name, std::vector<double>* value);
  // {name: number} (or a list of (name, number)) as pairs, in order.
  bool Take(const char* name, std::vector<std::pair<std::string, double>>* value);
  // The raw object of keyword `name`, or None.
  py::object TakeObject(const char* name);

  void Finish() const;

 private:
  bool Has(const char* name);
  py::dict kwargs_;
  std::string function_;
  std::vector<std::string> known_;
};

// "--max-time-shift" for "max_time_shift".
std::string OptionName(const std::string& keyword);

}  // namespace python
}  // namespace heli
