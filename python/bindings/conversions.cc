#include <cmath>
#include <cstring>

#include "python/bindings/bindings.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"

namespace heli {
namespace python {

py::object JsonToPython(const nlohmann::ordered_json& json) {
  using Type = nlohmann::ordered_json::value_t;
  switch (json.type()) {
    case Type::object: {
      py::dict out;
      for (const auto& [key, value] : json.items()) out[py::str(key)] = JsonToPython(value);
      return std::move(out);
    }
    case Type::array: {
      py::list out;
      for (const auto& value : json) out.append(JsonToPython(value));
      return std::move(out);
    }
    case Type::string: return py::str(json.get_ref<const std::string&>());
    case Type::boolean: return py::bool_(json.get<bool>());
    case Type::number_integer: return py::int_(json.get<std::int64_t>());
    case Type::number_unsigned: return py::int_(json.get<std::uint64_t>());
    case Type::number_float: {
      const double value = json.get<double>();
      if (!std::isfinite(value)) return py::none();
      return py::float_(value);
    }
    default: return py::none();
  }
}

py::array_t<double> Array(const double* values, const std::vector<py::ssize_t>& shape) {
  py::array_t<double> out(shape);
  if (out.size() > 0) std::memcpy(out.mutable_data(), values, sizeof(double) * out.size());
  return out;
}

py::array_t<double> Array(const std::vector<double>& values) {
  return Array(values.data(), {static_cast<py::ssize_t>(values.size())});
}

py::tuple ColumnTable(const std::vector<LogChannel>& columns, const std::vector<double>& row_major) {
  const py::ssize_t cols = static_cast<py::ssize_t>(columns.size());
  const py::ssize_t rows = cols > 0 ? static_cast<py::ssize_t>(row_major.size()) / cols : 0;
  py::list names, units;
  for (const LogChannel& c : columns) {
    names.append(c.name);
    units.append(c.unit);
  }
  py::array_t<double> values({cols, rows});
  auto v = values.mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < rows; ++r) {
    for (py::ssize_t c = 0; c < cols; ++c) v(c, r) = row_major[r * cols + c];
  }
  return py::make_tuple(names, units, values);
}

std::vector<std::string> Overrides(const py::object& set) {
  std::vector<std::string> overrides;
  if (set.is_none()) return overrides;
  if (py::isinstance<py::str>(set)) return {set.cast<std::string>()};
  if (py::isinstance<py::dict>(set)) {
    const py::object dumps = py::module_::import("json").attr("dumps");
    for (const auto& [key, value] : set.cast<py::dict>()) {
      const std::string text =
          py::isinstance<py::str>(value) ? value.cast<std::string>() : dumps(value).cast<std::string>();
      overrides.push_back(py::str(key).cast<std::string>() + "=" + text);
    }
    return overrides;
  }
  for (const py::handle item : set) overrides.push_back(py::str(item).cast<std::string>());
  return overrides;
}

std::string OptionName(const std::string& keyword) {
  std::string name = "--" + keyword;
  for (char& c : name) {
    if (c == '_') c = '-';
  }
  return name;
}

Keywords::Keywords(const py::kwargs& kwargs, std::string function) : function_(std::move(function)) {
  for (const auto& [key, value] : kwargs) kwargs_[key] = value;
}

bool Keywords::Has(const char* name) {
  known_.push_back(name);
  return kwargs_.contains(name) && !kwargs_[name].is_none();
}

py::object Keywords::TakeObject(const char* name) {
  if (!Has(name)) return py::none();
  return kwargs_[name];
}

namespace {

// The command line's wording (apps/heli/identification/cli_support.cc, NumberValidator).
void Check(const std::string& keyword, double value, const NumberCheck& check) {
  std::string what;
  bool ok = std::isfinite(value);
  switch (check.kind) {
    case NumberCheck::Kind::kAny: return;
    case NumberCheck::Kind::kPositive: ok = ok && value > 0.0, what = "> 0"; break;
    case NumberCheck::Kind::kNonNegative: ok = ok && value >= 0.0, what = ">= 0"; break;
    case NumberCheck::Kind::kAtLeast: ok = ok && value >= check.lo, what = ">= " + FormatNumber(check.lo, 17); break;
    case NumberCheck::Kind::kInRange:
      ok = ok && value >= check.lo && value <= check.hi,
      what = "in [" + FormatNumber(check.lo, 17) + ", " + FormatNumber(check.hi, 17) + "]";
      break;
  }
  if (!ok) throw InputError(OptionName(keyword) + ": '" + FormatNumber(value, 17) + "' is not a number " + what);
}

}  // namespace

bool Keywords::Take(const char* name, double* value, NumberCheck check) {
  if (!Has(name)) return false;
  *value = kwargs_[name].cast<double>();
  Check(name, *value, check);
  return true;
}

bool Keywords::Take(const char* name, int* value, NumberCheck check) {
  if (!Has(name)) return false;
  *value = kwargs_[name].cast<int>();
  Check(name, *value, check);
  return true;
}

bool Keywords::Take(const char* name, bool* value) {
  if (!Has(name)) return false;
  *value = kwargs_[name].cast<bool>();
  return true;
}

bool Keywords::Take(const char* name, std::string* value) {
  if (!Has(name)) return false;
  *value = py::str(kwargs_[name]).cast<std::string>();
  return true;
}

bool Keywords::Take(const char* name, std::vector<std::string>* value) {
  if (!Has(name)) return false;
  const py::object item = kwargs_[name];
  value->clear();
  if (py::isinstance<py::str>(item)) {
    value->push_back(item.cast<std::string>());
  } else {
    for (const py::handle v : item) value->push_back(py::str(v).cast<std::string>());
  }
  return true;
}

bool Keywords::Take(const char* name, std::vector<double>* value) {
  if (!Has(name)) return false;
  *value = kwargs_[name].cast<std::vector<double>>();
  return true;
}

bool Keywords::Take(const char* name, std::vector<std::pair<std::string, double>>* value) {
  if (!Has(name)) return false;
  const py::object item = kwargs_[name];
  value->clear();
  if (py::isinstance<py::dict>(item)) {
    for (const auto& [k, v] : item.cast<py::dict>())
      value->emplace_back(py::str(k).cast<std::string>(), v.cast<double>());
  } else {
    for (const py::handle pair : item) value->push_back(pair.cast<std::pair<std::string, double>>());
  }
  return true;
}

void Keywords::Finish() const {
  std::vector<std::string> unknown;
  for (const auto& [key, value] : kwargs_) {
    const std::string k = py::str(key).cast<std::string>();
    bool found = false;
    for (const std::string& n : known_) found = found || n == k;
    if (!found) unknown.push_back(k);
  }
  if (unknown.empty()) return;
  throw py::type_error(function_ + "() got unexpected keyword argument(s) " + JoinNames(unknown) +
                       " (it takes: " + JoinNames(known_) + ")");
}

}  // namespace python
}  // namespace heli
