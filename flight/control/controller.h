// The flight library's controller interface: the laws of a controller with internal
// dynamics (integrators, command filters, adaptive parameters), in continuous time, in the
// Scalar it runs in.
//
// Output() computes the inputs at a sample from the measured state, the internal states z
// and the reference; InternalDerivative() gives dz/dt with the held, saturated inputs.
// The flight computer steps them with ControllerStep (flight/control/controller_step.h): the output
// at each sample, then z advanced over the period by RK4.  The simulator's ideal loop, whose
// controller reads the true state continuously, integrates the same InternalDerivative with
// the plant instead (runtime/simulation/simulator.h).  No allocation (fixed-capacity
// vectors), no exceptions: every call returns a Status.
#pragma once

#include <Eigen/Core>

#include "flight/control/reference.h"
#include "flight/status.h"
#include "flight/types.h"

namespace heli {
namespace flight {

// Largest number of internal states a controller may have (fixed-capacity vectors keep
// the flight library and the simulation free of heap allocation).
inline constexpr int kMaxControllerStates = 96;
template <typename Scalar>
using InternalState = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxControllerStates, 1>;

// What a controller's laws keep over the stages of one control period, in which the
// measured state and the applied input are held (ControllerStep::Advance): what depends on
// them alone, computed at the first stage, and the last solutions of iterative solves as
// the next stage's starts.  ControllerStep owns one and empties it at each period, so that
// a period's results depend on that period's stages alone.  Fixed size, no allocation.
template <typename Scalar>
struct PeriodMemory {
  static constexpr int kCapacity = 16;
  bool filled = false;  // the laws' values below are this period's
  Eigen::Matrix<Scalar, kCapacity, 1> values = Eigen::Matrix<Scalar, kCapacity, 1>::Zero();
};

template <typename ScalarType>
class ControllerLaws {
 public:
  using Scalar = ScalarType;

  virtual ~ControllerLaws() = default;

  // A short name for reports ("pid", "backstepping").
  virtual const char* name() const = 0;
  virtual int num_internal_states() const { return 0; }

  // z at the start, from the first measurement and reference.
  virtual Status InitialInternalState(const State<Scalar>& /*x0*/, const Reference<Scalar>& /*r0*/,
                                      InternalState<Scalar>* z) const {
    z->setZero(num_internal_states());
    return Status::kOk;
  }

  // Inputs at a sample instant, before saturation.
  virtual Status Output(const State<Scalar>& x, const InternalState<Scalar>& z, const Reference<Scalar>& r,
                        Input<Scalar>* u) const = 0;

  // dz/dt at any time between samples; `applied` are the held, saturated inputs.
  virtual Status InternalDerivative(const State<Scalar>& /*x*/, const InternalState<Scalar>& /*z*/,
                                    const Reference<Scalar>& /*r*/, const Input<Scalar>& /*applied*/,
                                    InternalState<Scalar>* z_dot) const {
    z_dot->setZero(num_internal_states());
    return Status::kOk;
  }

  // InternalDerivative at a stage of the period `memory` belongs to (x and `applied` that
  // period's): laws that would repeat work from stage to stage keep it there.  The default
  // keeps nothing.
  virtual Status InternalDerivativeInPeriod(const State<Scalar>& x, const InternalState<Scalar>& z,
                                            const Reference<Scalar>& r, const Input<Scalar>& applied,
                                            PeriodMemory<Scalar>* /*memory*/, InternalState<Scalar>* z_dot) const {
    return InternalDerivative(x, z, r, applied, z_dot);
  }

  // At a sample: the output, and dz/dt there with the output saturated to
  // [-input_limit, input_limit] and held.  A controller whose laws do not depend on the
  // acting input evaluates them once for both (the result is the same as the two calls').
  virtual Status OutputAndDerivative(const State<Scalar>& x, const InternalState<Scalar>& z, const Reference<Scalar>& r,
                                     Scalar input_limit, Input<Scalar>* u, InternalState<Scalar>* z_dot) const {
    const Status output = Output(x, z, r, u);
    if (!Ok(output)) return output;
    return InternalDerivative(x, z, r, Saturate(*u, input_limit), z_dot);
  }

  // u saturated to [-limit, limit] (what the actuators receive).
  static Input<Scalar> Saturate(const Input<Scalar>& u, Scalar limit) { return u.cwiseMax(-limit).cwiseMin(limit); }
};

}  // namespace flight
}  // namespace heli
