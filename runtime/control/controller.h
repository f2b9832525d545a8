// Interface of a flight controller run by the simulator.
//
// The controller is sampled every control period: Output() computes the inputs from the
// measured state (full state feedback) and the reference, and the simulator holds them
// (zero-order hold, after saturation) until the next sample.  Controllers with internal
// dynamics (integrators, command filters, adaptive parameters) declare them as internal
// states z.  In the ideal loop (the controller reads the true state) the simulator
// integrates dz/dt = InternalDerivative(...) with the plant, in the same Runge-Kutta
// stages, with the inputs held; when the controller reads an estimate, or flies its float
// build, the simulator flies it as the flight computer does, through MakeSampled
// (flight/control/controller_step.h).
//
// The shipped controllers are the flight library's laws (flight/control/pid.h,
// flight/control/backstepping.h) behind this interface, which adds what only the ground needs:
// names as strings, the log columns, exceptions for the flight library's status codes.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flight/control/controller.h"
#include "flight/control/controller_types.h"
#include "flight/control/sampled_controller.h"
#include "runtime/common/log_row.h"
#include "runtime/control/controller_types.h"
#include "runtime/control/reference_sample.h"
#include "runtime/model/plant_types.h"

namespace heli {

using flight::kMaxControllerStates;
using InternalVector = flight::InternalState<double>;

// What the controller sees when it reports its internals for the log.
struct ControllerSnapshot {
  double time_s = 0.0;
  StateVector state = StateVector::Zero();
  // True state derivative at the sample (the plant's, with the held inputs and the
  // wind), for "exact" derivatives along the simulated trajectory.
  StateVector state_derivative = StateVector::Zero();
  InternalVector internal;
  ReferenceSample reference;
  InputVector applied_input = InputVector::Zero();
};

class Controller {
 public:
  virtual ~Controller() = default;

  virtual std::string name() const = 0;

  virtual int num_internal_states() const { return 0; }
  virtual InternalVector InitialInternalState(const StateVector& /*x0*/, const ReferenceSample& /*r0*/) const {
    return InternalVector::Zero(num_internal_states());
  }

  // Inputs at a sample instant, before saturation.
  virtual InputVector Output(double t, const StateVector& x, const InternalVector& z,
                             const ReferenceSample& reference) const = 0;

  // dz/dt at any time between samples; `applied` are the held, saturated inputs.
  virtual void InternalDerivative(double /*t*/, const StateVector& /*x*/, const InternalVector& /*z*/,
                                  const ReferenceSample& /*reference*/, const InputVector& /*applied*/,
                                  InternalVector* z_dot) const {
    z_dot->setZero(num_internal_states());
  }

  // At a sample t: the output (as Output) and, when the laws give both from one evaluation,
  // dz/dt there with the output saturated to [-input_limit, input_limit] and held (as
  // InternalDerivative gives it at the same arguments: the simulator's first RK4 stage of
  // the period).  Returns whether z_dot was set; the default gives the output alone.
  virtual bool OutputAndDerivative(double t, const StateVector& x, const InternalVector& z,
                                   const ReferenceSample& reference, double /*input_limit*/, InputVector* u,
                                   InternalVector* /*z_dot*/) const {
    *u = Output(t, x, z, reference);
    return false;
  }

  // The controller as the flight computer runs it, in `precision`: sampled, its internal
  // states advanced over each period by the flight library.  Null (the default) when the
  // controller has no flight-library build in that precision: the simulator then
  // integrates this interface's InternalDerivative with the plant, the estimate held.
  virtual std::unique_ptr<flight::SampledController> MakeSampled(const flight::StepOptions& options,
                                                                 Precision precision) const;

  // The controller's log columns, after the simulator's: each statement names a column
  // and gives its value at `snapshot`, so names and values cannot drift apart.  When
  // row->naming(), `snapshot` is a default one and only the names and units count (an
  // implementation skips any evaluation then).
  virtual void AddLogColumns(const ControllerSnapshot& /*snapshot*/, LogRow* /*row*/) const {}

  // The names and units of AddLogColumns' columns.
  std::vector<LogChannel> LogColumns() const {
    std::vector<LogChannel> columns;
    LogRow row = LogRow::Naming(&columns);
    AddLogColumns(ControllerSnapshot{}, &row);
    return columns;
  }
};

// Throws NumericalError "<controller>: <what the status means>" for a failed status of the
// flight library (a controller's laws, a step).
void ThrowIfFailed(flight::Status status, const std::string& controller);

// The laws of a flight-library controller in `precision`, owned by a SampledController:
// the usual MakeSampled of the shipped controllers (`Laws` is a class template such as
// flight::Pid, built from `config...`).
template <template <class> class Laws, class... Config>
std::unique_ptr<flight::SampledController> MakeSampledLaws(const flight::StepOptions& options, Precision precision,
                                                           const Config&... config) {
  if (precision == Precision::kFloat) {
    return std::make_unique<flight::SampledControllerOf<Laws<float>>>(options, config...);
  }
  return std::make_unique<flight::SampledControllerOf<Laws<double>>>(options, config...);
}

}  // namespace heli
