// What `heli model-info` and `heli trim` report, as JSON, shared by the command line and the
// Python module: the model's vectors with names and units (the generated tables) and a
// parameter set's values and sources; the trim of a set in steady straight flight, the
// plant linearised about it and its modes (docs/cli.md lists the keys).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "runtime/model/linear_modes.h"
#include "runtime/model/parameter_set.h"
#include "runtime/model/trim.h"

namespace heli {

// `heli model-info --json`: model, parameter_set, states, inputs, wind, parameters (with the
// set's values and sources), functions.
nlohmann::ordered_json ModelInfoJson(const ParameterSet& set);

// The trim of a plant and what linearising about it gives.
struct TrimReport {
  TrimCondition condition;
  TrimResult trim;
  StateMatrix df_dx = StateMatrix::Zero();  // total, through the inflow
  StateInputMatrix df_du = StateInputMatrix::Zero();
  std::vector<LinearMode> modes;
  double heave_damping_per_s = 0.0;   // d(v_down_dot)/d(v_down), Z_w
  double collective_pitch_rad = 0.0;  // blade pitch at the trim's collective
};

// Trims `set`'s plant in `condition` and linearises it there; throws NumericalError if the
// trim does not converge.
TrimReport ReportTrim(const ParameterSet& set, const TrimCondition& condition);

// Damping is undefined for a mode at the origin (a pure integrator).
bool HasNaturalFrequency(const LinearMode& mode);

// `heli trim --json`: parameter_set, condition, converged, iterations, residual,
// inputs_within_limits, inputs and state by name, thrust_n, induced_velocity_mps,
// blade_velocity_mps, collective_pitch_rad, heave_damping_per_s, modes.
nlohmann::ordered_json TrimReportJson(const ParameterSet& set, const TrimReport& report);

}  // namespace heli
