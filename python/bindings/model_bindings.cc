// heli.ParameterSet, heli.Model (f with the inflow solved, the total Jacobians through it,
// trim and linear modes, at one point or N), heli.modes and the generated model tables.
// The vectorised forms loop in C++ over the points with the GIL released; the inflow of
// each point is solved from its own guess (the hover value by default), so a point's result
// does not depend on the others or on how the points are batched.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "python/bindings/bindings.h"
#include "runtime/common/errors.h"
#include "runtime/model/linear_modes.h"
#include "runtime/model/model_report.h"
#include "runtime/model/parameter_set.h"
#include "runtime/model/plant_model.h"

namespace heli {
namespace python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
template <int Rows, int Cols>
using RowMajor = Eigen::Map<Eigen::Matrix<double, Rows, Cols, Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor>>;

// One argument of the vectorised model functions: a vector of `size` (one point, used for
// every point) or an (N, size) array (one row per point).
struct PointArgument {
  Array array;
  const double* data = nullptr;
  py::ssize_t points = 1;  // rows; 1 also for a single vector
  bool batched = false;
  py::ssize_t stride = 0;  // 0 for a single vector
  const double* At(py::ssize_t k) const { return data + k * stride; }
};

PointArgument ReadPoints(const py::object& object, int size, const char* name) {
  PointArgument a;
  a.array = Array::ensure(object);
  if (!a.array) throw InputError(std::string(name) + ": expected an array of numbers");
  const py::ssize_t n = size;
  if (a.array.ndim() == 1 && a.array.shape(0) == n) {
    a.data = a.array.data();
  } else if (a.array.ndim() == 2 && a.array.shape(1) == n) {
    a.data = a.array.data();
    a.points = a.array.shape(0);
    a.batched = true;
    a.stride = n;
  } else {
    std::string shape;
    for (py::ssize_t d = 0; d < a.array.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.array.shape(d));
    throw InputError(std::string(name) + ": expected shape (" + std::to_string(size) + ",) or (N, " +
                     std::to_string(size) + "), got (" + shape + (a.array.ndim() == 1 ? ",)" : ")"));
  }
  return a;
}

// The points of a call: x (17), u (4), wind (6, zero by default) and the inflow guesses
// (none: the hover value), broadcast against each other.
struct Points {
  PointArgument x, u, wind;
  std::vector<double> guesses;  // empty: the hover value; one: every point; else one per point
  py::ssize_t n = 1;
  bool batched = false;
  std::vector<double> zero_wind = std::vector<double>(kNumWind, 0.0);

  // Sets *guess to point k's guess, when guesses were given.
  void Guess(py::ssize_t k, double* guess) const {
    if (!guesses.empty()) *guess = guesses.size() == 1 ? guesses[0] : guesses[k];
  }
  StateVector X(py::ssize_t k) const { return Eigen::Map<const StateVector>(x.At(k)); }
  InputVector U(py::ssize_t k) const { return Eigen::Map<const InputVector>(u.At(k)); }
  WindVector W(py::ssize_t k) const {
    return wind.data == nullptr ? WindVector::Zero() : WindVector(Eigen::Map<const WindVector>(wind.At(k)));
  }
};

Points ReadAllPoints(const py::object& x, const py::object& u, const py::object& wind, const py::object& inflow) {
  Points p;
  p.x = ReadPoints(x, kNumStates, "x");
  p.u = ReadPoints(u, kNumInputs, "u");
  if (!wind.is_none()) p.wind = ReadPoints(wind, kNumWind, "wind");
  for (const PointArgument* a : {&p.x, &p.u, &p.wind}) {
    if (!a->batched) continue;
    if (p.batched && a->points != p.n) {
      throw InputError("x, u and wind: the arrays hold different numbers of points (" + std::to_string(p.n) + " and " +
                       std::to_string(a->points) + ")");
    }
    p.batched = true;
    p.n = a->points;
  }
  if (!inflow.is_none()) {
    const Array guesses = Array::ensure(inflow);
    if (!guesses || guesses.ndim() > 1 || (guesses.ndim() == 1 && guesses.shape(0) != p.n)) {
      throw InputError("inflow: expected one guess [m/s] or one per point (" + std::to_string(p.n) + ")");
    }
    p.guesses.assign(guesses.data(), guesses.data() + guesses.size());
  }
  return p;
}

// An output of `shape` per point: (shape) for one point, (N, shape) for N.
Array Output(const Points& p, std::vector<py::ssize_t> shape) {
  if (p.batched) shape.insert(shape.begin(), p.n);
  return Array(shape);
}

py::object Scalars(const Points& p, const std::vector<double>& values) {
  if (!p.batched) return py::float_(values[0]);
  return heli::python::Array(values);
}

ParameterSet ToParameterSet(const py::object& parameters) {
  if (parameters.is_none()) return LoadParameterSet(kDefaultParameterSet);
  if (py::isinstance<ParameterSet>(parameters)) return parameters.cast<ParameterSet>();
  return LoadParameterSet(py::str(parameters).cast<std::string>());
}

int ParameterIndex(const std::string& name) {
  const int i = FindParameter(name);
  if (i < 0) throw py::key_error("'" + name + "' is not a parameter of the helicopter model");
  return i;
}

// Holds a parameter set and the plant model built from it.
class Model {
 public:
  explicit Model(const ParameterSet& set) : set_(set), plant_(set.values) {}
  const ParameterSet& set() const { return set_; }
  const PlantModel& plant() const { return plant_; }

 private:
  ParameterSet set_;
  PlantModel plant_;
};

py::object Derivative(const Model& model, const py::object& x, const py::object& u, const py::object& wind,
                      const py::object& inflow, bool return_inflow) {
  const Points p = ReadAllPoints(x, u, wind, inflow);
  Array f = Output(p, {kNumStates});
  std::vector<double> solved(p.n);
  double* out = f.mutable_data();
  {
    py::gil_scoped_release release;
    const double hover = HoverInducedVelocity(model.set().values);
    for (py::ssize_t k = 0; k < p.n; ++k) {
      double v = hover;  // the guess PlantModel::Derivative takes without one
      p.Guess(k, &v);
      RowMajor<kNumStates, 1>(out + k * kNumStates) = model.plant().Derivative(p.X(k), p.U(k), p.W(k), &v);
      solved[k] = v;
    }
  }
  if (!return_inflow) return std::move(f);
  return py::make_tuple(f, Scalars(p, solved));
}

py::object Inflow(const Model& model, const py::object& x, const py::object& u, const py::object& wind,
                  const py::object& guess) {
  const Points p = ReadAllPoints(x, u, wind, guess);
  std::vector<double> solved(p.n);
  {
    py::gil_scoped_release release;
    const double hover = HoverInducedVelocity(model.set().values);
    for (py::ssize_t k = 0; k < p.n; ++k) {
      double g = hover;
      p.Guess(k, &g);
      solved[k] = model.plant().SolveInflow(p.X(k), p.U(k), p.W(k), g);
    }
  }
  return Scalars(p, solved);
}

py::dict Linearize(const Model& model, const py::object& x, const py::object& u, const py::object& wind,
                   const py::object& inflow, const std::vector<std::string>& wrt) {
  const Points p = ReadAllPoints(x, u, wind, inflow);
  bool want[4] = {false, false, false, false};  // x, u, p, wind
  for (const std::string& w : wrt) {
    const char* names[] = {"x", "u", "p", "wind"};
    bool known = false;
    for (int i = 0; i < 4; ++i) {
      if (w == names[i]) want[i] = known = true;
    }
    if (!known) throw InputError("wrt: '" + w + "' is not one of x, u, p, wind");
  }
  // Only the Jacobians asked for are allocated (df_dp of 10^5 points is half a gigabyte).
  auto jacobian = [&](bool wanted, int columns) { return wanted ? Output(p, {kNumStates, columns}) : Array(0); };
  Array f = Output(p, {kNumStates});
  Array dx = jacobian(want[0], kNumStates);
  Array du = jacobian(want[1], kNumInputs);
  Array dp = jacobian(want[2], kNumParameters);
  Array dw = jacobian(want[3], kNumWind);
  std::vector<double> solved(p.n);
  double *f_out = f.mutable_data(), *dx_out = dx.mutable_data(), *du_out = du.mutable_data();
  double *dp_out = dp.mutable_data(), *dw_out = dw.mutable_data();
  {
    py::gil_scoped_release release;
    StateVector fk;
    StateMatrix A;
    StateInputMatrix B;
    StateParameterMatrix P;
    StateWindMatrix W;
    const double hover = HoverInducedVelocity(model.set().values);
    for (py::ssize_t k = 0; k < p.n; ++k) {
      double v = hover;
      p.Guess(k, &v);
      model.plant().Linearize(p.X(k), p.U(k), p.W(k), &v, &fk, want[0] ? &A : nullptr, want[1] ? &B : nullptr,
                              want[2] ? &P : nullptr, want[3] ? &W : nullptr);
      solved[k] = v;
      RowMajor<kNumStates, 1>(f_out + k * kNumStates) = fk;
      if (want[0]) RowMajor<kNumStates, kNumStates>(dx_out + k * kNumStates * kNumStates) = A;
      if (want[1]) RowMajor<kNumStates, kNumInputs>(du_out + k * kNumStates * kNumInputs) = B;
      if (want[2]) RowMajor<kNumStates, kNumParameters>(dp_out + k * kNumStates * kNumParameters) = P;
      if (want[3]) RowMajor<kNumStates, kNumWind>(dw_out + k * kNumStates * kNumWind) = W;
    }
  }
  py::dict out;
  out["f"] = f;
  if (want[0]) out["df_dx"] = dx;
  if (want[1]) out["df_du"] = du;
  if (want[2]) out["df_dp"] = dp;
  if (want[3]) out["df_dwind"] = dw;
  out["inflow"] = Scalars(p, solved);
  return out;
}

py::list ModesOf(const StateMatrix& A) {
  py::list modes;
  for (const LinearMode& m : ModalAnalysis(A)) {
    py::dict d;
    d["eigenvalue"] = m.eigenvalue;
    d["real_per_s"] = m.eigenvalue.real();
    d["imag_rad_s"] = m.eigenvalue.imag();
    d["complex_pair"] = m.complex_pair;
    d["natural_frequency_rad_s"] = m.natural_frequency_rad_s;
    d["damping_ratio"] = HasNaturalFrequency(m) ? py::object(py::float_(m.damping_ratio)) : py::object(py::none());
    d["participation"] = heli::python::Array(m.participation.data(), {kNumStates});
    d["dominant_states"] = m.DominantStates();
    modes.append(d);
  }
  return modes;
}

py::object Modes(const py::object& a) {
  const Array A = Array::ensure(a);
  const bool one = A && A.ndim() == 2;
  if (!A || !(one || A.ndim() == 3) || A.shape(A.ndim() - 1) != kNumStates || A.shape(A.ndim() - 2) != kNumStates) {
    throw InputError("df_dx: expected shape (17, 17) or (N, 17, 17)");
  }
  const py::ssize_t n = one ? 1 : A.shape(0);
  py::list all;
  for (py::ssize_t k = 0; k < n; ++k) {
    const StateMatrix Ak = Eigen::Map<const Eigen::Matrix<double, kNumStates, kNumStates, Eigen::RowMajor>>(
        A.data() + k * kNumStates * kNumStates);
    all.append(ModesOf(Ak));
  }
  return one ? all[0] : py::object(all);
}

py::tuple Trim(const Model& model, const std::vector<double>& velocity, double yaw, const py::object& wind) {
  if (velocity.size() != 3) throw InputError("velocity: expected [v_north, v_east, v_down] in m/s");
  TrimCondition condition;
  condition.velocity_ned_mps = Eigen::Vector3d(velocity[0], velocity[1], velocity[2]);
  condition.yaw_rad = yaw;
  if (!wind.is_none()) {
    const PointArgument w = ReadPoints(wind, kNumWind, "wind");
    if (w.batched) throw InputError("wind: expected one wind vector (6,) for a trim");
    condition.wind_mps = Eigen::Map<const WindVector>(w.data);
  }
  TrimReport report;
  {
    py::gil_scoped_release release;
    report = ReportTrim(model.set(), condition);
  }
  py::dict arrays;
  arrays["state"] = heli::python::Array(report.trim.state.data(), {kNumStates});
  arrays["input"] = heli::python::Array(report.trim.input.data(), {kNumInputs});
  const Eigen::Matrix<double, kNumStates, kNumStates, Eigen::RowMajor> A = report.df_dx;
  const Eigen::Matrix<double, kNumStates, kNumInputs, Eigen::RowMajor> B = report.df_du;
  arrays["df_dx"] = heli::python::Array(A.data(), {kNumStates, kNumStates});
  arrays["df_du"] = heli::python::Array(B.data(), {kNumStates, kNumInputs});
  arrays["modes"] = ModesOf(report.df_dx);
  return py::make_tuple(JsonToPython(TrimReportJson(model.set(), report)), arrays);
}

template <int N>
py::list Variables(const gen::VariableInfo (&info)[N]) {
  py::list list;
  for (const gen::VariableInfo& v : info) list.append(py::make_tuple(v.name, v.unit, v.description, v.symbol));
  return list;
}

py::list Parameters() {
  py::list list;
  for (const gen::ParameterInfo& p : plant::parameter::kInfo) {
    const OptionRange range = ParameterRange(p);
    list.append(py::make_tuple(p.name, p.unit, p.description, p.symbol, range.Describe()));
  }
  return list;
}

}  // namespace

void AddModelBindings(py::module_& m) {
  m.attr("STATE_TABLE") = Variables(plant::state::kInfo);
  m.attr("INPUT_TABLE") = Variables(plant::input::kInfo);
  m.attr("WIND_TABLE") = Variables(plant::wind::kInfo);
  m.attr("PARAMETER_TABLE") = Parameters();
  m.attr("DEFAULT_PARAMETER_SET") = kDefaultParameterSet;

  py::class_<ParameterSet>(m, "ParameterSet",
                           "A parameter set of the helicopter model: a shipped set by name (params/) or a "
                           "parameter file (docs/parameter-files.md), every value with its unit and source.")
      .def(py::init([](const std::string& name_or_path) {
             py::gil_scoped_release release;
             return LoadParameterSet(name_or_path);
           }),
           py::arg("name_or_path") = kDefaultParameterSet)
      .def_readonly("name", &ParameterSet::name)
      .def_readonly("description", &ParameterSet::description)
      .def_readonly("path", &ParameterSet::path)
      .def_property_readonly(
          "values", [](const ParameterSet& s) { return heli::python::Array(s.values.data(), {kNumParameters}); },
          "every value, in the order of heli.PARAMETERS (SI units), a copy")
      .def_property_readonly(
          "sources", [](const ParameterSet& s) { return std::vector<std::string>(s.sources.begin(), s.sources.end()); })
      .def("__getitem__", [](const ParameterSet& s, const std::string& name) { return s.values(ParameterIndex(name)); })
      .def("__setitem__",
           [](ParameterSet& s, const std::string& name, double value) {
             const int i = ParameterIndex(name);
             CheckParameterRange(plant::parameter::kInfo[i], value, "ParameterSet", name);
             s.values(i) = value;
             s.sources[i] = "set in Python";
           })
      .def("__len__", [](const ParameterSet&) { return kNumParameters; })
      .def("to_dict",
           [](const ParameterSet& s) {
             py::dict d;
             for (int i = 0; i < kNumParameters; ++i) d[plant::parameter::kInfo[i].name] = s.values(i);
             return d;
           })
      .def("copy", [](const ParameterSet& s) { return s; })
      .def("__repr__", [](const ParameterSet& s) {
        return "<heli.ParameterSet " + s.name + " (" + s.path + "), mass " +
               std::to_string(s.values(plant::parameter::kMass)) + " kg>";
      });

  py::class_<Model>(m, "Model",
                    "The helicopter plant of a parameter set: f(x, u, wind) with the main-rotor inflow solved, its "
                    "total Jacobians through the inflow (generated partials and the implicit-function theorem), "
                    "trim and linear modes.  x: (17,) or (N, 17), u: (4,) or (N, 4), wind: None, (6,) or (N, 6) "
                    "[m/s]; a single vector is used for every point.")
      .def(py::init([](const py::object& parameters) { return Model(ToParameterSet(parameters)); }),
           py::arg("parameters") = py::none())
      .def_property_readonly("parameters", [](const Model& model) { return model.set(); })
      .def("derivative", &Derivative, py::arg("x"), py::arg("u"), py::arg("wind") = py::none(),
           py::arg("inflow") = py::none(), py::arg("return_inflow") = false,
           "x_dot = f(x, u, wind) [SI units per second], (17,) or (N, 17); inflow: guesses of the induced "
           "velocity [m/s] (default: the hover value); return_inflow: also the solved induced velocity")
      .def("inflow", &Inflow, py::arg("x"), py::arg("u"), py::arg("wind") = py::none(), py::arg("guess") = py::none(),
           "the main-rotor induced velocity v_im [m/s] solving the inflow equation")
      .def("linearize", &Linearize, py::arg("x"), py::arg("u"), py::arg("wind") = py::none(),
           py::arg("inflow") = py::none(), py::arg("wrt") = std::vector<std::string>{"x", "u", "p"},
           "f and its total Jacobians: {'f': (17,), 'df_dx': (17, 17), 'df_du': (17, 4), 'df_dp': (17, 38), "
           "'df_dwind': (17, 6), 'inflow': v_im}, each with a leading N for N points; wrt: which of x, u, p, wind")
      .def("_trim", &Trim, py::arg("velocity"), py::arg("yaw"), py::arg("wind"));

  m.def("modes", &Modes, py::arg("df_dx"),
        "the modes of A = df/dx (17, 17) or of each of (N, 17, 17): eigenvalue, natural frequency, damping and the "
        "states taking part (participation factors), fastest first");
  m.def(
      "model_info",
      [](const py::object& parameters) { return JsonToPython(ModelInfoJson(ToParameterSet(parameters))); },
      py::arg("parameters") = py::none(),
      "what `heli model-info --json` prints: states, inputs, wind and parameters with units, the set's values and "
      "sources, the generated functions");
}

}  // namespace python
}  // namespace heli
