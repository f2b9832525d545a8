// A controller as the flight computer runs it (ControllerStep, flight/control/controller_step.h)
// behind one interface in double whatever Scalar runs inside: the simulator flies either
// build through it (simulation.flight.precision), and a replay feeds it a log.  The
// conversions at the boundary are exact for double (the double build is bit for bit the
// ControllerStep's) and rounding for float.  No allocation after construction.
#pragma once

#include <utility>

#include "flight/control/controller_step.h"
#include "flight/control/controller_types.h"

namespace heli {
namespace flight {

class SampledController {
 public:
  virtual ~SampledController() = default;

  virtual Precision precision() const = 0;
  virtual const char* name() const = 0;
  virtual int num_internal_states() const = 0;
  // z from the first measurement and reference.
  virtual Status Reset(const State<double>& x0, const Reference<double>& r0) = 0;
  // ControllerStep::Output and Advance: the sample at t, then its period.
  virtual Status Output(double t, const State<double>& measured, const ReferenceSource& reference,
                        Input<double>* output, Input<double>* command) = 0;
  virtual Status Advance() = 0;
  // The internal states now, in double.
  virtual InternalState<double> internal_state() const = 0;
  virtual HealthFlags health() const = 0;
};

// Laws: a ControllerLaws<Scalar> (Pid<float>, Backstepping<double>, ...) built from
// `args` and owned here.
template <class Laws>
class SampledControllerOf final : public SampledController {
 public:
  using Scalar = typename Laws::Scalar;

  template <class... Args>
  explicit SampledControllerOf(const StepOptions& options, Args&&... args)
      : laws_(std::forward<Args>(args)...), step_(laws_, options) {}
  SampledControllerOf(const SampledControllerOf&) = delete;
  SampledControllerOf& operator=(const SampledControllerOf&) = delete;

  Precision precision() const override {
    return sizeof(Scalar) < sizeof(double) ? Precision::kFloat : Precision::kDouble;
  }
  const char* name() const override { return laws_.name(); }
  int num_internal_states() const override { return laws_.num_internal_states(); }
  Status Reset(const State<double>& x0, const Reference<double>& r0) override {
    return step_.Reset(x0.template cast<Scalar>(), r0.template Cast<Scalar>());
  }
  Status Output(double t, const State<double>& measured, const ReferenceSource& reference, Input<double>* output,
                Input<double>* command) override {
    Input<Scalar> u, c;
    const Status status = step_.Output(t, measured.template cast<Scalar>(), reference, &u, &c);
    *output = u.template cast<double>();
    *command = c.template cast<double>();
    return status;
  }
  Status Advance() override { return step_.Advance(); }
  InternalState<double> internal_state() const override { return step_.internal_state().template cast<double>(); }
  HealthFlags health() const override { return step_.health(); }

  const Laws& laws() const { return laws_; }

 private:
  Laws laws_;
  ControllerStep<Scalar> step_;
};

}  // namespace flight
}  // namespace heli
