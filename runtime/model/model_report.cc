#include "runtime/model/model_report.h"

#include <string>

namespace heli {
namespace {

using Json = nlohmann::ordered_json;

template <int N>
Json VariablesJson(const gen::VariableInfo (&info)[N]) {
  Json list = Json::array();
  for (int i = 0; i < N; ++i) {
    list.push_back({{"index", i},
                    {"name", info[i].name},
                    {"unit", info[i].unit},
                    {"description", info[i].description},
                    {"symbol", info[i].symbol}});
  }
  return list;
}

}  // namespace

Json ModelInfoJson(const ParameterSet& set) {
  Json out;
  out["model"] = {{"name", plant::kModelName},
                  {"description", plant::kModelDescription},
                  {"derivation", plant::kModelSource},
                  {"frames", "NED inertial, forward-right-down body, Z-Y-X Euler angles"}};
  out["parameter_set"] = {{"name", set.name}, {"path", set.path}, {"description", set.description}};
  out["states"] = VariablesJson(plant::state::kInfo);
  out["inputs"] = VariablesJson(plant::input::kInfo);
  out["wind"] = VariablesJson(plant::wind::kInfo);
  Json parameters = Json::array();
  for (int i = 0; i < kNumParameters; ++i) {
    const gen::ParameterInfo& info = plant::parameter::kInfo[i];
    parameters.push_back({{"index", i},
                          {"name", info.name},
                          {"unit", info.unit},
                          {"value", set.values(i)},
                          {"source", set.sources[i]},
                          {"description", info.description},
                          {"symbol", info.symbol}});
  }
  out["parameters"] = parameters;
  Json functions = Json::array();
  for (const gen::FunctionInfo& f : plant::kFunctions) {
    functions.push_back(
        {{"name", f.name}, {"ops", f.ops}, {"temporaries", f.temporaries}, {"cse", f.cse}, {"header", f.header}});
  }
  out["functions"] = functions;
  return out;
}

TrimReport ReportTrim(const ParameterSet& set, const TrimCondition& condition) {
  const PlantModel model(set.values);
  TrimReport report;
  report.condition = condition;
  report.trim = SolveTrim(model, condition);
  StateVector f;
  double inflow = report.trim.rotor.induced_velocity_mps;
  model.Linearize(report.trim.state, report.trim.input, condition.wind_mps, &inflow, &f, &report.df_dx, &report.df_du);
  report.modes = ModalAnalysis(report.df_dx);
  report.heave_damping_per_s = report.df_dx(plant::state::kVDown, plant::state::kVDown);
  report.collective_pitch_rad = set.values(plant::parameter::kCollectiveLinkageGain) *
                                    set.values(plant::parameter::kServoGain) *
                                    report.trim.input(plant::input::kDeltaCol) +
                                set.values(plant::parameter::kCollectiveOffset);
  return report;
}

bool HasNaturalFrequency(const LinearMode& mode) { return mode.natural_frequency_rad_s > 1e-9; }

Json TrimReportJson(const ParameterSet& set, const TrimReport& report) {
  const TrimResult& trim = report.trim;
  const Eigen::Vector3d& v = report.condition.velocity_ned_mps;
  Json out;
  out["parameter_set"] = {{"name", set.name}, {"path", set.path}};
  out["condition"] = {{"velocity_ned_mps", {v(0), v(1), v(2)}}, {"yaw_rad", report.condition.yaw_rad}};
  out["converged"] = true;
  out["iterations"] = trim.iterations;
  out["residual"] = trim.residual;
  out["inputs_within_limits"] = trim.inputs_within_limits;
  Json inputs;
  for (int i = 0; i < kNumInputs; ++i) inputs[plant::input::kInfo[i].name] = trim.input(i);
  out["inputs"] = inputs;
  Json state;
  for (int i = 0; i < kNumStates; ++i) state[plant::state::kInfo[i].name] = trim.state(i);
  out["state"] = state;
  out["thrust_n"] = trim.rotor.thrust_n;
  out["induced_velocity_mps"] = trim.rotor.induced_velocity_mps;
  out["blade_velocity_mps"] = trim.rotor.blade_velocity_mps;
  out["collective_pitch_rad"] = report.collective_pitch_rad;
  out["heave_damping_per_s"] = report.heave_damping_per_s;
  Json mode_list = Json::array();
  for (const LinearMode& m : report.modes) {
    mode_list.push_back({{"real_per_s", m.eigenvalue.real()},
                         {"imag_rad_s", m.eigenvalue.imag()},
                         {"complex_pair", m.complex_pair},
                         {"natural_frequency_rad_s", m.natural_frequency_rad_s},
                         {"damping_ratio", HasNaturalFrequency(m) ? Json(m.damping_ratio) : Json(nullptr)},
                         {"dominant_states", m.DominantStates()}});
  }
  out["modes"] = mode_list;
  return out;
}

}  // namespace heli
